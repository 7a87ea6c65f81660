//! A small reader for the dynamic symbol table of a 64-bit little-endian ELF shared object: just enough to tell
//! which functions the library exports, without running or loading it.

use crate::Error;

const SHT_DYNSYM: u32 = 11;
const SHN_UNDEF: u16 = 0;
const STB_GLOBAL: u8 = 1;
const STB_WEAK: u8 = 2;
const STT_FUNC: u8 = 2;
const STV_DEFAULT: u8 = 0;
const STV_PROTECTED: u8 = 3;
const ET_DYN: u16 = 3;
/// x86-64, the only architecture of `binaries/linux64`.
pub const EM_X86_64: u16 = 62;

/// One entry of `.dynsym`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DynSymbol {
    pub name: String,
    /// Defined in this object (not an import).
    pub defined: bool,
    /// Global or weak binding with default or protected visibility: callable through `dlsym`.
    pub exported: bool,
    /// `STT_FUNC`.
    pub is_function: bool,
}

/// What the reader found out about a shared object.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ElfInfo {
    /// `e_type` (3 = shared object).
    pub elf_type: u16,
    /// `e_machine` (62 = x86-64).
    pub machine: u16,
    pub symbols: Vec<DynSymbol>,
}

impl ElfInfo {
    /// Names of the functions that a host can find with `dlsym`.
    pub fn exported_functions(&self) -> impl Iterator<Item = &str> {
        self.symbols
            .iter()
            .filter(|s| s.defined && s.exported && s.is_function)
            .map(|s| s.name.as_str())
    }
}

fn u16_at(b: &[u8], off: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(off..off + 2)?.try_into().ok()?))
}
fn u32_at(b: &[u8], off: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(off..off + 4)?.try_into().ok()?))
}
fn u64_at(b: &[u8], off: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(off..off + 8)?.try_into().ok()?))
}

struct Section {
    kind: u32,
    offset: usize,
    size: usize,
    link: u32,
    entsize: usize,
}

fn truncated(what: &str) -> Error {
    Error::new(format!(
        "the library is not a valid ELF file: {what} lies outside the file (truncated?)"
    ))
}

/// Parses the ELF header, the section headers and `.dynsym` with its string table.
pub fn read(bytes: &[u8]) -> Result<ElfInfo, Error> {
    if bytes.len() < 64 || &bytes[0..4] != b"\x7fELF" {
        return Err(Error::new(
            "the library is not an ELF file (no \\x7fELF magic)".to_string(),
        ));
    }
    if bytes[4] != 2 || bytes[5] != 1 {
        return Err(Error::new(format!(
            "the library is not a 64-bit little-endian ELF file (class {}, data {}); binaries/linux64 needs x86-64",
            bytes[4], bytes[5]
        )));
    }
    let elf_type = u16_at(bytes, 16).ok_or_else(|| truncated("the ELF header"))?;
    let machine = u16_at(bytes, 18).ok_or_else(|| truncated("the ELF header"))?;
    let shoff = u64_at(bytes, 0x28).ok_or_else(|| truncated("the ELF header"))? as usize;
    let shentsize = u16_at(bytes, 0x3A).ok_or_else(|| truncated("the ELF header"))? as usize;
    let shnum = u16_at(bytes, 0x3C).ok_or_else(|| truncated("the ELF header"))? as usize;
    if shnum == 0 || shoff == 0 {
        return Err(Error::new(
            "the library has no section headers, so its dynamic symbol table cannot be read"
                .to_string(),
        ));
    }
    if shentsize < 64 {
        return Err(Error::new(format!(
            "the library is not a valid ELF file: section header size {shentsize} < 64"
        )));
    }
    let mut sections = Vec::with_capacity(shnum);
    for i in 0..shnum {
        let base = shoff
            .checked_add(
                i.checked_mul(shentsize)
                    .ok_or_else(|| truncated("a section header"))?,
            )
            .ok_or_else(|| truncated("a section header"))?;
        let get32 = |o| u32_at(bytes, base + o).ok_or_else(|| truncated("a section header"));
        let get64 = |o| u64_at(bytes, base + o).ok_or_else(|| truncated("a section header"));
        sections.push(Section {
            kind: get32(4)?,
            offset: get64(24)? as usize,
            size: get64(32)? as usize,
            link: get32(40)?,
            entsize: get64(56)? as usize,
        });
    }
    let dynsym = sections
        .iter()
        .find(|s| s.kind == SHT_DYNSYM)
        .ok_or_else(|| {
            Error::new(
                "the library has no dynamic symbol table (.dynsym): it exports nothing".to_string(),
            )
        })?;
    let strtab = sections.get(dynsym.link as usize).ok_or_else(|| {
        Error::new(format!(
            "the library is not a valid ELF file: .dynsym links to section {} of {}",
            dynsym.link, shnum
        ))
    })?;
    let str_bytes = bytes
        .get(strtab.offset..strtab.offset.saturating_add(strtab.size))
        .ok_or_else(|| truncated(".dynstr"))?;
    let sym_bytes = bytes
        .get(dynsym.offset..dynsym.offset.saturating_add(dynsym.size))
        .ok_or_else(|| truncated(".dynsym"))?;
    let entsize = if dynsym.entsize == 0 {
        24
    } else {
        dynsym.entsize
    };
    if entsize < 24 {
        return Err(Error::new(format!(
            "the library is not a valid ELF file: .dynsym entry size {entsize} < 24"
        )));
    }
    let mut symbols = Vec::new();
    for entry in sym_bytes.chunks_exact(entsize) {
        let name_off = u32_at(entry, 0).unwrap_or(0) as usize;
        let info = entry[4];
        let other = entry[5];
        let shndx = u16_at(entry, 6).unwrap_or(0);
        let name_slice = str_bytes
            .get(name_off..)
            .ok_or_else(|| truncated("a symbol name"))?;
        let end = name_slice
            .iter()
            .position(|&c| c == 0)
            .ok_or_else(|| truncated("a symbol name"))?;
        let name = String::from_utf8_lossy(&name_slice[..end]).into_owned();
        if name.is_empty() {
            continue;
        }
        let bind = info >> 4;
        let vis = other & 3;
        symbols.push(DynSymbol {
            name,
            defined: shndx != SHN_UNDEF,
            exported: (bind == STB_GLOBAL || bind == STB_WEAK)
                && (vis == STV_DEFAULT || vis == STV_PROTECTED),
            is_function: info & 0xf == STT_FUNC,
        });
    }
    Ok(ElfInfo {
        elf_type,
        machine,
        symbols,
    })
}

/// Checks that `bytes` is an x86-64 shared object exporting every function of `required`; the error lists
/// every missing one.
pub fn check_exports(bytes: &[u8], required: &[&str]) -> Result<ElfInfo, Error> {
    let info = read(bytes)?;
    if info.elf_type != ET_DYN {
        return Err(Error::new(format!(
            "the library is not a shared object (ELF type {}, expected 3 = ET_DYN)",
            info.elf_type
        )));
    }
    if info.machine != EM_X86_64 {
        return Err(Error::new(format!(
            "the library is built for ELF machine {}, but binaries/linux64 needs x86-64 (62)",
            info.machine
        )));
    }
    let exported: std::collections::HashSet<&str> = info.exported_functions().collect();
    let missing: Vec<&str> = required
        .iter()
        .copied()
        .filter(|f| !exported.contains(f))
        .collect();
    if !missing.is_empty() {
        return Err(Error::new(format!(
            "the library does not export {} of the {} FMI 2.0 Co-Simulation functions: {}",
            missing.len(),
            required.len(),
            missing.join(", ")
        )));
    }
    Ok(info)
}

/// Builds a minimal ELF64 shared object in memory, for tests: `exports` become defined global functions,
/// `imports` undefined ones; `extra` is appended as the contents of an extra data section.
#[doc(hidden)]
pub fn synthetic_shared_object(exports: &[&str], imports: &[&str], extra: &[u8]) -> Vec<u8> {
    // Layout: ELF header (64) | .dynstr | .dynsym | .data | .shstrtab | section headers.
    let mut dynstr = vec![0u8];
    let mut syms: Vec<u8> = vec![0u8; 24]; // the null symbol
    for (name, defined) in exports
        .iter()
        .map(|n| (n, true))
        .chain(imports.iter().map(|n| (n, false)))
    {
        let off = dynstr.len() as u32;
        dynstr.extend_from_slice(name.as_bytes());
        dynstr.push(0);
        let mut e = [0u8; 24];
        e[0..4].copy_from_slice(&off.to_le_bytes());
        e[4] = (STB_GLOBAL << 4) | STT_FUNC;
        e[5] = STV_DEFAULT;
        let shndx: u16 = if defined { 4 } else { 0 };
        e[6..8].copy_from_slice(&shndx.to_le_bytes());
        syms.extend_from_slice(&e);
    }
    let shstrtab = b"\0.dynstr\0.dynsym\0.data\0.shstrtab\0".to_vec();
    let mut out = vec![0u8; 64];
    let dynstr_off = out.len();
    out.extend_from_slice(&dynstr);
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
    let dynsym_off = out.len();
    out.extend_from_slice(&syms);
    let data_off = out.len();
    out.extend_from_slice(extra);
    let shstr_off = out.len();
    out.extend_from_slice(&shstrtab);
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
    let shoff = out.len();
    // (name offset in shstrtab, type, offset, size, link, entsize)
    let headers: [(u32, u32, usize, usize, u32, u64); 5] = [
        (0, 0, 0, 0, 0, 0),
        (1, 3, dynstr_off, dynstr.len(), 0, 0),
        (9, SHT_DYNSYM, dynsym_off, syms.len(), 1, 24),
        (17, 1, data_off, extra.len(), 0, 0),
        (23, 3, shstr_off, shstrtab.len(), 0, 0),
    ];
    for (name, kind, off, size, link, entsize) in headers {
        let mut h = [0u8; 64];
        h[0..4].copy_from_slice(&name.to_le_bytes());
        h[4..8].copy_from_slice(&kind.to_le_bytes());
        h[24..32].copy_from_slice(&(off as u64).to_le_bytes());
        h[32..40].copy_from_slice(&(size as u64).to_le_bytes());
        h[40..44].copy_from_slice(&link.to_le_bytes());
        h[56..64].copy_from_slice(&entsize.to_le_bytes());
        out.extend_from_slice(&h);
    }
    out[0..4].copy_from_slice(b"\x7fELF");
    out[4] = 2; // 64-bit
    out[5] = 1; // little endian
    out[6] = 1; // version
    out[16..18].copy_from_slice(&ET_DYN.to_le_bytes());
    out[18..20].copy_from_slice(&EM_X86_64.to_le_bytes());
    out[20..24].copy_from_slice(&1u32.to_le_bytes());
    out[0x28..0x30].copy_from_slice(&(shoff as u64).to_le_bytes());
    out[0x34..0x36].copy_from_slice(&64u16.to_le_bytes());
    out[0x3A..0x3C].copy_from_slice(&64u16.to_le_bytes());
    out[0x3C..0x3E].copy_from_slice(&5u16.to_le_bytes());
    out[0x3E..0x40].copy_from_slice(&4u16.to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FMI2_CS_FUNCTIONS;

    #[test]
    fn reads_exports_and_imports() {
        let so = synthetic_shared_object(&["fmi2DoStep", "fmi2Reset"], &["malloc"], b"");
        let info = read(&so).unwrap();
        assert_eq!(info.machine, EM_X86_64);
        let exported: Vec<&str> = info.exported_functions().collect();
        assert_eq!(exported, ["fmi2DoStep", "fmi2Reset"]);
        let malloc = info.symbols.iter().find(|s| s.name == "malloc").unwrap();
        assert!(!malloc.defined);
    }

    #[test]
    fn all_34_functions_pass() {
        let so = synthetic_shared_object(&FMI2_CS_FUNCTIONS, &[], b"");
        check_exports(&so, &FMI2_CS_FUNCTIONS).unwrap();
    }

    #[test]
    fn a_missing_function_is_named() {
        let without: Vec<&str> = FMI2_CS_FUNCTIONS
            .iter()
            .copied()
            .filter(|f| *f != "fmi2GetStringStatus" && *f != "fmi2SetFMUstate")
            .collect();
        let so = synthetic_shared_object(&without, &[], b"");
        let e = check_exports(&so, &FMI2_CS_FUNCTIONS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not export 2 of the 34"), "{e}");
        assert!(e.contains("fmi2GetStringStatus"), "{e}");
        assert!(e.contains("fmi2SetFMUstate"), "{e}");
    }

    #[test]
    fn an_imported_function_does_not_count_as_exported() {
        let so = synthetic_shared_object(&FMI2_CS_FUNCTIONS[1..], &[FMI2_CS_FUNCTIONS[0]], b"");
        let e = check_exports(&so, &FMI2_CS_FUNCTIONS)
            .unwrap_err()
            .to_string();
        assert!(e.contains(FMI2_CS_FUNCTIONS[0]), "{e}");
    }

    #[test]
    fn garbage_and_truncation_are_errors_not_panics() {
        let e = read(b"hello, this is not a library at all, just some text......................")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not an ELF file"), "{e}");
        let so = synthetic_shared_object(&FMI2_CS_FUNCTIONS, &[], b"");
        for cut in [10, 63, 64, 200, so.len() - 1] {
            assert!(read(&so[..cut]).is_err(), "cut at {cut}");
        }
        let mut wrong_machine = so.clone();
        wrong_machine[18] = 183; // aarch64
        let e = check_exports(&wrong_machine, &FMI2_CS_FUNCTIONS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x86-64"), "{e}");
    }

    #[test]
    fn reads_a_real_elf_file() {
        // The test executable itself is a real ELF file produced by the toolchain.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let info = read(&exe).unwrap();
        assert!(!info.symbols.is_empty());
    }
}

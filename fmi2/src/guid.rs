//! GUIDs and checksums: a model's GUID is the FNV-1a 128 hash of its committed model description with the
//! value of the `guid` attribute left out, formatted as a version-8 UUID and computed at compile time, so any
//! change of the description changes the GUID; serialized FMU states carry an FNV-1a 64 checksum.

const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// FNV-1a 128 of `text` with the value of the first ` guid="…"` attribute skipped (so the text hashes as if
/// it were `guid=""`).
const fn fnv1a128_without_guid(text: &[u8]) -> u128 {
    const KEY: &[u8] = b" guid=\"";
    let mut h = FNV128_OFFSET;
    let mut i = 0;
    let mut skipped = false;
    while i < text.len() {
        h ^= text[i] as u128;
        h = h.wrapping_mul(FNV128_PRIME);
        i += 1;
        if !skipped && i >= KEY.len() {
            let mut k = 0;
            while k < KEY.len() && text[i - KEY.len() + k] == KEY[k] {
                k += 1;
            }
            if k == KEY.len() {
                skipped = true;
                while i < text.len() && text[i] != b'"' {
                    i += 1;
                }
            }
        }
    }
    h
}

/// `{xxxxxxxx-xxxx-8xxx-yxxx-xxxxxxxxxxxx}`: RFC 9562 version 8 and variant bits set in `h`.
const fn uuid_text(h: u128) -> [u8; 38] {
    let h = (h & !(0xf << 76)) | (0x8 << 76);
    let h = (h & !(0x3 << 62)) | (0x2 << 62);
    let hex = b"0123456789abcdef";
    let mut out = [0u8; 38];
    out[0] = b'{';
    out[37] = b'}';
    let mut pos = 1;
    let mut nibble = 0;
    while nibble < 32 {
        if nibble == 8 || nibble == 12 || nibble == 16 || nibble == 20 {
            out[pos] = b'-';
            pos += 1;
        }
        out[pos] = hex[((h >> (124 - 4 * nibble)) & 0xf) as usize];
        pos += 1;
        nibble += 1;
    }
    out
}

/// The GUID text of a model description (FNV-1a 128 without the `guid` value, as a version-8 UUID), at compile
/// time: `const G: [u8; 38] = guid_of_text(include_str!("modelDescription.xml").as_bytes());`.
pub const fn guid_of_text(text: &[u8]) -> [u8; 38] {
    uuid_text(fnv1a128_without_guid(text))
}

/// [`guid_of_text`] as a `String` (for tests and tools that check a description they generated).
pub fn guid_of(text: &str) -> String {
    String::from_utf8(guid_of_text(text.as_bytes()).to_vec()).expect("ASCII")
}

/// The GUID constant of a committed model description: `fmi2::guid_const!("../modelDescription.xml")`.
#[macro_export]
macro_rules! guid_const {
    ($path:expr) => {{
        const TEXT: [u8; 38] = $crate::guid_of_text(include_str!($path).as_bytes());
        match ::std::str::from_utf8(&TEXT) {
            Ok(s) => s,
            Err(_) => panic!("the GUID is ASCII"),
        }
    }};
}

/// FNV-1a 64 of `bytes`: the checksum of a serialized FMU state's payload.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guid_ignores_its_own_value_and_follows_the_text() {
        let a = guid_of("<x guid=\"{1}\" a=\"1\"/>");
        assert_eq!(a, guid_of("<x guid=\"{2}\" a=\"1\"/>"));
        assert_ne!(a, guid_of("<x guid=\"{1}\" a=\"2\"/>"));
        assert_eq!(a.len(), 38);
        assert_eq!(&a[15..16], "8", "version 8: {a}");
    }

    #[test]
    fn fnv1a64_of_known_strings() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}

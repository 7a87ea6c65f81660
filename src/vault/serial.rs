//! The little-endian binary layout shared by vault states and FMU states: a writer, a reader that checks every
//! length (a malformed buffer is an error naming what was being read, never a panic), and [`Fields`]: one
//! field list that writes and reads a layout.

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    /// Appends a u8.
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    /// Appends a bool.
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }
    /// Appends a u32 (little-endian).
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Appends a i32 (little-endian).
    pub fn i32(&mut self, v: i32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Appends a u64 (little-endian).
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Appends a f64 (little-endian).
    pub fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// A length-prefixed slice of f64.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.f64(x);
        }
    }
}

/// Reads values back; `what` names the field in the error.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// A reader at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0 }
    }
    /// Bytes read so far.
    pub fn pos(&self) -> usize {
        self.pos
    }
    /// The next `n` bytes; `what` names them in the error.
    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated: {what} needs {n} bytes at offset {}, only {} left",
                    self.pos,
                    self.bytes.len() - self.pos
                )
            })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }
    /// Reads a u8.
    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
    /// Reads a bool.
    pub fn bool(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(format!("{what}: {v} is not a boolean")),
        }
    }
    /// Reads a u32 (little-endian).
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    /// Reads a i32 (little-endian).
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.array(what)?))
    }
    /// Reads a u64 (little-endian).
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    /// Reads a f64 (little-endian).
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.array(what)?))
    }
    /// A length (u64) that must fit in memory.
    pub fn len(&mut self, what: &str) -> Result<usize, String> {
        let v = self.u64(what)?;
        usize::try_from(v).map_err(|_| format!("{what}: length {v} is too large"))
    }
    /// A length-prefixed slice of f64 that must have `expect` entries.
    pub fn f64s(&mut self, what: &str, expect: usize) -> Result<Vec<f64>, String> {
        let n = self.len(what)?;
        if n != expect {
            return Err(format!("{what}: expected {expect} values, found {n}"));
        }
        (0..n).map(|_| self.f64(what)).collect()
    }
    /// Errors unless every byte was read.
    pub fn finish(&self, what: &str) -> Result<(), String> {
        if self.pos != self.bytes.len() {
            return Err(format!(
                "{} unread bytes at the end of {what}",
                self.bytes.len() - self.pos
            ));
        }
        Ok(())
    }
}

/// One field list for both directions: a serialised layout is written and read by ONE function that calls
/// these methods in order on a [`Writer`] (which appends each value) or a [`Reader`] (which overwrites each
/// value with the one read), so the two directions cannot disagree on the order.
pub trait Fields {
    /// A real.
    fn f64(&mut self, name: &'static str, v: &mut f64) -> Result<(), String>;
    /// A counter.
    fn u64(&mut self, name: &'static str, v: &mut u64) -> Result<(), String>;
    /// A boolean.
    fn bool(&mut self, name: &'static str, v: &mut bool) -> Result<(), String>;
    /// A length-prefixed vector; when reading, its length must be the one `v` already has.
    fn f64s(&mut self, name: &'static str, v: &mut Vec<f64>) -> Result<(), String>;
    /// A fixed number of reals.
    fn f64_array(&mut self, name: &'static str, v: &mut [f64]) -> Result<(), String> {
        v.iter_mut().try_for_each(|x| self.f64(name, x))
    }
}

impl Fields for Writer {
    fn f64(&mut self, _: &'static str, v: &mut f64) -> Result<(), String> {
        Writer::f64(self, *v);
        Ok(())
    }
    fn u64(&mut self, _: &'static str, v: &mut u64) -> Result<(), String> {
        Writer::u64(self, *v);
        Ok(())
    }
    fn bool(&mut self, _: &'static str, v: &mut bool) -> Result<(), String> {
        Writer::bool(self, *v);
        Ok(())
    }
    fn f64s(&mut self, _: &'static str, v: &mut Vec<f64>) -> Result<(), String> {
        Writer::f64s(self, v);
        Ok(())
    }
}

impl Fields for Reader<'_> {
    fn f64(&mut self, name: &'static str, v: &mut f64) -> Result<(), String> {
        *v = Reader::f64(self, name)?;
        Ok(())
    }
    fn u64(&mut self, name: &'static str, v: &mut u64) -> Result<(), String> {
        *v = Reader::u64(self, name)?;
        Ok(())
    }
    fn bool(&mut self, name: &'static str, v: &mut bool) -> Result<(), String> {
        *v = Reader::bool(self, name)?;
        Ok(())
    }
    fn f64s(&mut self, name: &'static str, v: &mut Vec<f64>) -> Result<(), String> {
        *v = Reader::f64s(self, name, v.len())?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout(
        f: &mut impl Fields,
        a: &mut f64,
        n: &mut u64,
        b: &mut bool,
        v: &mut Vec<f64>,
    ) -> Result<(), String> {
        f.f64("a", a)?;
        f.u64("n", n)?;
        f.bool("b", b)?;
        f.f64s("v", v)
    }

    #[test]
    fn one_layout_both_ways() {
        let (mut a, mut n, mut b, mut v) = (1.5, 7, true, vec![1.0, 2.0]);
        let mut w = Writer::default();
        layout(&mut w, &mut a, &mut n, &mut b, &mut v).unwrap();
        let (mut a2, mut n2, mut b2, mut v2) = (0.0, 0, false, vec![0.0; 2]);
        let mut r = Reader::new(&w.0);
        layout(&mut r, &mut a2, &mut n2, &mut b2, &mut v2).unwrap();
        r.finish("test").unwrap();
        assert_eq!((a2, n2, b2, &v2), (a, n, b, &v));
        let mut wrong = vec![0.0; 3];
        let mut r = Reader::new(&w.0);
        let e = layout(&mut r, &mut a2, &mut n2, &mut b2, &mut wrong).unwrap_err();
        assert!(e.contains("v: expected 3 values, found 2"), "{e}");
        let mut r = Reader::new(&w.0[..8]);
        assert!(layout(&mut r, &mut a2, &mut n2, &mut b2, &mut v2)
            .unwrap_err()
            .contains("n"));
    }
}

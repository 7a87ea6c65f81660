//! A minimal little-endian binary writer/reader for self-contained vault states (no pointers; every length
//! checked on reading).

use super::VaultError;

#[derive(Default)]
pub struct Writer<'a> {
    pub out: Option<&'a mut Vec<u8>>,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut Vec<u8>) -> Self {
        Self { out: Some(out) }
    }
    fn buf(&mut self) -> &mut Vec<u8> {
        self.out.as_mut().expect("writer has a buffer")
    }
    pub fn f64(&mut self, v: f64) {
        self.buf().extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.buf().extend_from_slice(&v.to_le_bytes());
    }
    pub fn bool(&mut self, v: bool) {
        self.buf().push(v as u8);
    }
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.f64(x);
        }
    }
}

pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], VaultError> {
        if self.data.len() - self.pos < n {
            return Err(VaultError::State(format!(
                "truncated: {what} needs {n} bytes at offset {}, {} left",
                self.pos,
                self.data.len() - self.pos
            )));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn f64(&mut self, what: &str) -> Result<f64, VaultError> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn u64(&mut self, what: &str) -> Result<u64, VaultError> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn bool(&mut self, what: &str) -> Result<bool, VaultError> {
        match self.take(1, what)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(VaultError::State(format!(
                "{what}: invalid boolean byte {b}"
            ))),
        }
    }
    pub fn f64s(&mut self, what: &str, expect: usize) -> Result<Vec<f64>, VaultError> {
        let n = self.u64(what)? as usize;
        if n != expect {
            return Err(VaultError::State(format!(
                "{what}: expected {expect} values, found {n}"
            )));
        }
        (0..n).map(|_| self.f64(what)).collect()
    }
    pub fn finish(&self) -> Result<(), VaultError> {
        if self.pos != self.data.len() {
            return Err(VaultError::State(format!(
                "{} trailing bytes",
                self.data.len() - self.pos
            )));
        }
        Ok(())
    }
}

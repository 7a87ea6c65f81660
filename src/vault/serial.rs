//! The little-endian binary layout shared by vault states and FMU states: a writer, a reader that checks every
//! length (a malformed buffer is an error naming what was being read, never a panic), and the parameter set.

use super::{Interpolation, MotionSource, PoleVelocity, VaultParams};

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i32(&mut self, v: i32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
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
    /// A length-prefixed byte string.
    pub fn bytes(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.0.extend_from_slice(v);
    }
}

/// Reads values back; `what` names the field in the error.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0 }
    }
    /// Bytes read so far.
    pub fn pos(&self) -> usize {
        self.pos
    }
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
    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
    pub fn bool(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(format!("{what}: {v} is not a boolean")),
        }
    }
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.array(what)?))
    }
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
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
    /// A length-prefixed byte string.
    pub fn bytes(&mut self, what: &str) -> Result<&'a [u8], String> {
        let n = self.len(what)?;
        self.take(n, what)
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

/// Writes every field of the parameter set.
pub fn write_params(w: &mut Writer, p: &VaultParams) {
    for v in [
        p.pole_length,
        p.pole_radius,
        p.pole_thickness,
        p.pole_density,
        p.pole_poisson,
        p.pole_youngs_modulus,
    ] {
        w.f64(v);
    }
    w.u64(p.n_elements as u64);
    for v in [
        p.vaulter_mass,
        p.takeoff_speed,
        p.takeoff_angle,
        p.pole_angle,
    ] {
        w.f64(v);
    }
    w.i32(p.motion_source as i32);
    for v in [p.switch_angle, p.release_hrel] {
        w.f64(v);
    }
    w.i32(p.interpolation as i32);
    w.f64(p.gravity);
    w.i32(p.pole_velocity as i32);
    for v in [p.time_step, p.rho_inf, p.tolerance] {
        w.f64(v);
    }
}

/// Reads a parameter set written by [`write_params`] (not validated: parameters may be in any state before an
/// FMU's initialisation).
pub fn read_params(r: &mut Reader) -> Result<VaultParams, String> {
    let mut p = VaultParams {
        pole_length: r.f64("pole_length")?,
        pole_radius: r.f64("pole_radius")?,
        pole_thickness: r.f64("pole_thickness")?,
        pole_density: r.f64("pole_density")?,
        pole_poisson: r.f64("pole_poisson")?,
        pole_youngs_modulus: r.f64("pole_youngs_modulus")?,
        ..VaultParams::default()
    };
    p.n_elements = r.len("n_elements")?;
    p.vaulter_mass = r.f64("vaulter_mass")?;
    p.takeoff_speed = r.f64("takeoff_speed")?;
    p.takeoff_angle = r.f64("takeoff_angle")?;
    p.pole_angle = r.f64("pole_angle")?;
    let v = r.i32("motion_source")?;
    p.motion_source =
        MotionSource::from_i32(v).ok_or_else(|| format!("motion_source: {v} is not an item"))?;
    p.switch_angle = r.f64("switch_angle")?;
    p.release_hrel = r.f64("release_hrel")?;
    let v = r.i32("interpolation")?;
    p.interpolation =
        Interpolation::from_i32(v).ok_or_else(|| format!("interpolation: {v} is not an item"))?;
    p.gravity = r.f64("gravity")?;
    let v = r.i32("pole_velocity")?;
    p.pole_velocity =
        PoleVelocity::from_i32(v).ok_or_else(|| format!("pole_velocity: {v} is not an item"))?;
    p.time_step = r.f64("time_step")?;
    p.rho_inf = r.f64("rho_inf")?;
    p.tolerance = r.f64("tolerance")?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_round_trip_every_field() {
        let p = VaultParams {
            pole_length: 5.1,
            n_elements: 17,
            motion_source: MotionSource::External,
            interpolation: Interpolation::Linear,
            pole_velocity: PoleVelocity::AtRest,
            tolerance: 3e-9,
            ..VaultParams::default()
        };
        let mut w = Writer::default();
        write_params(&mut w, &p);
        let mut r = Reader::new(&w.0);
        assert_eq!(read_params(&mut r).unwrap(), p);
        r.finish("parameters").unwrap();
        let mut short = Reader::new(&w.0[..w.0.len() - 1]);
        assert!(read_params(&mut short).unwrap_err().contains("tolerance"));
    }
}

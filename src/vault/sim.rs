//! PROVISIONAL: the public API of a vault run with a ballistic point mass behind it, so that the FMI layer can be
//! built in parallel. The lead replaces the body of every method with the pole engine; signatures stay.

use super::{ReferenceVault, VaultError, VaultParams};

/// Number of stations along the pole at which its shape is reported.
pub const N_SHAPE_STATIONS: usize = 11;

/// Phase of the vault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Connector active, control by the pole angle f(φ) (φ ≤ switch angle).
    PoleAngle = 1,
    /// Connector active, control by the relative height f(h_m,rel).
    RelativeHeight = 2,
    /// Pole released: the mass flies under gravity only.
    Flight = 3,
}

/// Category of a log message produced while advancing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogKind {
    /// Pole release, phase switch, h_max reached.
    Events,
    /// Newton statistics, step cuts.
    Solver,
}

/// Everything a vault reports at its current time. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Outputs {
    pub time: f64,
    pub mass_x: f64,
    pub mass_y: f64,
    pub mass_vx: f64,
    pub mass_vy: f64,
    pub mass_ax: f64,
    pub mass_ay: f64,
    pub tip_x: f64,
    pub tip_y: f64,
    /// φ, Eq. (3).
    pub chord_angle: f64,
    pub chord_length: f64,
    /// 1 − chord/L.
    pub chord_shortening: f64,
    /// h_m / L, Eq. (3).
    pub h_rel: f64,
    /// Relative position of the mass in the tip frame x2–y2 actually enforced.
    pub x_rel: f64,
    pub y_rel: f64,
    /// Force the connector exerts on the mass (global x, y) and the moment on the pole tip.
    pub connector_fx: f64,
    pub connector_fy: f64,
    pub connector_moment: f64,
    /// Reaction force of the planting box on the pole.
    pub box_fx: f64,
    pub box_fy: f64,
    pub e_kin_mass: f64,
    pub e_kin_pole: f64,
    pub e_strain: f64,
    pub e_pot: f64,
    /// Work done on the system by the connector (the vaulter's muscles) since the start.
    pub w_connector: f64,
    /// (E_kin + E_strain + E_pot) − (initial) − W_connector.
    pub e_residual: f64,
    pub phase: i32,
    pub released: bool,
    pub release_time: f64,
    /// Running maximum of the mass height since take-off and its x-position.
    pub h_max: f64,
    pub x_at_h_max: f64,
    /// 0 ≤ x_at_h_max ≤ 0.8 m (section 3).
    pub valid: bool,
    pub max_chord_shortening: f64,
    pub time_max_chord_shortening: f64,
    /// Largest bending strain |κ| R seen so far.
    pub max_bending_strain: f64,
    pub shape_x: [f64; N_SHAPE_STATIONS],
    pub shape_y: [f64; N_SHAPE_STATIONS],
}

/// One vault simulation.
#[derive(Clone, Debug)]
pub struct Vault {
    params: VaultParams,
    t: f64,
    x: [f64; 2],
    v: [f64; 2],
    ext: [f64; 4],
    ext_release: bool,
    out: Outputs,
}

impl Vault {
    /// Builds the initial state of a vault (section 2.4).
    pub fn new(params: VaultParams, reference: ReferenceVault) -> Result<Self, VaultError> {
        params.validate()?;
        let _ = reference;
        let v = [
            params.takeoff_speed * params.takeoff_angle.cos(),
            params.takeoff_speed * params.takeoff_angle.sin(),
        ];
        let mut s = Self {
            params,
            t: 0.0,
            x: [-3.0, 1.2],
            v,
            ext: [0.0; 4],
            ext_release: false,
            out: Outputs::default(),
        };
        s.update_outputs();
        Ok(s)
    }

    pub fn params(&self) -> &VaultParams {
        &self.params
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    /// Sets the external relative motion (used when `motion_source` is External): position (x_rel, y_rel) in the
    /// tip frame x2–y2 at the current time and its rate, so that inside the next `advance` the position is
    /// x_rel + dx_rel·(t − t_now); `release` = true makes the connector fail at the start of the next step.
    pub fn set_external_input(
        &mut self,
        x_rel: f64,
        y_rel: f64,
        dx_rel: f64,
        dy_rel: f64,
        release: bool,
    ) -> Result<(), VaultError> {
        for (name, v) in [
            ("x_rel", x_rel),
            ("y_rel", y_rel),
            ("der(x_rel)", dx_rel),
            ("der(y_rel)", dy_rel),
        ] {
            if !v.is_finite() {
                return Err(VaultError::InvalidInput {
                    name,
                    msg: format!("not finite: {v}"),
                });
            }
        }
        self.ext = [x_rel, y_rel, dx_rel, dy_rel];
        self.ext_release = release;
        Ok(())
    }

    /// Advances to `t_end` in internal steps of at most `params.time_step`. On error the state is exactly as
    /// before the call.
    pub fn advance(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        if !(t_end.is_finite() && t_end >= self.t) {
            return Err(VaultError::InvalidInput {
                name: "t_end",
                msg: format!("{t_end} is before {}", self.t),
            });
        }
        let g = self.params.gravity;
        let h = t_end - self.t;
        self.x[0] += self.v[0] * h;
        self.x[1] += self.v[1] * h - 0.5 * g * h * h;
        self.v[1] -= g * h;
        self.t = t_end;
        log(LogKind::Solver, "ballistic step");
        self.update_outputs();
        Ok(())
    }

    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    /// Self-contained binary form of the whole state (parameters included).
    pub fn serialize(&self, out: &mut Vec<u8>) {
        for v in [self.t, self.x[0], self.x[1], self.v[0], self.v[1]] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }

    /// Inverse of [`serialize`](Self::serialize); `reference` is the reference vault the state was run with.
    pub fn deserialize(bytes: &[u8], reference: ReferenceVault) -> Result<Self, VaultError> {
        if bytes.len() != 40 {
            return Err(VaultError::State(format!(
                "expected 40 bytes, got {}",
                bytes.len()
            )));
        }
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
        let mut s = Self::new(VaultParams::default(), reference)?;
        s.t = f(0);
        s.x = [f(1), f(2)];
        s.v = [f(3), f(4)];
        s.update_outputs();
        Ok(s)
    }

    fn update_outputs(&mut self) {
        let o = &mut self.out;
        o.time = self.t;
        o.mass_x = self.x[0];
        o.mass_y = self.x[1];
        o.mass_vx = self.v[0];
        o.mass_vy = self.v[1];
        o.mass_ay = -self.params.gravity;
        o.phase = 3;
        o.released = true;
        if self.x[1] > o.h_max {
            o.h_max = self.x[1];
            o.x_at_h_max = self.x[0];
        }
        o.valid = (0.0..=0.8).contains(&o.x_at_h_max);
    }
}

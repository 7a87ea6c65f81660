//! Vaulter.fmu's [`CoSimModel`]: the values of the table, the inputs and their derivatives, the output
//! derivatives, the start and the communication step of the technique (the switch and the release located
//! inside the step, Eq. 4 at its end).

use std::path::PathBuf;

use fmi2::{
    check_bounds, CoSimModel, Context, Description, ModelError, ModelStructure, Start, StepError,
    StepLog, VarType,
};
use polevault::vault::{Phase, Readings, ReferenceVaults};

use crate::table::{vr, Bind, ModelVariable, DESCRIPTION, VARIABLES};
use crate::{Vaulter, GUID};

/// The index of logEvents in the description's categories.
const LOG_EVENTS: usize = 2;

impl Vaulter {
    fn output_values(&self) -> crate::Out {
        match &self.technique {
            Some(_) => self.out,
            None => {
                // Before fmi2ExitInitializationMode: the outputs the start would give.
                let mut probe = self.start_technique(0.0);
                let r = probe.sense(0.0, self.phi, self.hrel, 0.0);
                self.compute(&probe, &r, 0.0, [0.0; 6])
            }
        }
    }
}

impl CoSimModel for Vaulter {
    type Binding = Bind;
    const MAGIC: u64 = 0x5641_554c_5445_5246; // "VAULTERF"
    const STATE_MAGIC: [u8; 8] = *b"VLFMUST\0";
    const STATE_VERSION: u32 = 3;

    fn guid() -> &'static str {
        GUID
    }
    fn description() -> &'static Description {
        &DESCRIPTION
    }
    fn variables() -> &'static [ModelVariable] {
        VARIABLES
    }
    fn start(v: &ModelVariable) -> Option<Start> {
        let s = v.binding.start?;
        Some(match v.ty {
            VarType::Real => Start::Real(s),
            VarType::Boolean => Start::Boolean(s != 0.0),
            VarType::Integer | VarType::Enumeration(_) => Start::Integer(s as i32),
        })
    }
    fn model_structure() -> ModelStructure {
        let mut s = fmi2::default_structure(VARIABLES);
        for (index, deps) in &mut s.outputs {
            let v = &VARIABLES[*index - 1];
            *deps = v
                .binding
                .depends_on
                .iter()
                .map(|r| {
                    VARIABLES
                        .iter()
                        .position(|w| w.vr == *r)
                        .expect("in the table")
                        + 1
                })
                .collect();
        }
        s
    }

    fn instantiate(resources: Result<PathBuf, String>) -> Result<(Self, Vec<String>), ModelError> {
        let dir = match resources {
            Ok(dir) => dir,
            Err(why) => {
                return Ok((
                    Self::builtin(),
                    vec![format!(
                        "{why}; using the built-in reference vault (and the other built-in keyframe sets)"
                    )],
                ))
            }
        };
        let (references, warnings) = ReferenceVaults::load(&dir).map_err(|e| e.to_string())?;
        Ok((Self::new(references), warnings))
    }

    fn get(&mut self, v: &ModelVariable, _cx: &Context) -> Result<f64, ModelError> {
        let o = self.output_values();
        Ok(match v.vr {
            vr::SWITCH_ANGLE => self.params.control_switch_angle,
            vr::RELEASE_HEIGHT => self.params.control_release_height,
            vr::INTERPOLATION => self.params.control_interpolation as i32 as f64,
            vr::USE_JOINT_ANGLES => f64::from(u8::from(self.use_joint_angles)),
            vr::REFERENCE => self.params.vaulter_reference as i32 as f64,
            vr::PHI => self.phi,
            vr::HREL => self.hrel,
            r if (vr::THETA1..vr::THETA1 + 6).contains(&r) => self.theta[(r - vr::THETA1) as usize],
            vr::X_REL => o.rel[0],
            vr::Y_REL => o.rel[1],
            vr::VX_REL => o.vrel[0],
            vr::VY_REL => o.vrel[1],
            vr::RELEASE => f64::from(u8::from(o.release)),
            vr::PHASE => f64::from(o.phase),
            r if (vr::BODY_X1..vr::BODY_X1 + 7).contains(&r) => {
                o.points[(r - vr::BODY_X1) as usize][0]
            }
            r if (vr::BODY_Y1..vr::BODY_Y1 + 7).contains(&r) => {
                o.points[(r - vr::BODY_Y1) as usize][1]
            }
            r => return Err(ModelError::var(r, "no value")),
        })
    }

    fn set(
        &mut self,
        values: &[(&'static ModelVariable, f64)],
        _cx: &Context,
    ) -> Result<(), ModelError> {
        let mut m = self.clone();
        for (v, x) in values {
            check_bounds(v, *x)?;
            m.set_one(v, *x).map_err(|e| ModelError::var(v.vr, e))?;
        }
        *self = m;
        Ok(())
    }

    fn set_input_derivatives(
        &mut self,
        values: &[(&'static ModelVariable, i32, f64)],
        _cx: &Context,
    ) -> Result<(), ModelError> {
        let mut d = self.der.unwrap_or_else(|| {
            // Unset rates: as without derivatives.
            let (dh, dth) = self.rates(self.prev.map_or(0.0, |p| p.0));
            let mut d = [0.0; 8];
            d[1] = dh;
            d[2..].copy_from_slice(&dth);
            d
        });
        for (v, _, x) in values {
            let k = match v.vr {
                vr::PHI => 0,
                vr::HREL => 1,
                r => 2 + (r - vr::THETA1) as usize,
            };
            d[k] = *x;
        }
        self.der = Some(d);
        Ok(())
    }

    fn output_derivatives(
        &mut self,
        vars: &[(&'static ModelVariable, i32)],
        out: &mut [f64],
        _cx: &Context,
    ) -> Result<(), ModelError> {
        let o = &self.out;
        for ((v, _), x) in vars.iter().zip(out.iter_mut()) {
            *x = match v.vr {
                vr::X_REL => o.vrel[0],
                vr::Y_REL => o.vrel[1],
                vr::VX_REL => o.arel[0],
                vr::VY_REL => o.arel[1],
                r if (vr::BODY_X1..vr::BODY_X1 + 7).contains(&r) => {
                    o.dpoints[(r - vr::BODY_X1) as usize][0]
                }
                r if (vr::BODY_Y1..vr::BODY_Y1 + 7).contains(&r) => {
                    o.dpoints[(r - vr::BODY_Y1) as usize][1]
                }
                r => return Err(ModelError::var(r, "has no output derivative")),
            };
        }
        Ok(())
    }

    fn initialize(&mut self, cx: &Context) -> Result<Vec<String>, ModelError> {
        let start_time = cx.start_time;
        let mut t = self.start_technique(start_time);
        let r = t.sense(
            start_time,
            self.phi,
            self.hrel,
            self.der.map_or(0.0, |d| d[1]),
        );
        self.out = self.compute(&t, &r, 0.0, [0.0; 6]);
        self.technique = Some(t);
        self.prev = Some((start_time, self.hrel, self.theta));
        self.der = None;
        // A keyframe set made for a scenario of parameters: say where this vaulter's own parameters depart
        // from it (the pole's and the losses' are PoleVault.fmu's).
        let set = self.params.vaulter_reference;
        let own = [
            "control.switchAngle",
            "control.releaseHeight",
            "control.interpolation",
        ];
        let differ: Vec<String> = self
            .params
            .scenario_differences(self.reference())
            .into_iter()
            .filter(|d| own.iter().any(|n| d.starts_with(&format!("{n} "))))
            .collect();
        Ok(set
            .scenario_warning("this vaulter", &differ)
            .into_iter()
            .collect())
    }

    fn do_step(
        &mut self,
        cx: &Context,
        t_end: f64,
        log: &mut dyn StepLog,
    ) -> Result<(), StepError> {
        let (t, h) = (cx.time, t_end - cx.time);
        let Some(mut tech) = self.technique else {
            return Err(StepError::Error("not initialized".into()));
        };
        let (dhrel, dtheta) = self.rates(t);
        let p = self.params.clone();
        let mut r = tech.sense(t, self.phi, self.hrel, dhrel);
        // The vault's loop inside one communication step: events at the start, the step cut at the coming
        // event, the readings extrapolated to it (Eq. 3 is linear over a step).
        let (mut tt, mut rem) = (t, h);
        for _ in 0..4 {
            let e = tech.events(&p, self.reference(), &r, rem);
            if e.switched && log.enabled(LOG_EVENTS) {
                log.log(
                    LOG_EVENTS,
                    &format!(
                        "t = {tt:.4} s: pole angle {:.2} deg passes the switch angle, control by h_m,rel = {:.4}",
                        r.phi.to_degrees(),
                        r.hrel
                    ),
                );
            }
            if e.released && log.enabled(LOG_EVENTS) {
                log.log(
                    LOG_EVENTS,
                    &format!("t = {tt:.4} s: release at h_m,rel = {:.4}", r.hrel),
                );
            }
            let hs = tech.event_step(&p, &r, rem);
            if tech.phase() == Phase::Flight || hs >= rem {
                break;
            }
            r = Readings {
                phi: r.phi + r.dphi * hs,
                hrel: r.hrel + r.dhrel * hs,
                ..r
            };
            tt += hs;
            rem -= hs;
        }
        let mut out = self.compute(&tech, &r, rem, dtheta);
        // The release at the end of the step: the rule at t + h, its look-ahead widened from a tenth to half a
        // step (5 h × EVENT_SNAP), so that a master applying vaulter.release at communication points releases
        // at the one nearest the release the built-in vault locates inside its step.
        if tech.phase() == Phase::RelativeHeight {
            let mut probe = tech;
            let ahead = Readings {
                phi: r.phi + r.dphi * rem,
                hrel: r.hrel + r.dhrel * rem,
                ..r
            };
            if probe.events(&p, self.reference(), &ahead, 5.0 * h).released {
                out.release = true;
            }
        }
        self.out = out;
        self.technique = Some(tech);
        self.prev = Some((t, self.hrel, self.theta));
        self.der = None;
        Ok(())
    }

    fn save(&self, out: &mut Vec<u8>) {
        crate::state::save(self, out)
    }

    fn load(fresh: &Self, bytes: &[u8], _cx: &Context) -> Result<Self, ModelError> {
        crate::state::load(fresh, bytes).map_err(ModelError::Message)
    }
}

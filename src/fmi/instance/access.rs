//! Variable access through the table of [`crate::fmi::variables`]: fmi2Get/Set for every type, with the type,
//! causality and state checked and a failed call changing nothing; the calculated parameters; the outputs
//! (from initialization mode on, through a preview vault); the input and output derivatives; and the
//! messages that name a variable by its FMI name and value reference.

use super::state_machine::{masks, Fail, Res};
use super::{Arg, Instance, Status};
use crate::fmi::state::MachineState;
use crate::fmi::variables::{self, Binding, Calculated, Causality, InputSlot, VarType, Variable};
use crate::vault::{Outputs, VaultError, VaultParams};

/// Ok when the clock at `t` (an FMU time) resolves the solver time step of `params` (the same rule as the
/// vault's, see [`crate::vault::TIME_RESOLUTION`]); the error names `what` and its value.
pub(crate) fn check_clock(what: &str, t: f64, params: &VaultParams) -> Result<(), String> {
    crate::vault::check_time_resolution("t", t, params.solver_time_step).map_err(|e| match e {
        VaultError::InvalidInput { msg, .. } => format!("{what} = {t:e} s refused: {msg}"),
        e => e.to_string(),
    })
}

/// A vault error, with a parameter named by its FMI variable.
pub(crate) fn describe(e: &VaultError) -> String {
    match e {
        VaultError::InvalidParameter { name, msg } => match variables::by_name(name) {
            Some(v) => format!("parameter {} (vr {}): {msg}", v.name, v.vr),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}

pub(super) fn var_label(v: &Variable) -> String {
    format!("{} (vr {})", v.name, v.vr)
}

pub(super) fn lookup(vr: u32) -> Result<&'static Variable, Fail> {
    variables::by_vr(vr).ok_or_else(|| Fail::error(format!("unknown value reference {vr}")))
}

pub(super) fn check_access(v: &Variable, family: &str) -> Result<(), Fail> {
    if v.ty.access_name() != family {
        return Err(Fail::error(format!(
            "{} is of type {}; use fmi2Get{}/fmi2Set{}",
            var_label(v),
            match v.ty {
                VarType::Enumeration(e) => e,
                t => t.access_name(),
            },
            v.ty.access_name(),
            v.ty.access_name()
        )));
    }
    Ok(())
}

pub(super) fn check_len<T, U>(vr: &[T], values: &[U]) -> Result<(), Fail> {
    if vr.len() != values.len() {
        return Err(Fail::error(format!(
            "{} value references but {} values",
            vr.len(),
            values.len()
        )));
    }
    Ok(())
}

/// The FMU has no String variables: every value reference is unknown or of another type (an error naming it).
pub(super) fn no_string_variables(vr: &[u32]) -> Res {
    for r in vr {
        check_access(lookup(*r)?, "String")?;
    }
    Ok(Status::Ok)
}
impl Instance {
    pub(super) fn calculated(&mut self) -> Result<Calculated, String> {
        if let Some((p, r)) = &self.calc {
            if *p == self.model.params {
                return r.clone();
            }
        }
        let r = self
            .check_profile()
            .and_then(|()| Calculated::of(&self.model.params).map_err(|e| describe(&e)));
        self.calc = Some((self.model.params.clone(), r.clone()));
        r
    }

    pub(super) fn outputs(&mut self) -> Result<&Outputs, String> {
        if self.model.vault.is_none() && self.preview.is_none() {
            if self.model.machine != MachineState::InitializationMode {
                return Err(format!(
                    "outputs are computed from fmi2EnterInitializationMode on (state {})",
                    self.model.machine.name()
                ));
            }
            self.check_profile()?;
            let v = self
                .model
                .initial_vault(self.reference.get(self.model.params.vaulter_reference))
                .map_err(|e| describe(&e))?;
            self.preview = Some(v);
        }
        match (&self.model.vault, &self.preview) {
            (Some(v), _) | (None, Some(v)) => Ok(v.outputs()),
            (None, None) => Err("no outputs".into()),
        }
    }

    pub(super) fn read(&mut self, v: &Variable) -> Result<f64, Fail> {
        let label = || var_label(v);
        Ok(match v.binding {
            Binding::Param { get, .. } => get(&self.model.params),
            Binding::Calculated(get) => get(&self
                .calculated()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?),
            Binding::Input(InputSlot::XRel) => self.model.inputs.at(self.model.time)[0],
            Binding::Input(InputSlot::YRel) => self.model.inputs.at(self.model.time)[1],
            Binding::Input(InputSlot::Release) => f64::from(u8::from(self.model.inputs.release)),
            Binding::OutReal(get) => get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?),
            Binding::OutInt(get) => f64::from(get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?)),
            Binding::OutBool(get) => f64::from(u8::from(get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?))),
        })
    }

    pub(super) fn get<T>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&mut [T]>,
        convert: fn(f64) -> T,
    ) -> Status {
        self.call(func, masks::GET_VALUES, |s| {
            let vr = vr?;
            let values = values?;
            check_len(vr, values)?;
            for (r, out) in vr.iter().zip(values.iter_mut()) {
                let v = lookup(*r)?;
                check_access(v, family)?;
                *out = convert(s.read(v)?);
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        self.get("fmi2GetReal", "Real", vr, values, |x| x)
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetInteger", "Integer", vr, values, |x| x as i32)
    }

    /// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
    pub fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetBoolean", "Boolean", vr, values, |x| {
            i32::from(x != 0.0)
        })
    }

    /// fmi2GetString: the FMU has no String variables.
    pub fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status {
        self.call("fmi2GetString", masks::GET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            no_string_variables(vr)
        })
    }

    /// Checks that `v` may be set now.
    pub(super) fn check_settable(&self, v: &Variable) -> Result<(), Fail> {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => {
                if matches!(
                    self.model.machine,
                    MachineState::Instantiated | MachineState::InitializationMode
                ) {
                    Ok(())
                } else {
                    Err(Fail::error(format!(
                        "{} is a fixed parameter; it cannot be set after initialization (state {})",
                        var_label(v),
                        self.model.machine.name()
                    )))
                }
            }
            Causality::CalculatedParameter | Causality::Output => Err(Fail::error(format!(
                "{} is a {} and cannot be set",
                var_label(v),
                v.causality.name()
            ))),
        }
    }

    /// Validates every value on copies of the parameters and inputs, then commits them together: a call that
    /// fails changes nothing.
    pub(super) fn set<T: Copy>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&[T]>,
        apply: fn(&Variable, T, &mut VaultParams, &mut variables::Inputs) -> Result<(), String>,
    ) -> Status {
        self.call(func, masks::SET_VALUES, |s| {
            let vr = vr?;
            let values = values?;
            check_len(vr, values)?;
            let mut params = s.model.params.clone();
            let mut inputs = s.model.inputs;
            if vr
                .iter()
                .any(|r| matches!(lookup(*r).map(|v| v.binding), Ok(Binding::Input(_))))
            {
                inputs.advance_to(s.model.time);
            }
            for (r, x) in vr.iter().zip(values) {
                let v = lookup(*r)?;
                check_access(v, family)?;
                s.check_settable(v)?;
                apply(v, *x, &mut params, &mut inputs)
                    .map_err(|m| Fail::error(format!("{}: {m}", var_label(v))))?;
            }
            // The preview vault depends on the parameters and, with an external driver, on the inputs (its
            // starting posture).
            if params != s.model.params || inputs != s.model.inputs {
                s.preview = None;
            }
            s.model.params = params;
            s.model.inputs = inputs;
            Ok(Status::Ok)
        })
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        self.set("fmi2SetReal", "Real", vr, values, |v, x, p, i| {
            if !x.is_finite() {
                return Err(format!("value {x} is not finite"));
            }
            match v.binding {
                Binding::Param { set, .. } => set(p, x),
                Binding::Input(InputSlot::XRel) => {
                    i.x_rel = x;
                    Ok(())
                }
                Binding::Input(InputSlot::YRel) => {
                    i.y_rel = x;
                    Ok(())
                }
                _ => Err("not a settable Real".into()),
            }
        })
    }

    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set(
            "fmi2SetInteger",
            "Integer",
            vr,
            values,
            |v, x, p, _| match v.binding {
                Binding::Param { set, .. } => set(p, f64::from(x)),
                _ => Err("not a settable Integer".into()),
            },
        )
    }

    /// fmi2SetBoolean (any non-zero value is fmi2True).
    pub fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set(
            "fmi2SetBoolean",
            "Boolean",
            vr,
            values,
            |v, x, _, i| match v.binding {
                Binding::Input(InputSlot::Release) => {
                    i.release = x != 0;
                    Ok(())
                }
                _ => Err("not a settable Boolean".into()),
            },
        )
    }

    /// fmi2SetString: the FMU has no String variables.
    pub fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status {
        self.call("fmi2SetString", masks::SET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            no_string_variables(vr)
        })
    }

    /// fmi2SetRealInputDerivatives: first derivatives of input.xRel and input.yRel, used for a linear input
    /// inside the next communication steps (until set again). From the first call on, the input's rate is
    /// the derivative given (otherwise the vault estimates it from the values at the communication points).
    pub fn set_real_input_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&[f64]>,
    ) -> Status {
        self.call(
            "fmi2SetRealInputDerivatives",
            masks::SET_REAL_INPUT_DERIVATIVES,
            |s| {
                let (vr, order, values) = (vr?, order?, values?);
                check_len(vr, order)?;
                check_len(vr, values)?;
                let mut inputs = s.model.inputs;
                for ((r, o), x) in vr.iter().zip(order).zip(values) {
                    let v = lookup(*r)?;
                    let slot = match v.binding {
                        Binding::Input(slot @ (InputSlot::XRel | InputSlot::YRel)) => slot,
                        _ => {
                            return Err(Fail::error(format!(
                            "{} is not a continuous Real input; only input.xRel and input.yRel \
                                 take derivatives",
                            var_label(v)
                        )))
                        }
                    };
                    if !(1..=2).contains(o) {
                        return Err(Fail::error(format!(
                            "{}: derivative order {o} is not supported (orders 1 and 2)",
                            var_label(v)
                        )));
                    }
                    if !x.is_finite() {
                        return Err(Fail::error(format!(
                            "{}: derivative {x} is not finite",
                            var_label(v)
                        )));
                    }
                    inputs.advance_to(s.model.time);
                    let k = usize::from(slot != InputSlot::XRel);
                    if *o == 2 {
                        inputs.dd_rel[k] = *x;
                        inputs.second_given[k] = true;
                    } else if k == 0 {
                        inputs.dx_rel = *x;
                        inputs.derivative_given[0] = true;
                    } else {
                        inputs.dy_rel = *x;
                        inputs.derivative_given[1] = true;
                    }
                }
                s.model.inputs = inputs;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2GetRealOutputDerivatives, order 1 of every Real output: exact for mass.x, mass.y (the velocity)
    /// and mass.vx, mass.vy (the acceleration); 0 for the discrete ones (constant between events); for the
    /// other continuous ones the backward difference over the last communication step, (y(t) − y(t − h)) / h,
    /// and before the first step the forward difference over one solver step (taken on a copy of the vault,
    /// with the inputs as they are).
    pub fn get_real_output_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&mut [f64]>,
    ) -> Status {
        self.call(
            "fmi2GetRealOutputDerivatives",
            masks::GET_REAL_OUTPUT_DERIVATIVES,
            |s| {
                let (vr, order, values) = (vr?, order?, values?);
                check_len(vr, order)?;
                check_len(vr, values)?;
                for (r, o) in vr.iter().zip(order) {
                    let v = lookup(*r)?;
                    if !matches!(v.binding, Binding::OutReal(_)) {
                        return Err(Fail::error(format!(
                            "{} is not a Real output; output derivatives are those of the Real outputs",
                            var_label(v)
                        )));
                    }
                    if *o != 1 {
                        return Err(Fail::error(format!(
                            "{}: derivative order {o} is not supported (maxOutputDerivativeOrder = 1)",
                            var_label(v)
                        )));
                    }
                }
                let rates = s.output_rates().map_err(Fail::error)?;
                let out = s.outputs().map_err(Fail::error)?;
                let index = |r: u32| variables::real_outputs().position(|(v, _)| v.vr == r);
                for (r, x) in vr.iter().zip(values.iter_mut()) {
                    let v = lookup(*r)?;
                    *x = match variables::output_derivative(*r, out) {
                        Some(d) => d,
                        None if v.variability != variables::Variability::Continuous => 0.0,
                        None => index(*r).map_or(0.0, |k| rates[k]),
                    };
                }
                Ok(Status::Ok)
            },
        )
    }

    /// The rates of every Real output (`real_outputs` order): backward difference over the last step, or
    /// forward over one solver step before the first.
    fn output_rates(&mut self) -> Result<Vec<f64>, String> {
        let Some(vault) = self.model.vault.as_ref() else {
            return Err(
                "no vault (output derivatives are available after fmi2ExitInitializationMode)"
                    .into(),
            );
        };
        let now = variables::real_output_values(vault.outputs());
        let (t0, then) = &self.model.step_start;
        let t = self.model.time;
        if !then.is_empty() && t > *t0 {
            return Ok(now
                .iter()
                .zip(then)
                .map(|(a, b)| (a - b) / (t - t0))
                .collect());
        }
        let mut ahead = vault.clone();
        let dt = self.model.params.solver_time_step;
        if self.model.params.vaulter_motion_source == crate::vault::MotionSource::External {
            let mut i = self.model.inputs;
            i.advance_to(t);
            let [x, y] = i.at(t);
            ahead
                .set_external(x, y, i.rates(), i.accelerations(), i.release)
                .map_err(|e| {
                    format!(
                        "the inputs do not allow a step to estimate the rates: {}",
                        describe(&e)
                    )
                })?;
        }
        ahead
            .advance(ahead.time() + dt, &mut |_, _| {})
            .map_err(|e| format!("no step to estimate the rates from: {}", describe(&e)))?;
        let next = variables::real_output_values(ahead.outputs());
        Ok(next.iter().zip(&now).map(|(a, b)| (a - b) / dt).collect())
    }

    /// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
    pub fn get_directional_derivative(&mut self) -> Status {
        self.call(
            "fmi2GetDirectionalDerivative",
            masks::GET_DIRECTIONAL_DERIVATIVE,
            |_| {
                Err(Fail::error(
                    "directional derivatives are not provided (providesDirectionalDerivative = false)",
                ))
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{new, Recorder};
    use super::*;

    #[test]
    fn a_failed_set_changes_nothing() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        let st = i.set_real(Ok(&[1, 2, 9999]), Ok(&[5.0, 0.03, 1.0]));
        assert_eq!(st, Status::Error);
        assert_eq!(i.model.params, VaultParams::default());
        assert!(rec.0.lock().unwrap().last().unwrap().2.contains("9999"));
    }

    /// A step that cannot be taken: an external driver asks the connector for a 1.5 m jump in 10 ms.

    #[test]
    fn outputs_in_initialization_mode_and_parameter_errors_name_the_variable() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let mut y = [0.0];
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Ok);
        // Thicker wall than radius: the preview vault and fmi2ExitInitializationMode refuse it.
        assert_eq!(i.set_real(Ok(&[3]), Ok(&[0.05])), Status::Ok);
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(msg.contains("pole.thickness (vr 3)"), "{msg}");
        assert_eq!(i.machine_state(), MachineState::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.set_integer(Ok(&[7]), Ok(&[1])), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.starts_with("fmi2ExitInitializationMode: parameter pole.nElements (vr 7)"),
            "{msg}"
        );
    }

    #[test]
    fn calculated_parameters_follow_the_parameters() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let mut ei = [0.0];
        assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei)), Status::Ok);
        assert_eq!(i.set_real(Ok(&[6]), Ok(&[2.0 * 37.5e9])), Status::Ok);
        let mut ei2 = [0.0];
        assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei2)), Status::Ok);
        assert!((ei2[0] / ei[0] - 2.0).abs() < 1e-12);
    }
}

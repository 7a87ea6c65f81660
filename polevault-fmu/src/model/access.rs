//! PoleVault's values through the table of [`crate::variables`]: parameters, calculated parameters, inputs and
//! outputs (from initialization mode on, through a preview vault), the input derivatives (orders 1 and 2) and
//! the output derivatives. The slave has checked type, causality and state; what is checked here is the
//! values, and a failed call changes nothing.

use fmi2::{Context, MachineState, ModelError, Variable};
use polevault::vault::{MotionSource, Outputs, PARAMETERS};

use super::{check_profile, describe, PoleVault};
use crate::variables::{self, Binding, Calculated, InputSlot, Variability};

impl PoleVault {
    pub(crate) fn calculated(&mut self) -> Result<Calculated, String> {
        let params = self.effective()?;
        if let Some((p, r)) = &self.calc {
            if *p == params {
                return r.clone();
            }
        }
        let r = check_profile(&params, &self.profile)
            .and_then(|()| Calculated::of(&params).map_err(|e| describe(&e)));
        self.calc = Some((params, r.clone()));
        r
    }

    pub(crate) fn outputs(&mut self, cx: &Context) -> Result<&Outputs, String> {
        if self.vault.is_none() && self.preview.is_none() {
            if cx.machine != MachineState::InitializationMode {
                return Err(format!(
                    "outputs are computed from fmi2EnterInitializationMode on (state {})",
                    cx.machine.name()
                ));
            }
            let params = self.effective()?;
            check_profile(&params, &self.profile)?;
            let v = self
                .initial_vault(&params, cx.start_time)
                .map_err(|e| describe(&e))?;
            self.preview = Some(v);
        }
        match (&self.vault, &self.preview) {
            (Some(v), _) | (None, Some(v)) => Ok(v.outputs()),
            (None, None) => Err("no outputs".into()),
        }
    }

    pub(super) fn read(&mut self, v: &Variable<Binding>, cx: &Context) -> Result<f64, String> {
        Ok(match v.binding {
            Binding::Param { get, .. } => get(&self.effective()?),
            Binding::ApplyScenario => f64::from(u8::from(self.apply_scenario)),
            Binding::Constant(x) => x,
            Binding::Calculated(get) => get(&self.calculated()?),
            Binding::Input(InputSlot::XRel) => self.inputs.at(cx.time)[0],
            Binding::Input(InputSlot::YRel) => self.inputs.at(cx.time)[1],
            Binding::Input(InputSlot::Release) => f64::from(u8::from(self.inputs.release)),
            Binding::OutReal { get, .. } => get(self.outputs(cx)?),
            Binding::OutInt(get) => f64::from(get(self.outputs(cx)?)),
            Binding::OutBool(get) => f64::from(u8::from(get(self.outputs(cx)?))),
        })
    }

    /// Validates every value on copies of the parameters and inputs, then commits them together.
    pub(super) fn write(
        &mut self,
        values: &[(&'static Variable<Binding>, f64)],
        cx: &Context,
    ) -> Result<(), ModelError> {
        let mut params = self.params.clone();
        let (mut apply, mut host_set) = (self.apply_scenario, self.host_set);
        let mut inputs = self.inputs;
        if values
            .iter()
            .any(|(v, _)| matches!(v.binding, Binding::Input(_)))
        {
            inputs.advance_to(cx.time);
        }
        for (v, x) in values {
            let r = match v.binding {
                Binding::Param { set, .. } => {
                    let k = PARAMETERS
                        .iter()
                        .position(|i| i.name == v.name)
                        .expect("a parameter of the list");
                    host_set |= 1 << k;
                    set(&mut params, *x)
                }
                Binding::ApplyScenario => {
                    apply = *x != 0.0;
                    Ok(())
                }
                Binding::Input(InputSlot::XRel) => {
                    inputs.value[0] = *x;
                    Ok(())
                }
                Binding::Input(InputSlot::YRel) => {
                    inputs.value[1] = *x;
                    Ok(())
                }
                Binding::Input(InputSlot::Release) => {
                    inputs.release = *x != 0.0;
                    Ok(())
                }
                _ => Err("not settable".to_owned()),
            };
            r.map_err(|m| ModelError::var(v.vr, m))?;
        }
        // The preview vault depends on the parameters and, with an external driver, on the inputs (its
        // starting posture).
        if params != self.params
            || inputs != self.inputs
            || (apply, host_set) != (self.apply_scenario, self.host_set)
        {
            self.preview = None;
        }
        self.params = params;
        (self.apply_scenario, self.host_set) = (apply, host_set);
        self.inputs = inputs;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: derivatives of input.xRel and input.yRel, orders 1 and 2. They hold from
    /// the current communication point on (until set again): the relative position is then a polynomial in time.
    pub(super) fn write_derivatives(
        &mut self,
        values: &[(&'static Variable<Binding>, i32, f64)],
        cx: &Context,
    ) -> Result<(), ModelError> {
        let mut inputs = self.inputs;
        for (v, o, x) in values {
            let k = match v.binding {
                Binding::Input(InputSlot::XRel) => 0,
                Binding::Input(InputSlot::YRel) => 1,
                _ => return Err(ModelError::var(v.vr, "takes no derivatives")),
            };
            inputs.advance_to(cx.time);
            if *o == 2 {
                inputs.acc[k] = *x;
                inputs.acc_given[k] = true;
            } else {
                inputs.rate[k] = *x;
                inputs.rate_given[k] = true;
            }
        }
        self.inputs = inputs;
        Ok(())
    }

    /// fmi2GetRealOutputDerivatives, order 1 of Real outputs: exact for mass.x, mass.y (the velocity) and
    /// mass.vx, mass.vy (the acceleration); 0 for the discrete ones (constant between events); for the other
    /// continuous ones the backward difference over the last communication step, (y(t) − y(t − h)) / h, and
    /// before the first step the forward difference over one solver step (taken on a copy of the vault, with
    /// the inputs as they are).
    pub(super) fn derivatives(
        &mut self,
        vars: &[(&'static Variable<Binding>, i32)],
        out: &mut [f64],
        cx: &Context,
    ) -> Result<(), String> {
        let rates = self.output_rates(cx)?;
        let now = self.outputs(cx)?;
        let index = |r: u32| variables::real_outputs().position(|(v, _)| v.vr == r);
        for ((v, _), x) in vars.iter().zip(out.iter_mut()) {
            *x = match variables::output_derivative(v.vr, now) {
                Some(d) => d,
                None if v.variability != Variability::Continuous => 0.0,
                None => index(v.vr).map_or(0.0, |k| rates[k]),
            };
        }
        Ok(())
    }

    /// The rates of every Real output (`real_outputs` order): backward difference over the last step, or
    /// forward over one solver step before the first.
    fn output_rates(&self, cx: &Context) -> Result<Vec<f64>, String> {
        let Some(vault) = self.vault.as_ref() else {
            return Err(
                "no vault (output derivatives are available after fmi2ExitInitializationMode)"
                    .into(),
            );
        };
        let now = variables::real_output_values(vault.outputs());
        let (t0, then) = &self.step_start;
        let t = cx.time;
        if !then.is_empty() && t > *t0 {
            return Ok(now
                .iter()
                .zip(then)
                .map(|(a, b)| (a - b) / (t - t0))
                .collect());
        }
        let mut ahead = vault.clone();
        let dt = self.params.solver_time_step;
        if self.params.vaulter_motion_source == MotionSource::External {
            ahead.set_inputs(&self.inputs).map_err(|e| {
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
}

//! Variable access through the model's table: fmi2Get/Set for every type (the type, causality and state
//! checked by the slave, the values by the model; a failed call changes nothing), the input and output
//! derivatives, and the messages that name a variable by its FMI name and value reference.

use super::Slave;
use crate::model::{CoSimModel, ModelError};
use crate::status::{masks, Arg, Fail, MachineState, Res, Status};
use crate::variable::{by_vr, Causality, VarType, Variability, Variable};

type Var<M> = Variable<<M as CoSimModel>::Binding>;

/// The text of a model error; `v` is the variable the call was about, if any.
pub(crate) fn model_message<M: CoSimModel>(e: ModelError, v: Option<&Var<M>>) -> String {
    match e {
        ModelError::Message(m) => match v {
            Some(v) => format!("{}: {m}", v.label()),
            None => m,
        },
        ModelError::Variable { vr, message } => match by_vr(M::variables(), vr) {
            Some(w) => format!("{}: {message}", w.label()),
            None => format!("vr {vr}: {message}"),
        },
    }
}

/// Ok when `x` lies within the bounds of `v` (Reals and Integers); the error says which bound it passes.
pub fn check_bounds<B>(v: &Variable<B>, x: f64) -> Result<(), ModelError> {
    if v.ty == VarType::Boolean {
        return Ok(());
    }
    if let Some(lo) = v.min {
        if x < lo {
            return Err(ModelError::var(
                v.vr,
                format!("{x} is below the minimum {lo}"),
            ));
        }
    }
    if let Some(hi) = v.max {
        if x > hi {
            return Err(ModelError::var(
                v.vr,
                format!("{x} is above the maximum {hi}"),
            ));
        }
    }
    Ok(())
}

fn lookup<M: CoSimModel>(vr: u32) -> Result<&'static Var<M>, Fail> {
    by_vr(M::variables(), vr).ok_or_else(|| Fail::error(format!("unknown value reference {vr}")))
}

fn check_family<B>(v: &Variable<B>, family: &str) -> Result<(), Fail> {
    if v.ty.access_name() != family {
        let f = v.ty.access_name();
        return Err(Fail::error(format!(
            "{} is of type {}; use fmi2Get{f}/fmi2Set{f}",
            v.label(),
            v.ty.type_name(),
        )));
    }
    Ok(())
}

fn check_len<T, U>(a: &[T], b: &[U]) -> Result<(), Fail> {
    if a.len() != b.len() {
        return Err(Fail::error(format!(
            "{} value references but {} values",
            a.len(),
            b.len()
        )));
    }
    Ok(())
}

fn real_value(x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("value {x} is not finite"))
    }
}

impl<M: CoSimModel> Slave<M> {
    fn fail(e: ModelError, v: Option<&Var<M>>) -> Fail {
        Fail::error(model_message::<M>(e, v))
    }

    fn get<T>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&mut [T]>,
        convert: fn(f64) -> T,
    ) -> Status {
        self.call(func, masks::GET_VALUES, |s| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            let cx = s.cx();
            for (r, out) in vr.iter().zip(values.iter_mut()) {
                let v = lookup::<M>(*r)?;
                check_family(v, family)?;
                *out = convert(s.s.model.get(v, &cx).map_err(|e| Self::fail(e, Some(v)))?);
            }
            Ok(Status::Ok)
        })
    }

    fn check_settable(&self, v: &Var<M>) -> Result<(), Fail> {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter
                if matches!(
                    self.s.machine,
                    MachineState::Instantiated | MachineState::InitializationMode
                ) =>
            {
                Ok(())
            }
            Causality::Parameter => Err(Fail::error(format!(
                "{} is a fixed parameter; it cannot be set after initialization (state {})",
                v.label(),
                self.s.machine.name()
            ))),
            c => Err(Fail::error(format!(
                "{} is a {} and cannot be set",
                v.label(),
                c.name()
            ))),
        }
    }

    fn set<T: Copy>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&[T]>,
        convert: fn(T) -> Result<f64, String>,
    ) -> Status {
        self.call(func, masks::SET_VALUES, |s| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            let mut batch = Vec::with_capacity(vr.len());
            for (r, x) in vr.iter().zip(values) {
                let v = lookup::<M>(*r)?;
                check_family(v, family)?;
                s.check_settable(v)?;
                let x = convert(*x).map_err(|m| Fail::error(format!("{}: {m}", v.label())))?;
                batch.push((v, x));
            }
            let cx = s.cx();
            s.s.model
                .set(&batch, &cx)
                .map_err(|e| Self::fail(e, None))?;
            Ok(Status::Ok)
        })
    }

    /// A get or set of String variables: none of this crate's models has one, so every value reference is
    /// unknown or of another type (an error naming it).
    fn no_strings(
        &mut self,
        func: &'static str,
        allowed: u32,
        vr: Arg<&[u32]>,
        n: Arg<usize>,
    ) -> Status {
        self.call(func, allowed, |_| {
            let (vr, n) = (vr?, n?);
            if vr.len() != n {
                return Err(Fail::error(format!(
                    "{} value references but {n} values",
                    vr.len()
                )));
            }
            for r in vr {
                check_family(lookup::<M>(*r)?, "String")?;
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
    /// fmi2GetString (the value type is opaque: no String variables).
    pub fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status {
        self.no_strings(
            "fmi2GetString",
            masks::GET_VALUES,
            vr,
            values.map(|v| v.len()),
        )
    }
    /// fmi2SetReal.
    pub fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        self.set("fmi2SetReal", "Real", vr, values, real_value)
    }
    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set("fmi2SetInteger", "Integer", vr, values, |x| {
            Ok(f64::from(x))
        })
    }
    /// fmi2SetBoolean (any non-zero value is fmi2True).
    pub fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set("fmi2SetBoolean", "Boolean", vr, values, |x| {
            Ok(f64::from(u8::from(x != 0)))
        })
    }
    /// fmi2SetString.
    pub fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status {
        self.no_strings(
            "fmi2SetString",
            masks::SET_VALUES,
            vr,
            values.map(|v| v.len()),
        )
    }

    /// fmi2SetRealInputDerivatives: Real inputs, orders up to the description's
    /// `max_input_derivative_order`, finite values; the model takes them all or none.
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
                let max = M::description().max_input_derivative_order;
                let mut batch = Vec::with_capacity(vr.len());
                for ((r, o), x) in vr.iter().zip(order).zip(values) {
                    let v = lookup::<M>(*r)?;
                    let continuous = v.variability == Variability::Continuous;
                    if !(v.causality == Causality::Input && v.ty == VarType::Real && continuous) {
                        return Err(Fail::error(format!(
                            "{} is not a continuous Real input; only those take derivatives",
                            v.label()
                        )));
                    }
                    if !(1..=max).contains(o) {
                        return Err(Fail::error(format!(
                            "{}: derivative order {o} is not supported (orders 1 to {max})",
                            v.label()
                        )));
                    }
                    if !x.is_finite() {
                        return Err(Fail::error(format!(
                            "{}: derivative {x} is not finite",
                            v.label()
                        )));
                    }
                    batch.push((v, *o, *x));
                }
                let cx = s.cx();
                s.s.model
                    .set_input_derivatives(&batch, &cx)
                    .map_err(|e| Self::fail(e, None))?;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2GetRealOutputDerivatives: Real outputs, orders up to maxOutputDerivativeOrder.
    pub fn get_real_output_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&mut [f64]>,
    ) -> Status {
        self.call("fmi2GetRealOutputDerivatives", masks::GET_REAL_OUTPUT_DERIVATIVES, |s| {
            let (vr, order, values) = (vr?, order?, values?);
            check_len(vr, order)?;
            check_len(vr, values)?;
            let max = M::description().max_output_derivative_order;
            let mut batch = Vec::with_capacity(vr.len());
            for (r, o) in vr.iter().zip(order) {
                let v = lookup::<M>(*r)?;
                if !(v.causality == Causality::Output && v.ty == VarType::Real) {
                    return Err(Fail::error(format!(
                        "{} is not a Real output; output derivatives are those of the Real outputs",
                        v.label()
                    )));
                }
                if !(1..=max).contains(o) {
                    return Err(Fail::error(format!(
                        "{}: derivative order {o} is not supported (maxOutputDerivativeOrder = {max})",
                        v.label()
                    )));
                }
                batch.push((v, *o));
            }
            let cx = s.cx();
            s.s.model.output_derivatives(&batch, values, &cx).map_err(|e| Self::fail(e, None))?;
            Ok(Status::Ok)
        })
    }

    /// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
    pub fn get_directional_derivative(&mut self) -> Status {
        self.call(
            "fmi2GetDirectionalDerivative",
            masks::GET_DIRECTIONAL_DERIVATIVE,
            |_| -> Res {
                Err(Fail::error(
                "directional derivatives are not provided (providesDirectionalDerivative = false)",
            ))
            },
        )
    }
}

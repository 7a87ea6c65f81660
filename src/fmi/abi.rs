//! THE interface between the C boundary ([`super::ffi`]) and an FMU instance in safe Rust: the trait
//! [`Fmi2Instance`], one method per FMI 2.0 Co-Simulation function, taking slices and references instead of C
//! pointers (an argument the boundary found NULL or refused is an `Err(`[`NullArg`](super::NullArg)`)`, which the instance
//! reports and refuses like any bad argument).
//!
//! [`super::ffi`] is generic over this trait: the 34 exports, the panic boundary, the per-instance lock, the
//! FMU-state handle table with generations, fallible allocation and the `ptr::write` of every output are
//! written once, and `fmi2_exports!(Type)` instantiates them for one instance type in a cdylib. PoleVault's
//! [`super::Instance`] implements it (below), and so does every model built on [`super::cosim::Slave`]
//! (Vaulter.fmu).

use super::instance::{Arg, Instance, Logger, StateHandle, Status};

/// One FMU instance as the C boundary drives it. Every method checks the state machine and its arguments,
/// logs why it failed and returns the status; none may assume anything of the host.
pub trait Fmi2Instance: Send + Sized + 'static {
    /// Magic number at the start of the C component (8 ASCII bytes): a component of another model type
    /// (another FMU loaded in the same process) is refused, not trusted.
    const MAGIC: u64;

    /// fmi2Instantiate; `None` (NULL) after logging why.
    fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: Option<Box<dyn Logger>>,
    ) -> Option<Self>;
    /// After a panic caught at the C boundary: log it and refuse everything but fmi2FreeInstance.
    fn enter_fatal(&mut self, func: &str, panic_message: &str);
    /// Logs an error for a call whose arguments could not even be read.
    fn log_error(&self, msg: &str);

    /// fmi2SetDebugLogging (`None` entries are NULL category pointers).
    fn set_debug_logging(&mut self, on: bool, categories: Arg<&[Option<String>]>) -> Status;
    /// fmi2SetupExperiment.
    fn setup_experiment(
        &mut self,
        tol_defined: bool,
        tol: f64,
        start: f64,
        stop_defined: bool,
        stop: f64,
    ) -> Status;
    /// fmi2EnterInitializationMode.
    fn enter_initialization_mode(&mut self) -> Status;
    /// fmi2ExitInitializationMode.
    fn exit_initialization_mode(&mut self) -> Status;
    /// fmi2Terminate.
    fn terminate(&mut self) -> Status;
    /// fmi2Reset.
    fn reset(&mut self) -> Status;

    /// fmi2GetReal.
    fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status;
    /// fmi2GetInteger.
    fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status;
    /// fmi2GetBoolean.
    fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status;
    /// fmi2GetString (the value type is opaque: these FMUs have no String variables).
    fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status;
    /// fmi2SetReal.
    fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status;
    /// fmi2SetInteger.
    fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status;
    /// fmi2SetBoolean.
    fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status;
    /// fmi2SetString.
    fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status;

    /// fmi2GetFMUstate (`*state` NULL: a new state; else overwrite it). Handles are the instance's own.
    fn get_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status;
    /// fmi2SetFMUstate.
    fn set_fmu_state(&mut self, state: StateHandle) -> Status;
    /// fmi2FreeFMUstate.
    fn free_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status;
    /// fmi2SerializedFMUstateSize.
    fn serialized_fmu_state_size(&mut self, state: StateHandle, size: Arg<&mut usize>) -> Status;
    /// fmi2SerializeFMUstate.
    fn serialize_fmu_state(&mut self, state: StateHandle, buffer: Arg<&mut [u8]>) -> Status;
    /// fmi2DeSerializeFMUstate.
    fn deserialize_fmu_state(&mut self, bytes: Arg<&[u8]>, state: Arg<&mut StateHandle>) -> Status;
    /// fmi2GetDirectionalDerivative.
    fn get_directional_derivative(&mut self) -> Status;

    /// fmi2SetRealInputDerivatives.
    fn set_real_input_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&[f64]>,
    ) -> Status;
    /// fmi2GetRealOutputDerivatives.
    fn get_real_output_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&mut [f64]>,
    ) -> Status;
    /// fmi2DoStep.
    fn do_step(&mut self, current: f64, step: f64, no_set_fmu_state_prior: bool) -> Status;
    /// fmi2CancelStep.
    fn cancel_step(&mut self) -> Status;
    /// fmi2GetStatus.
    fn get_status(&mut self, kind: i32, value: Arg<&mut Status>) -> Status;
    /// fmi2GetRealStatus.
    fn get_real_status(&mut self, kind: i32, value: Arg<&mut f64>) -> Status;
    /// fmi2GetIntegerStatus.
    fn get_integer_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status;
    /// fmi2GetBooleanStatus.
    fn get_boolean_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status;
    /// fmi2GetStringStatus.
    fn get_string_status<T>(&mut self, kind: i32, value: Arg<&mut T>) -> Status;
}

/// PoleVault.fmu: the trait is its inherent API.
impl Fmi2Instance for Instance {
    const MAGIC: u64 = 0x504f_4c45_5641_554c; // "POLEVAUL"

    fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: Option<Box<dyn Logger>>,
    ) -> Option<Self> {
        Instance::instantiate(name, fmu_type, guid, resource_location, logging_on, logger)
    }
    fn enter_fatal(&mut self, func: &str, panic_message: &str) {
        Instance::enter_fatal(self, func, panic_message)
    }
    fn log_error(&self, msg: &str) {
        Instance::log_error(self, msg)
    }
    fn set_debug_logging(&mut self, on: bool, categories: Arg<&[Option<String>]>) -> Status {
        Instance::set_debug_logging(self, on, categories)
    }
    fn setup_experiment(&mut self, td: bool, tol: f64, start: f64, sd: bool, stop: f64) -> Status {
        Instance::setup_experiment(self, td, tol, start, sd, stop)
    }
    fn enter_initialization_mode(&mut self) -> Status {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Status {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> Status {
        Instance::terminate(self)
    }
    fn reset(&mut self) -> Status {
        Instance::reset(self)
    }
    fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        Instance::get_real(self, vr, values)
    }
    fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        Instance::get_integer(self, vr, values)
    }
    fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        Instance::get_boolean(self, vr, values)
    }
    fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status {
        Instance::get_string(self, vr, values)
    }
    fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        Instance::set_real(self, vr, values)
    }
    fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        Instance::set_integer(self, vr, values)
    }
    fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        Instance::set_boolean(self, vr, values)
    }
    fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status {
        Instance::set_string(self, vr, values)
    }
    fn get_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        Instance::get_fmu_state(self, state)
    }
    fn set_fmu_state(&mut self, state: StateHandle) -> Status {
        Instance::set_fmu_state(self, state)
    }
    fn free_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        Instance::free_fmu_state(self, state)
    }
    fn serialized_fmu_state_size(&mut self, state: StateHandle, size: Arg<&mut usize>) -> Status {
        Instance::serialized_fmu_state_size(self, state, size)
    }
    fn serialize_fmu_state(&mut self, state: StateHandle, buffer: Arg<&mut [u8]>) -> Status {
        Instance::serialize_fmu_state(self, state, buffer)
    }
    fn deserialize_fmu_state(&mut self, bytes: Arg<&[u8]>, state: Arg<&mut StateHandle>) -> Status {
        Instance::deserialize_fmu_state(self, bytes, state)
    }
    fn get_directional_derivative(&mut self) -> Status {
        Instance::get_directional_derivative(self)
    }
    fn set_real_input_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        o: Arg<&[i32]>,
        v: Arg<&[f64]>,
    ) -> Status {
        Instance::set_real_input_derivatives(self, vr, o, v)
    }
    fn get_real_output_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        o: Arg<&[i32]>,
        v: Arg<&mut [f64]>,
    ) -> Status {
        Instance::get_real_output_derivatives(self, vr, o, v)
    }
    fn do_step(&mut self, current: f64, step: f64, no_prior: bool) -> Status {
        Instance::do_step(self, current, step, no_prior)
    }
    fn cancel_step(&mut self) -> Status {
        Instance::cancel_step(self)
    }
    fn get_status(&mut self, kind: i32, value: Arg<&mut Status>) -> Status {
        Instance::get_status(self, kind, value)
    }
    fn get_real_status(&mut self, kind: i32, value: Arg<&mut f64>) -> Status {
        Instance::get_real_status(self, kind, value)
    }
    fn get_integer_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        Instance::get_integer_status(self, kind, value)
    }
    fn get_boolean_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        Instance::get_boolean_status(self, kind, value)
    }
    fn get_string_status<T>(&mut self, kind: i32, value: Arg<&mut T>) -> Status {
        Instance::get_string_status(self, kind, value)
    }
}

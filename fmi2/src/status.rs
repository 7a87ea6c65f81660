//! The vocabulary of the C boundary and the slave: the status codes, the state machine of FMI 2.0
//! Co-Simulation (its states and, per function, the mask of states it is allowed in — section 4.2.4 of the
//! standard), a failed call ([`Fail`]), an argument the C boundary could not hand over ([`ArgError`]) and the
//! logger an instance writes to.

/// fmi2Status.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK
    Ok = 0,
    /// fmi2Warning
    Warning = 1,
    /// fmi2Discard
    Discard = 2,
    /// fmi2Error
    Error = 3,
    /// fmi2Fatal
    Fatal = 4,
    /// fmi2Pending
    Pending = 5,
}

/// fmi2Type: fmi2ModelExchange.
pub const MODEL_EXCHANGE: i32 = 0;
/// fmi2Type: fmi2CoSimulation.
pub const CO_SIMULATION: i32 = 1;

/// fmi2StatusKind: fmi2DoStepStatus.
pub const DO_STEP_STATUS: i32 = 0;
/// fmi2StatusKind: fmi2PendingStatus.
pub const PENDING_STATUS: i32 = 1;
/// fmi2StatusKind: fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: i32 = 2;
/// fmi2StatusKind: fmi2Terminated.
pub const TERMINATED: i32 = 3;

/// The state of the instance state machine of FMI 2.0 Co-Simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MachineState {
    /// instantiated
    Instantiated = 0,
    /// initializationMode
    InitializationMode = 1,
    /// stepComplete
    StepComplete = 2,
    /// stepInProgress
    StepInProgress = 3,
    /// stepFailed
    StepFailed = 4,
    /// stepCanceled
    StepCanceled = 5,
    /// terminated
    Terminated = 6,
    /// error
    Error = 7,
    /// fatal
    Fatal = 8,
}

impl MachineState {
    /// Every state, in numeric order.
    pub const ALL: [MachineState; 9] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepInProgress,
        MachineState::StepFailed,
        MachineState::StepCanceled,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    /// The bit of this state in a mask of allowed states.
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }

    /// The state's name in the standard (camelCase).
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepInProgress => "stepInProgress",
            MachineState::StepFailed => "stepFailed",
            MachineState::StepCanceled => "stepCanceled",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }

    /// The state of its number.
    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(v as usize).copied()
    }
}

/// The mask of allowed states of a function.
pub const fn mask(states: &[MachineState]) -> u32 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

/// Allowed states per function (FMI 2.0, section 4.2.4, Co-Simulation).
pub mod masks {
    use super::{mask, MachineState as S};
    /// fmi2SetDebugLogging.
    pub const SET_DEBUG_LOGGING: u32 = mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepInProgress,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2Reset.
    pub const RESET: u32 = mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization functions.
    pub const FMU_STATE: u32 = RESET;
    /// fmi2SetupExperiment.
    pub const SETUP_EXPERIMENT: u32 = mask(&[S::Instantiated]);
    /// fmi2EnterInitializationMode.
    pub const ENTER_INITIALIZATION_MODE: u32 = mask(&[S::Instantiated]);
    /// fmi2ExitInitializationMode.
    pub const EXIT_INITIALIZATION_MODE: u32 = mask(&[S::InitializationMode]);
    /// fmi2Terminate.
    pub const TERMINATE: u32 = mask(&[S::StepComplete, S::StepFailed]);
    /// fmi2GetReal/Integer/Boolean/String.
    pub const GET_VALUES: u32 = mask(&[
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2SetReal/Integer/Boolean/String.
    pub const SET_VALUES: u32 = mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
    /// fmi2GetDirectionalDerivative.
    pub const GET_DIRECTIONAL_DERIVATIVE: u32 = GET_VALUES;
    /// fmi2SetRealInputDerivatives.
    pub const SET_REAL_INPUT_DERIVATIVES: u32 =
        mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
    /// fmi2GetRealOutputDerivatives.
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 = mask(&[
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2DoStep.
    pub const DO_STEP: u32 = mask(&[S::StepComplete]);
    /// fmi2CancelStep.
    pub const CANCEL_STEP: u32 = mask(&[S::StepInProgress]);
    /// fmi2GetStatus and the typed status functions.
    pub const GET_STATUS: u32 = mask(&[
        S::StepComplete,
        S::StepInProgress,
        S::StepFailed,
        S::Terminated,
    ]);
}

/// An argument the C boundary could not hand over (NULL, misaligned, too long, a handle that is no FMU state of
/// the instance, no memory for a copy): the whole message, e.g. `argument vr[] is NULL`. The slave reports it
/// like any bad argument, after the state machine has allowed the call.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArgError(pub String);

impl ArgError {
    /// A NULL pointer where the call needs one.
    pub fn null(name: &str) -> Self {
        Self(format!("argument {name} is NULL"))
    }
}

/// An argument as the C boundary hands it over: the slice or reference, or why there is none.
pub type Arg<T> = Result<T, ArgError>;

/// Why a call failed: the status to return and the message to log (after "<function>: ").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fail {
    /// fmi2Error, fmi2Discard (or fmi2Fatal).
    pub status: Status,
    /// What was wrong, naming the argument or variable.
    pub msg: String,
}

impl Fail {
    /// An fmi2Error.
    pub fn error(msg: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            msg: msg.into(),
        }
    }
    /// An fmi2Discard.
    pub fn discard(msg: impl Into<String>) -> Self {
        Self {
            status: Status::Discard,
            msg: msg.into(),
        }
    }
}

impl From<ArgError> for Fail {
    fn from(a: ArgError) -> Self {
        Fail::error(a.0)
    }
}

/// The result of a call's body: the status to return, or the failure to log.
pub type Res = Result<Status, Fail>;

/// Receives the log messages of an instance (the C logger callback behind [`crate::ffi`], or a test's recorder).
pub trait Logger: Send {
    /// Receives one message: its status, the category name, the text.
    fn log(&self, status: Status, category: &str, message: &str);
}

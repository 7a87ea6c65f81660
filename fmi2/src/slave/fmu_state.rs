//! FMU states: snapshots of the whole instance (state machine, times, model) that the C boundary keeps in its
//! handle table, and their self-contained serialized form, validated like the values it replaces when it is
//! read back.
//!
//! Serialized layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | the model's state magic ([`CoSimModel::STATE_MAGIC`]) |
//! | 4 | format version ([`CoSimModel::STATE_VERSION`]) |
//! | 4 | length g of the GUID |
//! | g | the GUID |
//! | 8 | length n of the payload |
//! | 8 | FNV-1a 64 checksum of the payload |
//! | n | payload: state-machine state (1 byte), start time, stop time defined (1 byte), stop time, time, last successful time (f64 each), then the model's bytes ([`CoSimModel::save`]) |

use super::Slave;
use crate::guid::fnv1a64;
use crate::model::{CoSimModel, Context};
use crate::status::{masks, Arg, Fail, MachineState, Status};

/// Everything an FMU state holds.
#[derive(Clone, Debug)]
pub struct Snapshot<M> {
    pub(crate) machine: MachineState,
    pub(crate) model: M,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) time: f64,
    pub(crate) last_successful_time: f64,
}

impl<M> Snapshot<M> {
    /// A freshly instantiated instance of `model`.
    pub(crate) fn fresh(model: M) -> Self {
        Snapshot {
            machine: MachineState::Instantiated,
            model,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
        }
    }

    /// The model of the state.
    pub fn model(&self) -> &M {
        &self.model
    }
}

/// Where fmi2GetFMUstate puts the state: a new one, or over an existing one.
pub enum StateSlot<'a, M> {
    /// `*FMUstate` was NULL: a new state goes here.
    New(&'a mut Option<Box<Snapshot<M>>>),
    /// `*FMUstate` is a state of this instance: it is overwritten.
    Existing(&'a mut Snapshot<M>),
}

/// A little-endian reader of the frame, whose errors name what is missing.
struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated: {what} needs {n} bytes at offset {}, {} left",
                    self.pos,
                    self.bytes.len() - self.pos
                )
            })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        Ok(self.take(N, what)?.try_into().expect("N bytes"))
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.array(what)?))
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
}

/// The serialized form of `snap`.
pub(crate) fn serialize<M: CoSimModel>(snap: &Snapshot<M>) -> Vec<u8> {
    let mut p = Vec::with_capacity(64);
    p.push(snap.machine as u8);
    p.extend_from_slice(&snap.start_time.to_le_bytes());
    p.push(u8::from(snap.stop_time.is_some()));
    p.extend_from_slice(&snap.stop_time.unwrap_or(0.0).to_le_bytes());
    p.extend_from_slice(&snap.time.to_le_bytes());
    p.extend_from_slice(&snap.last_successful_time.to_le_bytes());
    snap.model.save(&mut p);
    let guid = M::guid().as_bytes();
    let mut h = Vec::with_capacity(p.len() + 40 + guid.len());
    h.extend_from_slice(&M::STATE_MAGIC);
    h.extend_from_slice(&M::STATE_VERSION.to_le_bytes());
    h.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    h.extend_from_slice(guid);
    h.extend_from_slice(&(p.len() as u64).to_le_bytes());
    h.extend_from_slice(&fnv1a64(&p).to_le_bytes());
    h.extend_from_slice(&p);
    h
}

/// Inverse of [`serialize`]; every malformed, truncated or foreign buffer is an error naming what is wrong.
pub(crate) fn deserialize<M: CoSimModel>(fresh: &M, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let mut r = Cursor { bytes, pos: 0 };
    if r.take(8, "magic")? != M::STATE_MAGIC {
        return Err(format!(
            "not a {} FMU state (wrong magic)",
            M::description().model_name
        ));
    }
    let version = r.u32("format version")?;
    if version != M::STATE_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {}",
            M::STATE_VERSION
        ));
    }
    let glen = r.u32("GUID length")? as usize;
    let guid = r.take(glen, "GUID")?;
    if guid != M::guid().as_bytes() {
        return Err(format!(
            "state of another FMU (GUID {}, this FMU is {})",
            String::from_utf8_lossy(guid),
            M::guid()
        ));
    }
    let plen = usize::try_from(r.u64("payload length")?).map_err(|_| "payload length too large")?;
    let checksum = r.u64("checksum")?;
    let payload = r.take(plen, "payload")?;
    if r.pos != bytes.len() {
        return Err(format!(
            "{} bytes after the end of the state",
            bytes.len() - r.pos
        ));
    }
    if fnv1a64(payload) != checksum {
        return Err("checksum mismatch: the state is corrupted".into());
    }
    let mut r = Cursor {
        bytes: payload,
        pos: 0,
    };
    let m = r.u8("state-machine state")?;
    let machine = MachineState::from_u8(m)
        .filter(|s| {
            !matches!(
                s,
                MachineState::Fatal | MachineState::StepInProgress | MachineState::StepCanceled
            )
        })
        .ok_or_else(|| format!("{m} is not a state an FMU state can be taken in"))?;
    let start_time = r.f64("start time")?;
    let has_stop = match r.u8("stop time defined")? {
        0 => false,
        1 => true,
        b => return Err(format!("stop time defined: {b} is not a boolean (0 or 1)")),
    };
    let stop = r.f64("stop time")?;
    let time = r.f64("time")?;
    let last = r.f64("last successful time")?;
    for (name, v) in [
        ("start time", start_time),
        ("stop time", stop),
        ("time", time),
        ("last successful time", last),
    ] {
        if !v.is_finite() {
            return Err(format!("{name}: {v} is not finite"));
        }
    }
    if has_stop && stop < start_time {
        return Err(format!(
            "stop time {stop} is not a finite time >= the start time {start_time}"
        ));
    }
    if time < start_time || last > time {
        return Err(format!(
            "times out of order: start {start_time}, last successful {last}, time {time}"
        ));
    }
    let stop_time = has_stop.then_some(stop);
    let cx = Context {
        machine,
        start_time,
        stop_time,
        time,
    };
    let model = M::load(fresh, &payload[r.pos..], &cx)
        .map_err(|e| super::access::model_message::<M>(e, None))?;
    Ok(Snapshot {
        machine,
        model,
        start_time,
        stop_time,
        time,
        last_successful_time: last,
    })
}

impl<M: CoSimModel> Slave<M> {
    /// A copy of the whole instance (what fmi2GetFMUstate takes; for tests and tools in Rust).
    pub fn snapshot(&self) -> Snapshot<M> {
        self.s.clone()
    }

    /// The serialized form of the instance as it is now.
    pub fn serialize_snapshot(&self) -> Vec<u8> {
        serialize(&self.s)
    }

    /// The serialized form of `snap`.
    pub fn serialize_of(&self, snap: &Snapshot<M>) -> Vec<u8> {
        serialize(snap)
    }

    /// A snapshot read back from its serialized form (validated), or why it cannot be.
    pub fn deserialize_snapshot(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        deserialize(&self.fresh, bytes)
    }

    /// fmi2GetFMUstate: into a new state or over an existing one.
    pub fn get_fmu_state(&mut self, slot: Arg<StateSlot<'_, M>>) -> Status {
        self.call("fmi2GetFMUstate", masks::FMU_STATE, |s| {
            match slot? {
                StateSlot::New(out) => *out = Some(Box::new(s.s.clone())),
                StateSlot::Existing(snap) => snap.clone_from(&s.s),
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: Arg<&Snapshot<M>>) -> Status {
        self.call("fmi2SetFMUstate", masks::FMU_STATE, |s| {
            s.s.clone_from(state?);
            Ok(Status::Ok)
        })
    }

    /// fmi2FreeFMUstate: allowed now, with a handle that is NULL (a no-op) or a state of this instance; the C
    /// boundary frees it when this answers fmi2OK.
    pub fn free_fmu_state(&mut self, state: Arg<()>) -> Status {
        self.call("fmi2FreeFMUstate", masks::FMU_STATE, |_| {
            state?;
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializedFMUstateSize.
    pub fn serialized_fmu_state_size(
        &mut self,
        state: Arg<&Snapshot<M>>,
        size: Arg<&mut usize>,
    ) -> Status {
        self.call("fmi2SerializedFMUstateSize", masks::FMU_STATE, |_| {
            let state = state?;
            let size = size?;
            *size = serialize(state).len();
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializeFMUstate: `size` must be that of fmi2SerializedFMUstateSize; `buffer` is the host's
    /// `size` bytes (`None` when the C boundary did not copy a buffer that large: it is the wrong size then).
    pub fn serialize_fmu_state(
        &mut self,
        state: Arg<&Snapshot<M>>,
        size: usize,
        buffer: Arg<Option<&mut [u8]>>,
    ) -> Status {
        self.call("fmi2SerializeFMUstate", masks::FMU_STATE, |_| {
            let bytes = serialize(state?);
            let buffer = buffer?;
            if size != bytes.len() {
                return Err(Fail::error(format!(
                    "size {size} is not the serialized size {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                )));
            }
            match buffer {
                Some(b) if b.len() == size => b.copy_from_slice(&bytes),
                _ => return Err(Fail::error(format!("no buffer of {size} bytes"))),
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2DeSerializeFMUstate: always a new FMU state.
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: Arg<&[u8]>,
        out: Arg<&mut Option<Box<Snapshot<M>>>>,
    ) -> Status {
        self.call("fmi2DeSerializeFMUstate", masks::FMU_STATE, |s| {
            let bytes = bytes?;
            let out = out?;
            let snap = deserialize(&s.fresh, bytes)
                .map_err(|m| Fail::error(format!("cannot read the serialized FMU state: {m}")))?;
            *out = Some(Box::new(snap));
            Ok(Status::Ok)
        })
    }
}

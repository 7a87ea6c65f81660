//! FMU states: fmi2GetFMUstate / fmi2SetFMUstate / fmi2FreeFMUstate on snapshots the instance owns (a handle
//! is looked up, never dereferenced), and their serialized form (see [`crate::fmi::state`]), which is validated
//! like the values it replaces when it is read back.

use super::state_machine::{masks, Fail};
use super::{Arg, Instance, StateHandle, Status};
use crate::fmi::state::{self, ModelState};
use std::ffi::c_void;

impl Instance {
    pub(super) fn handle_of(b: &ModelState) -> StateHandle {
        b as *const ModelState as *mut c_void
    }

    pub(super) fn known(&self, h: StateHandle, arg: &str) -> Result<usize, Fail> {
        let key = h as usize;
        if h.is_null() {
            return Err(Fail::error(format!("{arg} is NULL")));
        }
        if !self.states.contains_key(&key) {
            return Err(Fail::error(format!(
                "{arg} {h:p} is not an FMU state of this instance (or was freed)"
            )));
        }
        Ok(key)
    }

    pub(super) fn store(&mut self, snapshot: ModelState) -> StateHandle {
        let b = Box::new(snapshot);
        let h = Self::handle_of(&b);
        self.states.insert(h as usize, b);
        h
    }

    /// fmi2GetFMUstate: a NULL `*state` gets a new state, a known one is overwritten.
    pub fn get_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2GetFMUstate", masks::FMU_STATE, |s| {
            let state = state?;
            if state.is_null() {
                *state = s.store(s.model.clone());
            } else {
                let key = s.known(*state, "*FMUstate")?;
                **s.states.get_mut(&key).expect("known") = s.model.clone();
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: StateHandle) -> Status {
        self.call("fmi2SetFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            s.model = (*s.states[&key]).clone();
            s.preview = None;
            Ok(Status::Ok)
        })
    }

    /// fmi2FreeFMUstate: frees `*state` and sets it to NULL (NULL is a no-op).
    pub fn free_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2FreeFMUstate", masks::FMU_STATE, |s| {
            let state = state?;
            if state.is_null() {
                return Ok(Status::Ok);
            }
            let key = s.known(*state, "*FMUstate")?;
            s.states.remove(&key);
            *state = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializedFMUstateSize.
    pub fn serialized_fmu_state_size(
        &mut self,
        state: StateHandle,
        size: Arg<&mut usize>,
    ) -> Status {
        self.call("fmi2SerializedFMUstateSize", masks::FMU_STATE, |s| {
            let size = size?;
            let key = s.known(state, "FMUstate")?;
            *size = state::serialize(&s.states[&key]).len();
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializeFMUstate: `buffer` must have exactly the size of fmi2SerializedFMUstateSize.
    pub fn serialize_fmu_state(&mut self, state: StateHandle, buffer: Arg<&mut [u8]>) -> Status {
        self.call("fmi2SerializeFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            let bytes = state::serialize(&s.states[&key]);
            let buffer = buffer?;
            if buffer.len() != bytes.len() {
                return Err(Fail::error(format!(
                    "size {} is not the serialized size {} (fmi2SerializedFMUstateSize)",
                    buffer.len(),
                    bytes.len()
                )));
            }
            buffer.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }

    /// fmi2DeSerializeFMUstate: always a new FMU state in `*state`.
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: Arg<&[u8]>,
        state: Arg<&mut StateHandle>,
    ) -> Status {
        self.call("fmi2DeSerializeFMUstate", masks::FMU_STATE, |s| {
            let bytes = bytes?;
            let state = state?;
            let snapshot = state::deserialize(bytes, &s.reference)
                .map_err(|m| Fail::error(format!("cannot read the serialized FMU state: {m}")))?;
            *state = s.store(snapshot);
            Ok(Status::Ok)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{new, Recorder};
    use super::*;

    #[test]
    fn handles_are_known_or_refused() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        let mut h: StateHandle = std::ptr::null_mut();
        assert_eq!(i.get_fmu_state(Ok(&mut h)), Status::Ok);
        assert!(!h.is_null());
        let mut size = 0;
        assert_eq!(i.serialized_fmu_state_size(h, Ok(&mut size)), Status::Ok);
        let mut buf = vec![0u8; size];
        assert_eq!(i.serialize_fmu_state(h, Ok(&mut buf)), Status::Ok);
        let mut h2: StateHandle = std::ptr::null_mut();
        assert_eq!(i.deserialize_fmu_state(Ok(&buf), Ok(&mut h2)), Status::Ok);
        assert_eq!(i.set_fmu_state(h2), Status::Ok);
        assert_eq!(i.free_fmu_state(Ok(&mut h)), Status::Ok);
        assert!(h.is_null());
        assert_eq!(i.set_fmu_state(h2), Status::Ok);
        let stale = h2;
        assert_eq!(i.free_fmu_state(Ok(&mut h2)), Status::Ok);
        assert_eq!(i.set_fmu_state(stale), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.contains("is not an FMU state of this instance"),
            "{msg}"
        );
    }
}

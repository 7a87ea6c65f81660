//! The FMU states of one instance as the host sees them: a table of slots with generation counters that owns
//! the snapshots. A handle encodes the instance, the slot and the slot's generation (and a set low bit), so a
//! handle used after fmi2FreeFMUstate, a handle of another instance or a garbage pointer is refused with a
//! message naming it. A handle is never dereferenced, and each is looked up once.

use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::fmi2FMUstate;
use crate::status::ArgError;

const W: u32 = usize::BITS;
const ID_BITS: u32 = W / 4;
const INDEX_BITS: u32 = W / 4;
const GEN_BITS: u32 = W / 2 - 1;
const MAX_SLOTS: usize = (1 << INDEX_BITS) - 1;
const GEN_MASK: usize = (1 << GEN_BITS) - 1;

/// A slot of the table: its generation and the state it holds (none while free).
struct Slot<S> {
    generation: usize,
    state: Option<Box<S>>,
}

/// The FMU states of one instance, by handle.
pub struct StateTable<S> {
    id: usize,
    slots: Vec<Slot<S>>,
    free: Vec<usize>,
}

static NEXT_INSTANCE_ID: AtomicUsize = AtomicUsize::new(1);

impl<S> StateTable<S> {
    pub(crate) fn new() -> Self {
        let id = NEXT_INSTANCE_ID.fetch_add(1, Ordering::Relaxed) & ((1 << ID_BITS) - 1);
        Self {
            id,
            slots: Vec::new(),
            free: Vec::new(),
        }
    }

    fn encode(&self, index: usize) -> fmi2FMUstate {
        let g = self.slots[index].generation & GEN_MASK;
        let h = (self.id << (W - ID_BITS)) | (index << (GEN_BITS + 1)) | (g << 1) | 1;
        // An integer made into a pointer: a name for the slot, never dereferenced.
        ptr::without_provenance_mut(h)
    }

    /// The slot of a live handle, or why `h` is none; `arg` names the argument in the message.
    pub(crate) fn lookup(&self, h: fmi2FMUstate, arg: &str) -> Result<usize, ArgError> {
        if h.is_null() {
            return Err(ArgError(format!("{arg} is NULL")));
        }
        let bits = h as usize;
        let why = if bits & 1 == 0 || bits >> (W - ID_BITS) != self.id {
            "is not an FMU state of this instance (not a handle it handed out, or of another instance)"
        } else {
            let index = (bits >> (GEN_BITS + 1)) & MAX_SLOTS;
            let g = (bits >> 1) & GEN_MASK;
            match self.slots.get(index) {
                Some(s) if s.generation & GEN_MASK == g && s.state.is_some() => return Ok(index),
                Some(s) if g < s.generation & GEN_MASK => {
                    "is not an FMU state of this instance any more: it was freed by fmi2FreeFMUstate (stale handle)"
                }
                _ => "is not an FMU state of this instance (not a handle it handed out, or of another instance)",
            }
        };
        Err(ArgError(format!("{arg} {h:p} {why}")))
    }

    /// The state in a live slot.
    pub(crate) fn get(&self, index: usize) -> &S {
        self.slots[index].state.as_deref().expect("a live slot")
    }

    /// The state in a live slot, to overwrite.
    pub(crate) fn get_mut(&mut self, index: usize) -> &mut S {
        self.slots[index].state.as_deref_mut().expect("a live slot")
    }

    /// A free slot for a new state (not yet filled), or why there is none.
    pub(crate) fn reserve(&mut self) -> Result<usize, ArgError> {
        if let Some(&i) = self.free.last() {
            return Ok(i);
        }
        if self.slots.len() >= MAX_SLOTS {
            return Err(ArgError(format!(
                "too many FMU states: {MAX_SLOTS} are alive; free some with fmi2FreeFMUstate"
            )));
        }
        self.slots
            .try_reserve(1)
            .and_then(|()| {
                self.free
                    .try_reserve(self.slots.len() + 1 - self.free.len())
            })
            .map_err(|_| ArgError("out of memory for one more FMU state".to_owned()))?;
        self.slots.push(Slot {
            generation: 0,
            state: None,
        });
        self.free.push(self.slots.len() - 1);
        Ok(self.slots.len() - 1)
    }

    /// Fills the slot [`StateTable::reserve`] returned; its handle.
    pub(crate) fn fill(&mut self, index: usize, state: Box<S>) -> fmi2FMUstate {
        debug_assert_eq!(self.free.last(), Some(&index));
        self.free.pop();
        self.slots[index].state = Some(state);
        self.encode(index)
    }

    /// Frees a live slot (its state is dropped).
    pub(crate) fn release(&mut self, index: usize) {
        let s = &mut self.slots[index];
        s.state = None;
        s.generation += 1;
        // A slot whose generation would wrap is retired, so a handle can never come back to life.
        if s.generation < GEN_MASK {
            // Capacity for every slot was reserved when the slot was created.
            self.free.push(index);
        }
    }

    /// How many states are alive.
    pub fn live(&self) -> usize {
        self.slots.iter().filter(|s| s.state.is_some()).count()
    }
}

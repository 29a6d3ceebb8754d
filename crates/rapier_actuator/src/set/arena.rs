//! The muscles of a set in generational slots, as Rapier's own sets hold their elements.

use crate::actuator::MuscleActuator;

/// A handle to a muscle in a [`crate::MuscleSet`]. Handles are generational, as Rapier's: a
/// handle to a removed muscle never refers to another one, even when its slot is reused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MuscleHandle {
    index: u32,
    generation: u32,
}

#[derive(Debug)]
struct Slot {
    generation: u32,
    actuator: Option<MuscleActuator>,
}

/// Slots with a free list: insertion, removal and look-up in O(1).
#[derive(Debug, Default)]
pub(crate) struct Arena {
    slots: Vec<Slot>,
    free: Vec<u32>,
}

impl Arena {
    /// The slots in use.
    pub fn len(&self) -> usize {
        self.slots.len() - self.free.len()
    }

    pub fn insert(&mut self, actuator: MuscleActuator) -> MuscleHandle {
        if let Some(index) = self.free.pop() {
            let slot = &mut self.slots[index as usize];
            slot.actuator = Some(actuator);
            return MuscleHandle {
                index,
                generation: slot.generation,
            };
        }
        self.slots.push(Slot {
            generation: 0,
            actuator: Some(actuator),
        });
        MuscleHandle {
            index: (self.slots.len() - 1) as u32,
            generation: 0,
        }
    }

    pub fn remove(&mut self, handle: MuscleHandle) -> Option<MuscleActuator> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation != handle.generation {
            return None;
        }
        let actuator = slot.actuator.take()?;
        // A new generation, so that the old handle stays dead once the slot is reused.
        slot.generation = slot.generation.wrapping_add(1);
        self.free.push(handle.index);
        Some(actuator)
    }

    pub fn get(&self, handle: MuscleHandle) -> Option<&MuscleActuator> {
        let slot = self.slots.get(handle.index as usize)?;
        if slot.generation == handle.generation {
            slot.actuator.as_ref()
        } else {
            None
        }
    }

    pub fn get_mut(&mut self, handle: MuscleHandle) -> Option<&mut MuscleActuator> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation == handle.generation {
            slot.actuator.as_mut()
        } else {
            None
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = (MuscleHandle, &MuscleActuator)> {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            let handle = MuscleHandle {
                index: i as u32,
                generation: s.generation,
            };
            s.actuator.as_ref().map(|a| (handle, a))
        })
    }

    pub fn iter_mut(&mut self) -> impl Iterator<Item = (MuscleHandle, &mut MuscleActuator)> {
        self.slots.iter_mut().enumerate().filter_map(|(i, s)| {
            let handle = MuscleHandle {
                index: i as u32,
                generation: s.generation,
            };
            s.actuator.as_mut().map(|a| (handle, a))
        })
    }

    /// The muscles alone, mutably, in slot order.
    pub fn actuators_mut(&mut self) -> impl Iterator<Item = &mut MuscleActuator> {
        self.slots.iter_mut().filter_map(|s| s.actuator.as_mut())
    }
}

//! FMU state on the host side (FMI 2.0 §2.1.8): `fmi2GetFMUstate`, `fmi2SetFMUstate`,
//! `fmi2FreeFMUstate`, `fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate` and
//! `fmi2DeSerializeFMUstate` on an [`Instance`].
//!
//! A state taken from an instance ([`Instance::get_fmu_state`]) is an opaque pointer owned by
//! the FMU: restore it with [`Instance::set_fmu_state`], turn it into bytes with
//! [`Instance::serialize_fmu_state`] and release it with [`Instance::free_fmu_state`] on an
//! instance of the same FMU (a state dropped without being freed is leaked: the FMU, not
//! Rust, owns its memory, and it can only be freed while an instance is alive).
//! [`Instance::deserialize_fmu_state`] makes a state from bytes — on another instance too,
//! as a checkpoint restored elsewhere. The calls check the modelDescription's
//! `canGetAndSetFMUstate` / `canSerializeFMUstate` and that the state belongs to this FMU
//! (its GUID) before calling into it.

use std::ffi::c_char;

use super::error::{FmiError, Result};
use super::instance::Instance;
use super::library::Fmi2FmuState;

/// A saved FMU state (`fmi2FMUstate`) of the FMU with GUID [`FmuState::guid`].
#[derive(Debug)]
#[must_use = "an FMU state is freed only by Instance::free_fmu_state"]
pub struct FmuState {
    pointer: Fmi2FmuState,
    guid: String,
}

// SAFETY: the pointer is an opaque handle the FMU gave; it is only ever passed back to the
// same FMU through an instance, which FMI requires to be used from one thread at a time.
unsafe impl Send for FmuState {}

impl FmuState {
    /// The GUID of the FMU the state belongs to.
    pub fn guid(&self) -> &str {
        &self.guid
    }
}

impl Instance {
    fn require(&self, flag: bool, capability: &str) -> Result<()> {
        if flag {
            Ok(())
        } else {
            Err(FmiError::Variable(format!(
                "{} does not support FMU state ({capability}=\"false\" in its modelDescription)",
                self.model_description().model_name
            )))
        }
    }

    fn own(&self, state: &FmuState) -> Result<()> {
        let guid = &self.model_description().guid;
        if &state.guid == guid {
            Ok(())
        } else {
            Err(FmiError::Variable(format!(
                "the FMU state belongs to the FMU with GUID {}, this instance's is {guid}",
                state.guid
            )))
        }
    }

    fn get_and_set(&self) -> Result<()> {
        let can = self
            .model_description()
            .co_simulation
            .can_get_and_set_fmu_state;
        self.require(can, "canGetAndSetFMUstate")
    }

    fn serializable(&self) -> Result<()> {
        let can = self
            .model_description()
            .co_simulation
            .can_serialize_fmu_state;
        self.require(can, "canSerializeFMUstate")
    }

    /// `fmi2GetFMUstate`: a new state holding the instance as it is now.
    pub fn get_fmu_state(&mut self) -> Result<FmuState> {
        self.get_and_set()?;
        let mut pointer: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live component; `pointer` is a valid out-parameter, NULL asks for a new
        // state.
        self.call("fmi2GetFMUstate", |f, c| unsafe {
            (f.get_fmu_state)(c, &mut pointer)
        })?;
        if pointer.is_null() {
            return Err(FmiError::Variable(
                "fmi2GetFMUstate returned fmi2OK but no state".into(),
            ));
        }
        Ok(FmuState {
            pointer,
            guid: self.model_description().guid.clone(),
        })
    }

    /// `fmi2GetFMUstate` into an existing state (overwriting it, as FMI 2.0 allows).
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<()> {
        self.get_and_set()?;
        self.own(state)?;
        let pointer = &mut state.pointer;
        // SAFETY: a live component and a live state of this FMU.
        self.call("fmi2GetFMUstate", |f, c| unsafe {
            (f.get_fmu_state)(c, pointer)
        })
    }

    /// `fmi2SetFMUstate`: the instance becomes what it was when `state` was taken (its
    /// variables, time and FMI state).
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<()> {
        self.get_and_set()?;
        self.own(state)?;
        let pointer = state.pointer;
        // SAFETY: a live component and a live state of this FMU.
        self.call("fmi2SetFMUstate", |f, c| unsafe {
            (f.set_fmu_state)(c, pointer)
        })
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<()> {
        self.get_and_set()?;
        self.own(&state)?;
        let mut pointer = state.pointer;
        // SAFETY: a live component and a live state of this FMU, not used afterwards.
        self.call("fmi2FreeFMUstate", |f, c| unsafe {
            (f.free_fmu_state)(c, &mut pointer)
        })
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`: the state's bytes.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        self.serializable()?;
        self.own(state)?;
        let pointer = state.pointer;
        let mut size = 0usize;
        // SAFETY: a live component and state; `size` is a valid out-parameter.
        self.call("fmi2SerializedFMUstateSize", |f, c| unsafe {
            (f.serialized_fmu_state_size)(c, pointer, &mut size)
        })?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds the `size` bytes the FMU asked for.
        self.call("fmi2SerializeFMUstate", |f, c| unsafe {
            (f.serialize_fmu_state)(c, pointer, bytes.as_mut_ptr() as *mut c_char, size)
        })?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate`: a state from bytes of [`Instance::serialize_fmu_state`]
    /// (of this FMU, possibly another instance); the FMU refuses bytes that are not its own.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        self.serializable()?;
        let mut pointer: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: `bytes` is valid for its length; `pointer` a valid out-parameter.
        self.call("fmi2DeSerializeFMUstate", |f, c| unsafe {
            (f.deserialize_fmu_state)(
                c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut pointer,
            )
        })?;
        if pointer.is_null() {
            return Err(FmiError::Variable(
                "fmi2DeSerializeFMUstate returned fmi2OK but no state".into(),
            ));
        }
        Ok(FmuState {
            pointer,
            guid: self.model_description().guid.clone(),
        })
    }
}

//! FMU state (FMI 2.0 §2.1.8): fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate,
//! fmi2SerializedFMUstateSize, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate, generic over
//! the [`Model`].
//!
//! A state ([`FmuState`]) holds every variable value (parameters, inputs, outputs) with its
//! "set through fmi2Set*" flag, the communication time, the stop time, the status of the last
//! step, the state-machine state, and the model's own part ([`Model::Saved`]: the
//! configuration fixed at initialisation and shared caches — an `Arc`, never a deep copy).
//! fmi2SetFMUstate copies it back into the instance, state-machine state included.
//!
//! Serialised format (all integers little-endian):
//!
//! ```text
//! magic        8 bytes  "CRGFMUST"
//! version      u32      1
//! GUID length  u32, then the GUID (UTF-8) of the FMU that wrote it
//! length       u64      bytes of the payload
//! checksum     u64      FNV-1a 64 of the payload
//! payload:     state u8, last step status u8, time f64, stop-time flag u8 and f64,
//!              value count u32, per value: type tag u8 (0 Real f64, 1 Integer i32,
//!              2 String u32 length + UTF-8), set-by-user flag u8;
//!              model part: u32 length + bytes (Model::encode_saved)
//! ```
//!
//! Bytes that are not ours (magic), of another version, truncated, with a wrong checksum, from
//! another GUID, or whose values do not fit the variable table are refused with fmi2Error
//! and the reason logged. Caches are not serialised: an instance restored from bytes
//! rebuilds them when it next needs them.

#![allow(non_snake_case)]

use std::ffi::CString;

use crate::instance::{guarded, output_slice, Instance, State, ANY_STATE};
use crate::table::{BaseType, Value, Values};
use crate::types::*;
use crate::Model;

/// The magic at the start of a serialised state.
pub const MAGIC: [u8; 8] = *b"CRGFMUST";
/// The format version written and accepted.
pub const VERSION: u32 = 1;

/// A saved instance state (behind `fmi2FMUstate`).
pub struct FmuState<M: Model> {
    /// The GUID of the FMU that made it (checked before use).
    guid: &'static str,
    state: State,
    time: f64,
    stop_time: Option<f64>,
    last_step_status: fmi2Status,
    values: Values,
    saved: M::Saved,
}

impl<M: Model> Clone for FmuState<M> {
    fn clone(&self) -> Self {
        FmuState {
            guid: self.guid,
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
            last_step_status: self.last_step_status,
            values: self.values.clone(),
            saved: self.saved.clone(),
        }
    }
}

impl<M: Model> FmuState<M> {
    fn of(inst: &Instance<M>) -> FmuState<M> {
        FmuState {
            guid: M::INTERFACE.guid,
            state: inst.state,
            time: inst.time,
            stop_time: inst.stop_time,
            last_step_status: inst.last_step_status,
            values: inst.model.values().clone(),
            saved: inst.model.save(),
        }
    }

    fn apply(&self, inst: &mut Instance<M>) -> Result<(), String> {
        inst.state = self.state;
        inst.time = self.time;
        inst.stop_time = self.stop_time;
        inst.last_step_status = self.last_step_status;
        *inst.model.values_mut() = self.values.clone();
        let Instance { log, model, .. } = inst;
        model.restore(&self.saved, &mut |m| {
            log.emit(Category::Events, fmi2Status::Ok, m)
        })
    }

    /// The serialised bytes (the module documentation has the format).
    pub fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let mut p = Vec::new();
        p.push(self.state as u8);
        p.push(self.last_step_status as u8);
        p.extend(self.time.to_le_bytes());
        p.push(self.stop_time.is_some() as u8);
        p.extend(self.stop_time.unwrap_or(0.0).to_le_bytes());
        p.extend((self.values.values.len() as u32).to_le_bytes());
        for (value, set) in self.values.values.iter().zip(&self.values.user_set) {
            match value {
                Value::Real(x) => {
                    p.push(0);
                    p.extend(x.to_le_bytes());
                }
                Value::Integer(i) => {
                    p.push(1);
                    p.extend(i.to_le_bytes());
                }
                Value::String(s) => {
                    p.push(2);
                    p.extend((s.as_bytes().len() as u32).to_le_bytes());
                    p.extend(s.as_bytes());
                }
            }
            p.push(*set as u8);
        }
        let model = M::encode_saved(&self.saved)?;
        p.extend((model.len() as u32).to_le_bytes());
        p.extend(model);
        let guid = self.guid.as_bytes();
        let mut out = Vec::with_capacity(p.len() + 32 + guid.len());
        out.extend(MAGIC);
        out.extend(VERSION.to_le_bytes());
        out.extend((guid.len() as u32).to_le_bytes());
        out.extend(guid);
        out.extend((p.len() as u64).to_le_bytes());
        out.extend(fnv1a_64(&p).to_le_bytes());
        out.extend(p);
        Ok(out)
    }

    /// The state serialised in `bytes`, checked against this FMU's GUID and variable table.
    pub fn from_bytes(bytes: &[u8]) -> Result<FmuState<M>, String> {
        let mut r = Reader { bytes, at: 0 };
        if r.take(8).ok() != Some(&MAGIC[..]) {
            return Err("not a serialised state of this FMU (bad magic)".into());
        }
        let version = r.u32()?;
        if version != VERSION {
            return Err(format!(
                "serialised state format version {version}, this FMU reads {VERSION}"
            ));
        }
        let n = r.u32()? as usize;
        let guid = String::from_utf8_lossy(r.take(n)?).into_owned();
        if guid != M::INTERFACE.guid {
            return Err(format!(
                "the state was serialised by the FMU with GUID {guid}, this one is {}",
                M::INTERFACE.guid
            ));
        }
        let length = r.u64()? as usize;
        let checksum = r.u64()?;
        let payload = r.take(length)?;
        if r.at != bytes.len() {
            return Err(format!(
                "{} bytes after the serialised state",
                bytes.len() - r.at
            ));
        }
        if fnv1a_64(payload) != checksum {
            return Err("the serialised state's checksum does not match its bytes".into());
        }
        let mut r = Reader {
            bytes: payload,
            at: 0,
        };
        let code = r.u8()?;
        let state = State::from_code(code).ok_or(format!("unknown instance state {code}"))?;
        let last_step_status = match r.u8()? {
            0 => fmi2Status::Ok,
            1 => fmi2Status::Warning,
            3 => fmi2Status::Error,
            s => return Err(format!("unexpected last step status {s}")),
        };
        let time = r.f64()?;
        let stop_given = r.u8()? != 0;
        let stop = r.f64()?;
        let table = M::variables();
        let count = r.u32()? as usize;
        if count != table.len() {
            return Err(format!(
                "the state has {count} variables, the FMU {}",
                table.len()
            ));
        }
        let mut values = Values::start(table);
        for v in table {
            let value = match (r.u8()?, v.base) {
                (0, BaseType::Real) => Value::Real(r.f64()?),
                (1, BaseType::Integer) => Value::Integer(r.u32()? as i32),
                (2, BaseType::String) => {
                    let n = r.u32()? as usize;
                    let text = std::str::from_utf8(r.take(n)?)
                        .map_err(|_| format!("{}: not UTF-8", v.name))?;
                    Value::String(CString::new(text).map_err(|_| format!("{}: a NUL", v.name))?)
                }
                (tag, base) => {
                    return Err(format!(
                        "{}: type tag {tag} for a {base:?} variable",
                        v.name
                    ))
                }
            };
            values.values[v.vr as usize] = value;
            values.user_set[v.vr as usize] = r.u8()? != 0;
        }
        let n = r.u32()? as usize;
        let saved = M::decode_saved(r.take(n)?)?;
        if r.at != payload.len() {
            return Err("unread bytes at the end of the state's payload".into());
        }
        Ok(FmuState {
            guid: M::INTERFACE.guid,
            state,
            time,
            stop_time: stop_given.then_some(stop),
            last_step_status,
            values,
            saved,
        })
    }
}

/// A cursor over serialised bytes; running past the end is the "truncated" error.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "the serialised state is truncated ({} bytes, {} more needed at offset {})",
                self.bytes.len(),
                n,
                self.at
            )
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
}

/// The model part of a state for a model that keeps, besides its values, only whether its
/// configuration was fixed (both FMUs of the project: the configuration itself is derived
/// again from the parameters on restore): one byte, 0 or 1.
pub fn encode_fixed_flag(fixed: bool) -> Vec<u8> {
    vec![u8::from(fixed)]
}

/// Reads [`encode_fixed_flag`]'s byte; anything else is an error naming what it found.
pub fn decode_fixed_flag(bytes: &[u8]) -> Result<bool, String> {
    match bytes {
        [flag @ (0 | 1)] => Ok(*flag == 1),
        _ => Err(format!(
            "the model part of the state is {} bytes, expected one flag",
            bytes.len()
        )),
    }
}

/// FNV-1a, 64 bits.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The state behind a host's `fmi2FMUstate`, checked to be one of this FMU's.
///
/// # Safety
/// `s` is NULL or a state returned by this FMU and not yet freed.
unsafe fn state_ref<'a, M: Model>(s: fmi2FMUstate) -> Result<&'a mut FmuState<M>, String> {
    // SAFETY: by the caller's promise.
    let state = unsafe { (s as *mut FmuState<M>).as_mut() }.ok_or("NULL FMU state")?;
    if state.guid != M::INTERFACE.guid {
        return Err("the FMU state belongs to another FMU".into());
    }
    Ok(state)
}

/// Stores `state` at `*out`: into the state already there (FMI 2.0: a previously returned
/// state to overwrite), or a new allocation when `*out` is NULL.
///
/// # Safety
/// `out` is NULL or valid; `*out` is NULL or a live state of this FMU.
unsafe fn store<M: Model>(out: *mut fmi2FMUstate, state: FmuState<M>) -> Result<(), String> {
    // SAFETY: by the caller's promise.
    let slot = unsafe { output_slice(out, 1) }?;
    if slot[0].is_null() {
        slot[0] = Box::into_raw(Box::new(state)) as fmi2FMUstate;
    } else {
        // SAFETY: by the caller's promise.
        *unsafe { state_ref::<M>(slot[0]) }? = state;
    }
    Ok(())
}

/// `fmi2GetFMUstate`: saves the instance (any state).
///
/// # Safety
/// `c` is a live instance; `FMUstate` is valid, `*FMUstate` NULL or a live state.
pub unsafe fn fmi2GetFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetFMUstate", ANY_STATE, |inst| {
            store(FMUstate, FmuState::of(inst))?;
            inst.event(&format!("FMU state saved at t = {} s", inst.time));
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`: restores a saved state into the instance.
///
/// # Safety
/// `c` is a live instance; `FMUstate` a live state of this FMU.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetFMUstate", ANY_STATE, |inst| {
            let state = state_ref::<M>(FMUstate)?.clone();
            state.apply(inst)?;
            inst.event(&format!(
                "FMU state restored: t = {} s, state {}",
                inst.time,
                inst.state.name()
            ));
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: frees a state and sets `*FMUstate` to NULL (NULL is a no-op).
///
/// # Safety
/// `c` is a live instance; `FMUstate` is valid, `*FMUstate` NULL or a live state.
pub unsafe fn fmi2FreeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2FreeFMUstate", ANY_STATE, |_| {
            let slot = output_slice(FMUstate, 1)?;
            if !slot[0].is_null() {
                state_ref::<M>(slot[0])?;
                drop(Box::from_raw(slot[0] as *mut FmuState<M>));
                slot[0] = std::ptr::null_mut();
            }
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`: the byte count [`fmi2SerializeFMUstate`] needs.
///
/// # Safety
/// `c` is a live instance; `FMUstate` a live state of this FMU; `size` valid.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SerializedFMUstateSize", ANY_STATE, |_| {
            let out = output_slice(size, 1)?;
            out[0] = state_ref::<M>(FMUstate)?.to_bytes()?.len();
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: writes the state into the host's buffer of `size` bytes (at
/// least [`fmi2SerializedFMUstateSize`]).
///
/// # Safety
/// `c` is a live instance; `FMUstate` a live state of this FMU; `serializedState` holds
/// `size` bytes.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SerializeFMUstate", ANY_STATE, |_| {
            let bytes = state_ref::<M>(FMUstate)?.to_bytes()?;
            if size < bytes.len() {
                return Err(format!(
                    "buffer of {size} bytes for a state of {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                ));
            }
            let out = output_slice(serializedState as *mut u8, bytes.len())?;
            out.copy_from_slice(&bytes);
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a state from serialised bytes (checked as the module
/// documentation says), stored at `*FMUstate` like [`fmi2GetFMUstate`] does.
///
/// # Safety
/// `c` is a live instance; `serializedState` holds `size` bytes; `FMUstate` is valid,
/// `*FMUstate` NULL or a live state.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2DeSerializeFMUstate", ANY_STATE, |inst| {
            let bytes = crate::instance::input_slice(serializedState as *const u8, size)?;
            let state = FmuState::<M>::from_bytes(bytes)?;
            store(FMUstate, state)?;
            inst.event(&format!("FMU state deserialised ({size} bytes)"));
            Ok(fmi2Status::Ok)
        })
    }
}

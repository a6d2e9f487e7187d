//! A C-API harness shared by the tests of both FMUs (fmu/tests/state.rs for
//! WheelsetTrackStability, fmu/curving/tests/*.rs for VehicleCurving): the FMU's exported
//! functions as a table of function pointers ([`Api`], made by [`capi_of!`] from an FMU crate),
//! an instance with a logger that records every line ([`Inst`]), and the checks both FMUs must
//! pass — FMU state round trips ([`check_state_round_trip`]), refused state bytes
//! ([`check_bad_state_bytes`]), calls out of order ([`check_calls_out_of_order`]),
//! instantiate/free cycles ([`check_instantiate_free_cycles`]).

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use corrugation_fmi2::types::*;

/// The exported functions of one FMU, and its GUID and value references.
pub struct Api {
    pub guid: &'static str,
    pub vr: fn(&str) -> Option<u32>,
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    pub setup_experiment:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status,
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub do_step: unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status,
    pub get_real: unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status,
    pub set_real: unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> fmi2Status,
    pub get_integer:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2Integer) -> fmi2Status,
    pub set_string:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2String) -> fmi2Status,
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub serialized_size:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    pub serialize:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    pub deserialize: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status,
}

/// The [`Api`] of an FMU crate (`corrugation_fmu` or `corrugation_fmu_curving`).
#[macro_export]
macro_rules! capi_of {
    ($krate:ident) => {
        $crate::support::capi::Api {
            guid: $krate::GUID,
            vr: |name| $krate::variables::variable_by_name(name).map(|v| v.vr),
            instantiate: $krate::fmi2::fmi2Instantiate,
            free_instance: $krate::fmi2::fmi2FreeInstance,
            setup_experiment: $krate::fmi2::fmi2SetupExperiment,
            enter_initialization_mode: $krate::fmi2::fmi2EnterInitializationMode,
            exit_initialization_mode: $krate::fmi2::fmi2ExitInitializationMode,
            reset: $krate::fmi2::fmi2Reset,
            do_step: $krate::fmi2::fmi2DoStep,
            get_real: $krate::fmi2::fmi2GetReal,
            set_real: $krate::fmi2::fmi2SetReal,
            get_integer: $krate::fmi2::fmi2GetInteger,
            set_string: $krate::fmi2::fmi2SetString,
            get_fmu_state: $krate::fmi2::fmi2GetFMUstate,
            set_fmu_state: $krate::fmi2::fmi2SetFMUstate,
            free_fmu_state: $krate::fmi2::fmi2FreeFMUstate,
            serialized_size: $krate::fmi2::fmi2SerializedFMUstateSize,
            serialize: $krate::fmi2::fmi2SerializeFMUstate,
            deserialize: $krate::fmi2::fmi2DeSerializeFMUstate,
        }
    };
}

/// One recorded log call.
#[derive(Debug, Clone)]
pub struct LogLine {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

#[derive(Default)]
pub struct Recorder {
    pub lines: Mutex<Vec<LogLine>>,
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    arg1: *const c_char,
) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p).to_string_lossy().into_owned() };
    assert_eq!(text(message), "%s", "the FMU always logs through \"%s\"");
    let recorder = unsafe { &*(env as *const Recorder) };
    recorder.lines.lock().unwrap().push(LogLine {
        instance: text(instance),
        status,
        category: text(category),
        message: text(arg1),
    });
}

/// Callback functions whose logger records into `recorder` (which must outlive the
/// instance).
pub fn callbacks(recorder: &Recorder) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: logger_from_fixed_arity(record),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: recorder as *const Recorder as *mut c_void,
    })
}

/// An instance with its recorder; freed on drop.
pub struct Inst<'a> {
    pub api: &'a Api,
    pub c: fmi2Component,
    recorder: Box<Recorder>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: an instance is used by one thread at a time (FMI's rule), and the FMU keeps no
// thread-local state.
unsafe impl Send for Inst<'_> {}

/// An analysing call succeeded (fmi2OK, or fmi2Warning when the solver has doubts).
pub fn solved(status: fmi2Status) -> bool {
    matches!(status, fmi2Status::Ok | fmi2Status::Warning)
}

impl<'a> Inst<'a> {
    /// fmi2Instantiate with `guid`; `Err` carries the log when it returned NULL.
    pub fn with_guid(api: &'a Api, name: &str, guid: &str) -> Result<Inst<'a>, Vec<LogLine>> {
        let recorder = Box::<Recorder>::default();
        let callbacks = callbacks(&recorder);
        let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                1,
            )
        };
        if c.is_null() {
            return Err(recorder.lines.lock().unwrap().clone());
        }
        Ok(Inst {
            api,
            c,
            recorder,
            _callbacks: callbacks,
        })
    }

    /// fmi2Instantiate with the FMU's GUID.
    pub fn new(api: &'a Api, name: &str) -> Inst<'a> {
        Inst::with_guid(api, name, api.guid).expect("instantiates")
    }

    pub fn vr(&self, name: &str) -> u32 {
        (self.api.vr)(name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    pub fn set_real(&self, name: &str, value: f64) -> fmi2Status {
        unsafe { (self.api.set_real)(self.c, &self.vr(name), 1, &value) }
    }

    pub fn set_string(&self, name: &str, value: &str) -> fmi2Status {
        let value = CString::new(value).unwrap();
        unsafe { (self.api.set_string)(self.c, &self.vr(name), 1, &value.as_ptr()) }
    }

    pub fn real(&self, name: &str) -> f64 {
        let mut x = f64::NAN;
        let status = unsafe { (self.api.get_real)(self.c, &self.vr(name), 1, &mut x) };
        assert!(solved(status), "{name}: {status:?} {:?}", self.log().last());
        x
    }

    pub fn integer(&self, name: &str) -> i32 {
        let mut i = -1;
        let status = unsafe { (self.api.get_integer)(self.c, &self.vr(name), 1, &mut i) };
        assert!(solved(status), "{name}: {status:?}");
        i
    }

    /// The Reals named (every output a test compares).
    pub fn reals(&self, names: &[&str]) -> Vec<f64> {
        names.iter().map(|n| self.real(n)).collect()
    }

    pub fn setup(&self) -> fmi2Status {
        unsafe { (self.api.setup_experiment)(self.c, 0, 0.0, 0.0, 0, 0.0) }
    }
    pub fn enter(&self) -> fmi2Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.do_step)(self.c, t, h, 0) }
    }

    /// fmi2GetFMUstate into a new state.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            unsafe { (self.api.get_fmu_state)(self.c, &mut s) },
            fmi2Status::Ok
        );
        assert!(!s.is_null());
        s
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(
            unsafe { (self.api.free_fmu_state)(self.c, &mut s) },
            fmi2Status::Ok
        );
        assert!(s.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        assert_eq!(
            unsafe { (self.api.serialized_size)(self.c, s, &mut size) },
            fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        let status =
            unsafe { (self.api.serialize)(self.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, size) };
        assert_eq!(status, fmi2Status::Ok);
        bytes
    }
    /// fmi2DeSerializeFMUstate: the status and the state (NULL unless fmi2OK).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            (self.api.deserialize)(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut s,
            )
        };
        (status, s)
    }

    pub fn log(&self) -> Vec<LogLine> {
        self.recorder.lines.lock().unwrap().clone()
    }

    /// The last logStatusError message.
    pub fn last_error(&self) -> String {
        let lines = self.log();
        let line = lines
            .iter()
            .rev()
            .find(|l| l.category == "logStatusError")
            .unwrap_or_else(|| panic!("no error logged: {lines:?}"))
            .clone();
        assert_eq!(line.status, fmi2Status::Error);
        line.message
    }
}

impl Drop for Inst<'_> {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// The Reference-FMUs' state test: `a` initialised (and stepped to t1 = 1 s): save, step to
/// 2 s with `change` applied, read `outputs`; restore, apply `change` again, step again: equal
/// outputs. Then serialise the t1 state, deserialise it into `fresh` (only instantiated, on
/// the same FMU), restore it there: t1's outputs; apply `change`, step: equal outputs again.
/// Returns the serialised bytes.
pub fn check_state_round_trip(
    a: &Inst,
    fresh: &Inst,
    change: &[(&str, f64)],
    outputs: &[&str],
) -> Vec<u8> {
    assert!(solved(a.step(0.0, 1.0)), "step to t1: {:?}", a.log().last());
    let at_t1 = a.reals(outputs);
    let saved = a.get_state();
    let apply = |inst: &Inst| {
        for (name, value) in change {
            assert_eq!(inst.set_real(name, *value), fmi2Status::Ok, "{name}");
        }
    };
    apply(a);
    assert!(solved(a.step(1.0, 1.0)));
    let at_t2 = a.reals(outputs);
    assert_ne!(
        at_t1, at_t2,
        "the change must change the outputs for the test to mean anything"
    );
    assert_eq!(a.set_state(saved), fmi2Status::Ok);
    assert_eq!(a.reals(outputs), at_t1, "restored outputs are t1's");
    assert_eq!(a.step(2.0, 1.0), fmi2Status::Error, "time is back at t1");
    assert_eq!(
        a.set_state(saved),
        fmi2Status::Ok,
        "a state restores out of the error state"
    );
    apply(a);
    assert!(solved(a.step(1.0, 1.0)));
    assert_eq!(
        a.reals(outputs),
        at_t2,
        "stepping again from the restored state"
    );

    let bytes = a.serialize(saved);
    a.free_state(saved);
    let (status, copy) = fresh.deserialize(&bytes);
    assert_eq!(status, fmi2Status::Ok, "{:?}", fresh.log().last());
    assert_eq!(
        fresh.set_state(copy),
        fmi2Status::Ok,
        "{:?}",
        fresh.log().last()
    );
    assert_eq!(fresh.reals(outputs), at_t1, "deserialised outputs are t1's");
    apply(fresh);
    assert!(solved(fresh.step(1.0, 1.0)), "{:?}", fresh.log().last());
    assert_eq!(
        fresh.reals(outputs),
        at_t2,
        "the fresh instance steps like the original"
    );
    assert_eq!(
        fresh.serialize(copy),
        bytes,
        "serialising the copy gives the same bytes"
    );
    fresh.free_state(copy);
    bytes
}

/// Bytes that are not a state of this FMU are fmi2Error with the reason logged: truncated,
/// another magic, another GUID (`other_guid`, same length), a changed payload byte, trailing
/// bytes, nothing at all; the instance recovers with fmi2Reset.
pub fn check_bad_state_bytes(inst: &Inst, bytes: &[u8], other_guid: &str) {
    let guid = inst.api.guid;
    assert_eq!(guid.len(), other_guid.len());
    let at = bytes
        .windows(guid.len())
        .position(|w| w == guid.as_bytes())
        .expect("the GUID is in the header");
    let mut wrong_guid = bytes.to_vec();
    wrong_guid[at..at + guid.len()].copy_from_slice(other_guid.as_bytes());
    let mut wrong_magic = bytes.to_vec();
    wrong_magic[0] ^= 0x20;
    let mut flipped = bytes.to_vec();
    *flipped.last_mut().unwrap() ^= 1;
    let mut longer = bytes.to_vec();
    longer.push(0);
    let cases: [(&str, &[u8], &str); 6] = [
        ("truncated", &bytes[..bytes.len() - 3], "truncated"),
        ("magic", &wrong_magic, "bad magic"),
        ("guid", &wrong_guid, "GUID"),
        ("checksum", &flipped, "checksum"),
        ("trailing", &longer, "after the serialised state"),
        ("empty", &[], "bad magic"),
    ];
    for (what, case, reason) in cases {
        let (status, state) = inst.deserialize(case);
        assert_eq!(status, fmi2Status::Error, "{what}");
        assert!(state.is_null(), "{what}");
        let error = inst.last_error();
        assert!(
            error.starts_with("fmi2DeSerializeFMUstate: "),
            "{what}: {error}"
        );
        assert!(error.contains(reason), "{what}: {error}");
        assert_eq!(inst.reset(), fmi2Status::Ok, "{what}");
    }
    assert_eq!(inst.set_state(std::ptr::null_mut()), fmi2Status::Error);
    assert!(inst.last_error().contains("NULL FMU state"));
    assert_eq!(inst.reset(), fmi2Status::Ok);
}

/// Calls out of order and a wrong GUID: fmi2Error (or NULL) with a logged reason, the
/// instance usable after fmi2Reset.
pub fn check_calls_out_of_order(api: &Api) {
    let log = Inst::with_guid(api, "wrong", "{00000000-0000-0000-0000-000000000000}")
        .err()
        .expect("a wrong GUID gives NULL");
    assert!(
        log.iter()
            .any(|l| l.category == "logStatusError" && l.message.contains("GUID mismatch")),
        "{log:?}"
    );
    let inst = Inst::new(api, "order");
    assert_eq!(inst.step(0.0, 1.0), fmi2Status::Error);
    assert!(inst
        .last_error()
        .starts_with("fmi2DoStep: may not be called in state instantiated"));
    assert_eq!(inst.reset(), fmi2Status::Ok);
    assert_eq!(inst.exit(), fmi2Status::Error);
    assert!(inst
        .last_error()
        .contains("may not be called in state instantiated"));
    assert_eq!(
        inst.enter(),
        fmi2Status::Error,
        "the error state allows no EnterInitializationMode"
    );
    assert!(inst.last_error().contains("state error"));
    assert_eq!(inst.reset(), fmi2Status::Ok);
    let mut x = 0.0;
    let vr = (api.vr)("mu").expect("both FMUs have mu");
    assert_eq!(
        unsafe { (api.get_real)(inst.c, &vr, 1, &mut x) },
        fmi2Status::Error
    );
    assert!(inst.last_error().contains("allowed in: initializationMode"));
    assert_eq!(inst.reset(), fmi2Status::Ok);
    assert_eq!(
        unsafe { (api.get_fmu_state)(inst.c, std::ptr::null_mut()) },
        fmi2Status::Error
    );
    assert_eq!(inst.reset(), fmi2Status::Ok);
    assert_eq!(inst.enter(), fmi2Status::Ok);
}

/// Resident set size (bytes) from /proc/self/statm (4 KiB pages, x86-64 Linux).
pub fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    statm
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse::<u64>()
        .unwrap()
        * 4096
}

/// 200 instantiate/free cycles, each running `cycle`, grow the resident set by < 512 KiB.
pub fn check_instantiate_free_cycles(api: &Api, cycle: impl Fn(&Inst, usize)) {
    let run = |i: usize| {
        let inst = Inst::new(api, &format!("cycle{i}"));
        cycle(&inst, i);
    };
    (0..20).for_each(run);
    let before = rss_bytes();
    (0..200).for_each(run);
    let growth = rss_bytes().saturating_sub(before);
    println!("RSS growth over 200 instantiate/free cycles: {growth} bytes");
    assert!(
        growth < 512 * 1024,
        "RSS grew by {growth} bytes over 200 cycles"
    );
}

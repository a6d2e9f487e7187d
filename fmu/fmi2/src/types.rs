//! The C types of FMI 2.0 (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), the fixed-arity
//! logger adapter for Rust hosts, and the log categories.

#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_void, CStr};

/// `fmi2Component`: an instance.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's pointer handed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved instance state (a `Box` of the FMU's state type).
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = u32;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (0 false, 1 true).
pub type fmi2Boolean = c_int;
/// `fmi2String`.
pub type fmi2String = *const c_char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Type`: 0 model exchange, 1 co-simulation (received as an int: never trust a C enum).
pub type fmi2Type = c_int;
/// `fmi2StatusKind`: 0 doStepStatus, 1 pendingStatus, 2 lastSuccessfulTime, 3 terminated.
pub type fmi2StatusKind = c_int;

/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;
/// `fmi2DoStepStatus`.
pub const STATUS_KIND_DO_STEP: fmi2StatusKind = 0;
/// `fmi2LastSuccessfulTime`.
pub const STATUS_KIND_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const STATUS_KIND_TERMINATED: fmi2StatusKind = 3;

/// `fmi2Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending.
    Pending = 5,
}

/// `fmi2CallbackLogger`, variadic as in C.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger (may be NULL here: then nothing is logged).
    pub logger: fmi2CallbackLogger,
    /// Unused (Rust's allocator serves the FMU).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Unused.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Unused (no asynchronous steps).
    pub stepFinished: fmi2StepFinished,
    /// Handed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// A logger with the fixed arity the FMU actually calls: (env, instanceName, status,
/// category, message = "%s", arg1 = the text).
pub type FixedArityLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The variadic `fmi2CallbackLogger` that calls `f`. Sound on the C ABIs of x86-64 (System
/// V: variadic arguments travel in the same registers as fixed ones, `al` is ignored by a
/// non-variadic callee) and AArch64 Linux (AAPCS64 likewise); not on Apple AArch64, where
/// variadic arguments go on the stack.
pub fn logger_from_fixed_arity(f: FixedArityLogger) -> fmi2CallbackLogger {
    // SAFETY: both are `extern "C"` function pointers of the same size; see the doc above
    // for why the call is ABI-compatible.
    Some(unsafe {
        std::mem::transmute::<
            FixedArityLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(f)
    })
}

/// The log categories (declared in the modelDescription, in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// State changes, configuration, cache decisions, solver progress.
    Events = 0,
    /// Calls that returned fmi2Warning, and the solver's doubts.
    StatusWarning = 1,
    /// Calls that returned fmi2Error, with the reason.
    StatusError = 2,
}

/// Name and description of each [`Category`].
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logEvents",
        "State transitions, configuration, cache re-use or rebuild, solver progress",
    ),
    (
        "logStatusWarning",
        "Reasons for fmi2Warning (solver doubts, tolerated arguments)",
    ),
    (
        "logStatusError",
        "Reasons for fmi2Error (calls out of order, bad inputs, solver errors)",
    ),
];

impl Category {
    /// Every category, in declaration order.
    pub const ALL: [Category; 3] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusError,
    ];

    /// The category's name as the logger receives it.
    pub fn c_name(self) -> &'static CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusError => c"logStatusError",
        }
    }
}

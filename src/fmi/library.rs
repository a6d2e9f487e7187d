//! The FMU's shared library: loading `binaries/<platform>/<modelIdentifier>.so` (FMI 2.0
//! standard §2.4) with libloading and resolving the 34 functions of the co-simulation
//! interface: the 25 common ones (§2.1: `fmi2GetTypesPlatform` … `fmi2GetDirectionalDerivative`)
//! and the 9 co-simulation ones (§4.2: `fmi2SetRealInputDerivatives` … `fmi2GetStringStatus`).
//!
//! The C types are those of `fmi2TypesPlatform.h` with the "default" platform (§2.1.2):
//! `fmi2Real` = double, `fmi2Integer` = `fmi2Boolean` = int, `fmi2ValueReference` =
//! unsigned int, `fmi2String` = const char*. Enumerations returned or passed (`fmi2Status`,
//! `fmi2Type`, `fmi2StatusKind`) are carried as `c_int` so that an out-of-range value from a
//! broken FMU is not undefined behaviour on the Rust side.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::path::{Path, PathBuf};

use libloading::Library;

use super::error::{FmiError, Result};

/// `fmi2Component`: the instance handle.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's pointer passed back to the callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2String`.
pub type Fmi2String = *const c_char;

/// The host's logger as the FMU sees it: in C, `fmi2CallbackLogger` is variadic
/// (`void (*)(env, instanceName, status, category, message, ...)`). Stable Rust cannot define
/// a variadic function, so the host defines a non-variadic one with a sixth integer-class
/// parameter, which receives the first variadic argument when it is a pointer or an integer
/// (see [`super::callbacks`] for why this is sound on the supported platforms and when the
/// sixth argument is read).
pub type LoggerCallee = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    c_int,
    Fmi2String,
    Fmi2String,
    usize,
);

/// `fmi2CallbackFunctions` (§2.1.5), laid out as in C.
#[repr(C)]
pub struct CallbackFunctions {
    /// `logger`.
    pub logger: Option<LoggerCallee>,
    /// `allocateMemory(nobj, size)`: calloc semantics.
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory(obj)`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished(env, status)`: only for asynchronous steps; we pass NULL.
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, c_int)>,
    /// `componentEnvironment`.
    pub component_environment: Fmi2ComponentEnvironment,
}

macro_rules! fmi2_functions {
    ($($field:ident = $symbol:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 34 FMI 2.0 co-simulation functions of a loaded FMU.
        ///
        /// The pointers are valid only while the [`Library`] they came from stays loaded:
        /// [`FmuLibrary`] keeps both together.
        #[allow(missing_docs)] // each field is the FMI function of the same name
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        /// The names of the 34 functions, in the order of the standard's headers.
        pub const FUNCTION_NAMES: &[&str] = &[$($symbol),*];

        impl Functions {
            /// Resolves every function; on failure, the names of all that are missing.
            ///
            /// # Safety
            /// `library` must be an FMI 2.0 library whose exported symbols of these names
            /// have the standard's signatures.
            unsafe fn resolve(library: &Library) -> std::result::Result<Functions, Vec<String>> {
                let mut missing = Vec::new();
                $(
                    let $field = match unsafe {
                        library.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($symbol)
                    } {
                        Ok(symbol) => Some(*symbol),
                        Err(_) => {
                            missing.push($symbol.to_string());
                            None
                        }
                    };
                )*
                match ($($field,)*) {
                    ($(Some($field),)*) => Ok(Functions { $($field,)* }),
                    _ => Err(missing),
                }
            }
        }
    };
}

fmi2_functions! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Fmi2Component, c_int, usize, *const Fmi2String) -> c_int;
    instantiate = "fmi2Instantiate": fn(Fmi2String, c_int, Fmi2String, Fmi2String, *const CallbackFunctions, c_int, c_int) -> Fmi2Component;
    free_instance = "fmi2FreeInstance": fn(Fmi2Component);
    setup_experiment = "fmi2SetupExperiment": fn(Fmi2Component, c_int, f64, f64, c_int, f64) -> c_int;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Fmi2Component) -> c_int;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Fmi2Component) -> c_int;
    terminate = "fmi2Terminate": fn(Fmi2Component) -> c_int;
    reset = "fmi2Reset": fn(Fmi2Component) -> c_int;
    get_real = "fmi2GetReal": fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut f64) -> c_int;
    get_integer = "fmi2GetInteger": fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut c_int) -> c_int;
    get_boolean = "fmi2GetBoolean": fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut c_int) -> c_int;
    get_string = "fmi2GetString": fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut Fmi2String) -> c_int;
    set_real = "fmi2SetReal": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const f64) -> c_int;
    set_integer = "fmi2SetInteger": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const c_int) -> c_int;
    set_boolean = "fmi2SetBoolean": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const c_int) -> c_int;
    set_string = "fmi2SetString": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2String) -> c_int;
    get_fmu_state = "fmi2GetFMUstate": fn(Fmi2Component, *mut Fmi2FmuState) -> c_int;
    set_fmu_state = "fmi2SetFMUstate": fn(Fmi2Component, Fmi2FmuState) -> c_int;
    free_fmu_state = "fmi2FreeFMUstate": fn(Fmi2Component, *mut Fmi2FmuState) -> c_int;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Fmi2Component, Fmi2FmuState, *mut usize) -> c_int;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Fmi2Component, Fmi2FmuState, *mut c_char, usize) -> c_int;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Fmi2Component, *const c_char, usize, *mut Fmi2FmuState) -> c_int;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const Fmi2ValueReference, usize, *const f64, *mut f64) -> c_int;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const c_int, *const f64) -> c_int;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Fmi2Component, *const Fmi2ValueReference, usize, *const c_int, *mut f64) -> c_int;
    do_step = "fmi2DoStep": fn(Fmi2Component, f64, f64, c_int) -> c_int;
    cancel_step = "fmi2CancelStep": fn(Fmi2Component) -> c_int;
    get_status = "fmi2GetStatus": fn(Fmi2Component, c_int, *mut c_int) -> c_int;
    get_real_status = "fmi2GetRealStatus": fn(Fmi2Component, c_int, *mut f64) -> c_int;
    get_integer_status = "fmi2GetIntegerStatus": fn(Fmi2Component, c_int, *mut c_int) -> c_int;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Fmi2Component, c_int, *mut c_int) -> c_int;
    get_string_status = "fmi2GetStringStatus": fn(Fmi2Component, c_int, *mut Fmi2String) -> c_int;
}

/// The platform folder of this host under `binaries/` (§2.4), if FMI 2.0 defines one.
pub fn platform_folder() -> Option<&'static str> {
    if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
        Some("linux64")
    } else if cfg!(all(target_os = "linux", target_pointer_width = "32")) {
        Some("linux32")
    } else if cfg!(all(target_os = "macos", target_pointer_width = "64")) {
        Some("darwin64")
    } else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
        Some("win64")
    } else if cfg!(all(target_os = "windows", target_pointer_width = "32")) {
        Some("win32")
    } else {
        None
    }
}

/// The shared-library extension of this host (§2.4: .so, .dylib, .dll).
pub fn library_extension() -> &'static str {
    std::env::consts::DLL_EXTENSION
}

/// `binaries/<platform>/<model_identifier>.<ext>` under the extracted FMU `dir`, or an error
/// naming what is missing (the platform folder, listing those present, or the binary).
pub fn binary_path(dir: &Path, model_identifier: &str) -> Result<PathBuf> {
    let platform = platform_folder().ok_or_else(|| {
        FmiError::Platform("FMI 2.0 defines no binaries folder for this host platform".into())
    })?;
    let binaries = dir.join("binaries");
    let folder = binaries.join(platform);
    let file = format!("{model_identifier}.{}", library_extension());
    let binary = folder.join(&file);
    if binary.is_file() {
        return Ok(binary);
    }
    let present: Vec<String> = std::fs::read_dir(&binaries)
        .map(|entries| {
            let mut names: Vec<String> = entries
                .filter_map(|e| e.ok())
                .filter(|e| e.path().is_dir())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            names
        })
        .unwrap_or_default();
    Err(FmiError::Platform(if !folder.is_dir() {
        if present.is_empty() {
            format!(
                "the FMU has no binaries/{platform}/ folder (no binaries at all: a source-only FMU?)"
            )
        } else {
            format!(
                "the FMU has no binaries/{platform}/ folder for this host; it has binaries for: {}",
                present.join(", ")
            )
        }
    } else {
        format!("the FMU has binaries/{platform}/ but not binaries/{platform}/{file}")
    }))
}

/// A loaded FMU library with its resolved functions. The functions are usable as long as
/// this value lives.
pub struct FmuLibrary {
    functions: Functions,
    path: PathBuf,
    // Declared last: dropped (dlclose) after everything else here.
    _library: Library,
}

impl std::fmt::Debug for FmuLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuLibrary")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

/// The loader's message with its cause (libloading's own text is only "dlopen failed").
pub(crate) fn loader_message(error: &libloading::Error) -> String {
    let mut text = error.to_string();
    let mut source = std::error::Error::source(error);
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}

/// Copies a C string returned by the FMU (NULL gives "").
///
/// # Safety
/// `text` must be NULL or point to a NUL-terminated string valid for the call.
pub(crate) unsafe fn c_text(text: *const c_char) -> String {
    if text.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(text) }
            .to_string_lossy()
            .into_owned()
    }
}

impl FmuLibrary {
    /// Loads `path` and resolves the 34 functions; checks `fmi2GetVersion` = "2.0" and
    /// `fmi2GetTypesPlatform` = "default".
    ///
    /// # Safety
    /// Loading runs the library's initialisers: `path` must be a trusted FMU binary.
    pub unsafe fn load(path: &Path) -> Result<FmuLibrary> {
        // dlopen searches the library path for a name without '/': load by absolute path.
        let absolute = std::path::absolute(path).map_err(|e| FmiError::io(path, e))?;
        let library = unsafe { Library::new(&absolute) }.map_err(|e| FmiError::Load {
            path: path.to_path_buf(),
            reason: loader_message(&e),
        })?;
        let functions = unsafe { Functions::resolve(&library) }.map_err(|missing| {
            FmiError::MissingSymbols {
                path: path.to_path_buf(),
                missing,
            }
        })?;
        let version = unsafe { c_text((functions.get_version)()) };
        if version != "2.0" {
            return Err(FmiError::Load {
                path: path.to_path_buf(),
                reason: format!("fmi2GetVersion returned \"{version}\", expected \"2.0\""),
            });
        }
        let types = unsafe { c_text((functions.get_types_platform)()) };
        if types != "default" {
            return Err(FmiError::Load {
                path: path.to_path_buf(),
                reason: format!("fmi2GetTypesPlatform returned \"{types}\", expected \"default\""),
            });
        }
        Ok(FmuLibrary {
            functions,
            path: path.to_path_buf(),
            _library: library,
        })
    }

    /// The resolved functions (valid while `self` lives).
    pub fn functions(&self) -> &Functions {
        &self.functions
    }

    /// The library file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn thirty_four_functions() {
        assert_eq!(super::FUNCTION_NAMES.len(), 34);
    }
}

//! [`crate::export_fmi2!`]: the `#[no_mangle]` C exports of one FMU, each a call into
//! [`crate::imp`] or [`crate::state`] for the model type given.

/// Expands, in the invoking crate (the FMU's cdylib), the 34 FMI 2.0 co-simulation functions
/// (`fmi2GetTypesPlatform`, `fmi2GetVersion` and the 32 instance functions) and the
/// packager's `corrugation_fmu_model_description` / `corrugation_fmu_documentation_html`,
/// each a one-line call into [`crate::imp`] or [`crate::state`] for `$model`. Invoke it once
/// per cdylib, in a module the crate re-exports (the functions are `pub`).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// `fmi2GetTypesPlatform`: `"default"`.
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::imp::fmi2GetTypesPlatform()
        }

        /// `fmi2GetVersion`: `"2.0"`.
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::imp::fmi2GetVersion()
        }

        /// NUL-terminated UTF-8 `modelDescription.xml`, valid for the library's lifetime (for
        /// the packager); NULL only if generation failed.
        #[no_mangle]
        pub extern "C" fn corrugation_fmu_model_description() -> *const ::std::ffi::c_char {
            static XML: ::std::sync::OnceLock<::std::ffi::CString> = ::std::sync::OnceLock::new();
            $crate::describe::model_description_text::<$model>(&XML)
        }

        /// NUL-terminated UTF-8 `documentation/index.html`, valid for the library's lifetime;
        /// NULL only if generation failed.
        #[no_mangle]
        pub extern "C" fn corrugation_fmu_documentation_html() -> *const ::std::ffi::c_char {
            static HTML: ::std::sync::OnceLock<::std::ffi::CString> = ::std::sync::OnceLock::new();
            $crate::describe::documentation_text::<$model>(&HTML)
        }

        /// `fmi2SetDebugLogging` (the body is `corrugation_fmi2::imp::fmi2SetDebugLogging`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::types::fmi2Component,
            loggingOn: $crate::types::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::imp::fmi2SetDebugLogging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        /// `fmi2Instantiate` (the body is `corrugation_fmi2::imp::fmi2Instantiate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::types::fmi2String,
            fmuType: $crate::types::fmi2Type,
            fmuGUID: $crate::types::fmi2String,
            fmuResourceLocation: $crate::types::fmi2String,
            functions: *const $crate::types::fmi2CallbackFunctions,
            visible: $crate::types::fmi2Boolean,
            loggingOn: $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Component {
            unsafe {
                $crate::imp::fmi2Instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    visible,
                    loggingOn,
                )
            }
        }

        /// `fmi2FreeInstance` (the body is `corrugation_fmi2::imp::fmi2FreeInstance`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::types::fmi2Component) {
            unsafe { $crate::imp::fmi2FreeInstance::<$model>(c) }
        }

        /// `fmi2SetupExperiment` (the body is `corrugation_fmi2::imp::fmi2SetupExperiment`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::types::fmi2Component,
            toleranceDefined: $crate::types::fmi2Boolean,
            tolerance: $crate::types::fmi2Real,
            startTime: $crate::types::fmi2Real,
            stopTimeDefined: $crate::types::fmi2Boolean,
            stopTime: $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::imp::fmi2SetupExperiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// `fmi2EnterInitializationMode` (the body is `corrugation_fmi2::imp::fmi2EnterInitializationMode`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2EnterInitializationMode::<$model>(c) }
        }

        /// `fmi2ExitInitializationMode` (the body is `corrugation_fmi2::imp::fmi2ExitInitializationMode`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2ExitInitializationMode::<$model>(c) }
        }

        /// `fmi2Terminate` (the body is `corrugation_fmi2::imp::fmi2Terminate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2Terminate::<$model>(c) }
        }

        /// `fmi2Reset` (the body is `corrugation_fmi2::imp::fmi2Reset`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2Reset::<$model>(c) }
        }

        /// `fmi2GetReal` (the body is `corrugation_fmi2::imp::fmi2GetReal`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetReal::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetInteger` (the body is `corrugation_fmi2::imp::fmi2GetInteger`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetInteger::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetBoolean` (the body is `corrugation_fmi2::imp::fmi2GetBoolean`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetString` (the body is `corrugation_fmi2::imp::fmi2GetString`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetString::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetReal` (the body is `corrugation_fmi2::imp::fmi2SetReal`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2SetReal::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetInteger` (the body is `corrugation_fmi2::imp::fmi2SetInteger`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2SetInteger::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetBoolean` (the body is `corrugation_fmi2::imp::fmi2SetBoolean`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetString` (the body is `corrugation_fmi2::imp::fmi2SetString`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2SetString::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetFMUstate` (the body is `corrugation_fmi2::state::fmi2GetFMUstate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::state::fmi2GetFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2SetFMUstate` (the body is `corrugation_fmi2::state::fmi2SetFMUstate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::state::fmi2SetFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2FreeFMUstate` (the body is `corrugation_fmi2::state::fmi2FreeFMUstate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::state::fmi2FreeFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2SerializedFMUstateSize` (the body is `corrugation_fmi2::state::fmi2SerializedFMUstateSize`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::state::fmi2SerializedFMUstateSize::<$model>(c, FMUstate, size) }
        }

        /// `fmi2SerializeFMUstate` (the body is `corrugation_fmi2::state::fmi2SerializeFMUstate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
            serializedState: *mut $crate::types::fmi2Byte,
            size: usize,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::state::fmi2SerializeFMUstate::<$model>(c, FMUstate, serializedState, size)
            }
        }

        /// `fmi2DeSerializeFMUstate` (the body is `corrugation_fmi2::state::fmi2DeSerializeFMUstate`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::types::fmi2Component,
            serializedState: *const $crate::types::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::state::fmi2DeSerializeFMUstate::<$model>(c, serializedState, size, FMUstate)
            }
        }

        /// `fmi2GetDirectionalDerivative` (the body is `corrugation_fmi2::imp::fmi2GetDirectionalDerivative`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::types::fmi2Component,
            vUnknown_ref: *const $crate::types::fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const $crate::types::fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const $crate::types::fmi2Real,
            dvUnknown: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::imp::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    vUnknown_ref,
                    nUnknown,
                    vKnown_ref,
                    nKnown,
                    dvKnown,
                    dvUnknown,
                )
            }
        }

        /// `fmi2SetRealInputDerivatives` (the body is `corrugation_fmi2::imp::fmi2SetRealInputDerivatives`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::types::fmi2Integer,
            value: *const $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value) }
        }

        /// `fmi2GetRealOutputDerivatives` (the body is `corrugation_fmi2::imp::fmi2GetRealOutputDerivatives`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::types::fmi2Integer,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetRealOutputDerivatives::<$model>(c, vr, nvr, order, value) }
        }

        /// `fmi2DoStep` (the body is `corrugation_fmi2::imp::fmi2DoStep`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::types::fmi2Component,
            currentCommunicationPoint: $crate::types::fmi2Real,
            communicationStepSize: $crate::types::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::imp::fmi2DoStep::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        /// `fmi2CancelStep` (the body is `corrugation_fmi2::imp::fmi2CancelStep`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2CancelStep::<$model>(c) }
        }

        /// `fmi2GetStatus` (the body is `corrugation_fmi2::imp::fmi2GetStatus`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Status,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetRealStatus` (the body is `corrugation_fmi2::imp::fmi2GetRealStatus`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetRealStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetIntegerStatus` (the body is `corrugation_fmi2::imp::fmi2GetIntegerStatus`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetIntegerStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetBooleanStatus` (the body is `corrugation_fmi2::imp::fmi2GetBooleanStatus`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetBooleanStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetStringStatus` (the body is `corrugation_fmi2::imp::fmi2GetStringStatus`).
        ///
        /// # Safety
        /// As FMI 2.0 requires of the caller: `c` is a live instance of this FMU, every
        /// pointer valid for the element count given.
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::imp::fmi2GetStringStatus::<$model>(c, s, value) }
        }
    };
}

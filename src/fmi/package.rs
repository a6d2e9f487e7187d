//! Packaging our FMUs (FMI 2.0 standard §2.4, "FMU Distribution").
//!
//! Each FMU cdylib — `corrugation-fmu` (`libcorrugation_fmu.so`, WheelsetTrackStability) and
//! `corrugation-fmu-curving` (`libcorrugation_fmu_curving.so`, VehicleCurving) — exports,
//! besides the 34 FMI functions, `corrugation_fmu_model_description()` and
//! `corrugation_fmu_documentation_html()` (NUL-terminated UTF-8, valid while the library is
//! loaded; both expanded by the shared `corrugation_fmi2::export_fmi2!`). [`package`] loads
//! the library, takes both texts, and writes the archive, e.g.:
//!
//! ```text
//! WheelsetTrackStability.fmu
//! ├── modelDescription.xml
//! ├── binaries/linux64/WheelsetTrackStability.so   (the cdylib, renamed)
//! └── documentation/index.html
//! ```
//!
//! The binary's name is the `modelIdentifier` of the description's `CoSimulation` element.
//! The written archive is then verified by opening it as a host would ([`super::Fmu::open`]:
//! extraction, model description, platform binary, all 34 functions) and comparing the GUID.

use std::ffi::c_char;
use std::path::{Path, PathBuf};

use libloading::Library;

use super::error::{FmiError, Result};
use super::library::{c_text, platform_folder};
use super::model_description::ModelDescription;

/// The symbol returning `modelDescription.xml`.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "corrugation_fmu_model_description";
/// The symbol returning `documentation/index.html`.
pub const DOCUMENTATION_SYMBOL: &str = "corrugation_fmu_documentation_html";
/// The file name cargo gives the `corrugation-fmu` cdylib on this platform.
pub const CDYLIB_FILE_NAME: &str = if cfg!(target_os = "windows") {
    "corrugation_fmu.dll"
} else if cfg!(target_os = "macos") {
    "libcorrugation_fmu.dylib"
} else {
    "libcorrugation_fmu.so"
};

/// The file name cargo gives the `corrugation-fmu-curving` cdylib (the VehicleCurving FMU)
/// on this platform.
pub const CURVING_CDYLIB_FILE_NAME: &str = if cfg!(target_os = "windows") {
    "corrugation_fmu_curving.dll"
} else if cfg!(target_os = "macos") {
    "libcorrugation_fmu_curving.dylib"
} else {
    "libcorrugation_fmu_curving.so"
};

/// What [`package`] wrote.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PackageReport {
    /// The `.fmu` written.
    pub fmu: PathBuf,
    /// The model's GUID.
    pub guid: String,
    /// The model identifier (the binary's name inside the archive).
    pub model_identifier: String,
    /// The number of scalar variables.
    pub variables: usize,
    /// The archive's size (bytes).
    pub bytes: u64,
}

/// The two texts the cdylib exports, read while it is loaded.
fn exported_texts(so: &Path) -> Result<(String, String)> {
    if !so.is_file() {
        return Err(FmiError::Package(format!(
            "{} does not exist (build it with `cargo build --release -p corrugation-fmu -p corrugation-fmu-curving`)",
            so.display()
        )));
    }
    // dlopen searches the library path for a name without '/': load by absolute path.
    let so = &std::path::absolute(so).map_err(|e| FmiError::io(so, e))?;
    // SAFETY: `so` is the corrugation-fmu cdylib the caller names; loading runs its
    // initialisers, as opening any FMU does.
    let library = unsafe { Library::new(so) }.map_err(|e| FmiError::Load {
        path: so.to_path_buf(),
        reason: super::library::loader_message(&e),
    })?;
    let text = |symbol: &str| -> Result<String> {
        // SAFETY: the symbol is declared by corrugation-fmu as
        // `extern "C" fn() -> *const c_char`, returning NUL-terminated UTF-8 that stays valid
        // while the library is loaded; it is copied before the library is dropped.
        unsafe {
            let f = library
                .get::<unsafe extern "C" fn() -> *const c_char>(symbol)
                .map_err(|_| {
                    FmiError::Package(format!(
                        "{} does not export {symbol}: is it the corrugation-fmu library?",
                        so.display()
                    ))
                })?;
            let pointer = f();
            if pointer.is_null() {
                return Err(FmiError::Package(format!("{symbol} returned NULL")));
            }
            Ok(c_text(pointer))
        }
    };
    let description = text(MODEL_DESCRIPTION_SYMBOL)?;
    let documentation = text(DOCUMENTATION_SYMBOL)?;
    Ok((description, documentation))
}

/// Packages the cdylib `so` into the `.fmu` at `out` (parent directories created, an
/// existing file replaced) and verifies the result by opening it as a host.
pub fn package(so: &Path, out: &Path) -> Result<PackageReport> {
    let (xml, html) = exported_texts(so)?;
    let description = ModelDescription::parse(&xml)?;
    let identifier = description.co_simulation.model_identifier.clone();
    let platform = platform_folder()
        .ok_or_else(|| FmiError::Package("FMI 2.0 defines no platform folder here".into()))?;
    let binary_name = format!(
        "binaries/{platform}/{identifier}.{}",
        super::library::library_extension()
    );
    let binary = std::fs::read(so).map_err(|e| FmiError::io(so, e))?;
    let entries: [(&str, &[u8]); 3] = [
        ("modelDescription.xml", xml.as_bytes()),
        (&binary_name, &binary),
        ("documentation/index.html", html.as_bytes()),
    ];
    super::archive::write_zip(out, &entries)?;

    let opened = super::Fmu::open(out).map_err(|e| {
        FmiError::Package(format!("the written {} fails to open: {e}", out.display()))
    })?;
    let reread = opened.model_description();
    if reread.guid != description.guid || reread.variables.len() != description.variables.len() {
        return Err(FmiError::Package(format!(
            "the written {} does not read back as written",
            out.display()
        )));
    }
    let packaged = std::fs::metadata(opened.binary())
        .map_err(|e| FmiError::io(opened.binary(), e))?
        .len();
    if packaged != binary.len() as u64 {
        return Err(FmiError::Package(format!(
            "{binary_name} in {} has {packaged} bytes, the library {}",
            out.display(),
            binary.len()
        )));
    }
    if !opened.dir().join("documentation/index.html").is_file() {
        return Err(FmiError::Package(format!(
            "{} lacks documentation/index.html",
            out.display()
        )));
    }
    let bytes = std::fs::metadata(out)
        .map_err(|e| FmiError::io(out, e))?
        .len();
    Ok(PackageReport {
        fmu: out.to_path_buf(),
        guid: description.guid,
        model_identifier: identifier,
        variables: description.variables.len(),
        bytes,
    })
}

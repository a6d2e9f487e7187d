//! FMI 2.0 co-simulation host and FMU packaging (FMI 2.0 standard, "Functional Mock-up
//! Interface for Model Exchange and Co-Simulation", version 2.0).
//!
//! - [`archive`]: the `.fmu` zip container (§2.4): extraction into a temporary directory,
//!   refusing path traversal; writing archives.
//! - [`model_description`]: `modelDescription.xml` (§2.2) with roxmltree.
//! - [`library`]: the shared library (`binaries/linux64/<modelIdentifier>.so`) loaded with
//!   libloading, its 34 co-simulation functions (§2.1, §4.2).
//! - [`callbacks`]: logger (collecting messages per instance), calloc/free (§2.1.5).
//! - [`instance`]: a safe instance: state handling, typed get/set by name or value
//!   reference, `fmi2DoStep`, errors with the FMU's log.
//! - [`package`]: builds `WheelsetTrackStability.fmu` from our `corrugation-fmu` cdylib.
//!
//! ```no_run
//! use corrugation::fmi::Fmu;
//! let fmu = Fmu::open("target/fmu/WheelsetTrackStability.fmu".as_ref())?;
//! let mut instance = fmu.instantiate("leading wheelset")?;
//! instance.setup_experiment(None, 0.0, None)?;
//! instance.enter_initialization_mode()?;
//! instance.set_real("trackLength", 12.0)?;
//! instance.exit_initialization_mode()?;
//! instance.set_real("tractionAngleHigh", 30.0)?;
//! instance.do_step(0.0, 1.0)?;
//! println!("{} unstable modes", instance.get_integer("nUnstable")?);
//! # Ok::<(), corrugation::fmi::FmiError>(())
//! ```

pub mod archive;
pub mod callbacks;
pub mod error;
pub mod instance;
pub mod library;
pub mod model_description;
pub mod package;
pub mod state;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

pub use archive::TempDir;
pub use error::{FmiError, LogRecord, Result, Status};
pub use instance::{Instance, InstantiateOptions};
pub use library::FmuLibrary;
pub use model_description::{
    Causality, CoSimulation, DefaultExperiment, Initial, ModelDescription, ScalarVariable, Value,
    Variability, VariableType,
};
pub use package::{package, PackageReport};

/// What the instances of one FMU share: the description, the loaded library and the
/// extracted directory. Field order is drop order: the library is unloaded before the
/// directory is removed.
struct Shared {
    description: ModelDescription,
    library: FmuLibrary,
    binary: PathBuf,
    live_instances: AtomicUsize,
    dir: TempDir,
}

/// An opened co-simulation FMU: extracted into a temporary directory (removed when the
/// `Fmu` and all its instances are gone), its model description parsed and its library
/// loaded with all 34 functions resolved.
///
/// The FMU's code runs inside this process: open only FMUs you trust, as with any native
/// library.
pub struct Fmu {
    shared: Arc<Shared>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("model", &self.shared.description.model_name)
            .field("binary", &self.shared.binary)
            .finish_non_exhaustive()
    }
}

impl Fmu {
    /// Opens the `.fmu` archive at `path`: extracts it, parses `modelDescription.xml`, loads
    /// `binaries/<platform>/<modelIdentifier>.so` and resolves its functions.
    pub fn open(path: &Path) -> Result<Fmu> {
        let dir = archive::extract(path)?;
        let description = ModelDescription::read(dir.path())?;
        let binary = library::binary_path(dir.path(), &description.co_simulation.model_identifier)?;
        // SAFETY: the caller opens an FMU it trusts (see the type's documentation); the
        // functions are resolved with the standard's signatures.
        let library = unsafe { FmuLibrary::load(&binary)? };
        Ok(Fmu {
            shared: Arc::new(Shared {
                description,
                library,
                binary,
                live_instances: AtomicUsize::new(0),
                dir,
            }),
        })
    }

    /// The model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// The directory the FMU was extracted into.
    pub fn dir(&self) -> &Path {
        self.shared.dir.path()
    }

    /// The loaded binary.
    pub fn binary(&self) -> &Path {
        &self.shared.binary
    }

    /// `fmuResourceLocation` (§2.1.6): the `file:` URI of the extracted `resources/` folder.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir().join("resources"))
    }

    /// Instantiates with logging off and no user interface.
    pub fn instantiate(&self, name: &str) -> Result<Instance> {
        self.instantiate_with(name, InstantiateOptions::default())
    }

    /// Instantiates with the given options. Refuses a second live instance when the model
    /// declares `canBeInstantiatedOnlyOncePerProcess`.
    pub fn instantiate_with(&self, name: &str, options: InstantiateOptions) -> Result<Instance> {
        let once = self
            .shared
            .description
            .co_simulation
            .can_be_instantiated_only_once_per_process;
        if once {
            if self
                .shared
                .live_instances
                .compare_exchange(0, 1, Ordering::SeqCst, Ordering::SeqCst)
                .is_err()
            {
                return Err(FmiError::Variable(format!(
                    "{} can be instantiated only once per process and already is",
                    self.shared.description.model_name
                )));
            }
        } else {
            self.shared.live_instances.fetch_add(1, Ordering::SeqCst);
        }
        Instance::new(
            Arc::clone(&self.shared),
            name,
            &self.resource_uri(),
            options,
        )
        .inspect_err(|_| {
            self.shared.live_instances.fetch_sub(1, Ordering::SeqCst);
        })
    }
}

/// A `file:` URI for an absolute path, percent-encoding every byte outside the unreserved
/// set and '/'.
pub fn file_uri(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let text = absolute.to_string_lossy().replace('\\', "/");
    let mut uri = String::from(if text.starts_with('/') {
        "file://"
    } else {
        "file:///"
    });
    for &byte in text.as_bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/:".contains(&byte) {
            uri.push(char::from(byte));
        } else {
            uri.push_str(&format!("%{byte:02X}"));
        }
    }
    uri
}

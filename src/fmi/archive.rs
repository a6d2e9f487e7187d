//! The `.fmu` container (FMI 2.0 standard §2.4, "FMU Distribution"): a zip archive with
//! `modelDescription.xml` at its root, `binaries/<platform>/<modelIdentifier>.<ext>`,
//! optional `documentation/`, `resources/`, `sources/`.
//!
//! [`extract`] unzips an archive into a fresh temporary directory ([`TempDir`], removed on
//! drop) and refuses entries that would land outside it (absolute paths, `..`, symbolic
//! links) instead of silently rewriting them. [`write_zip`] writes a deflated archive from
//! in-memory entries; [`read_entries`] reads one back (used to rewrite archives in tests).

use std::fs;
use std::io::{Read, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use super::error::{FmiError, Result};

/// A directory created fresh under the system temporary directory, removed with its contents
/// when dropped.
#[derive(Debug)]
pub struct TempDir {
    path: PathBuf,
}

impl TempDir {
    /// Creates `<tmp>/<prefix>-<pid>-<counter>-<nanos>`; never reuses an existing directory.
    pub fn new(prefix: &str) -> Result<TempDir> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let base = std::env::temp_dir();
        for _ in 0..100 {
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.subsec_nanos())
                .unwrap_or(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let path = base.join(format!("{prefix}-{}-{n}-{nanos}", std::process::id()));
            match fs::create_dir(&path) {
                Ok(()) => return Ok(TempDir { path }),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(FmiError::io(path, e)),
            }
        }
        Err(FmiError::io(
            base,
            std::io::Error::other("could not create a fresh temporary directory"),
        ))
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.path);
    }
}

/// Checks that a zip entry name of `archive` is a plain relative path that stays inside the
/// extraction directory, and returns it as a path ([`FmiError::Archive`] otherwise).
fn safe_relative_path(archive: &Path, name: &str) -> Result<PathBuf> {
    let bad = |reason: String| {
        Err(FmiError::Archive {
            path: archive.to_path_buf(),
            reason,
        })
    };
    if name.contains('\0') {
        return bad(format!("entry {name:?} contains a NUL byte"));
    }
    if name.contains('\\') {
        return bad(format!(
            "entry {name:?} contains a backslash (zip paths use '/')"
        ));
    }
    let path = Path::new(name);
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            Component::ParentDir => {
                return bad(format!(
                    "entry {name:?} contains '..' (path traversal refused)"
                ))
            }
            Component::RootDir | Component::Prefix(_) => {
                return bad(format!(
                    "entry {name:?} is an absolute path (path traversal refused)"
                ))
            }
        }
    }
    if out.as_os_str().is_empty() {
        return bad(format!("entry {name:?} has an empty path"));
    }
    Ok(out)
}

/// Unzips the `.fmu` at `archive` into a fresh temporary directory.
///
/// Refuses (with [`FmiError::Archive`]) entries with absolute paths, `..` components,
/// backslashes or NUL bytes, and symbolic links; nothing is written outside the directory.
pub fn extract(archive: &Path) -> Result<TempDir> {
    let file = fs::File::open(archive).map_err(|e| FmiError::io(archive, e))?;
    let bad = |reason: String| FmiError::Archive {
        path: archive.to_path_buf(),
        reason,
    };
    let mut zip = ZipArchive::new(file).map_err(|e| bad(format!("not a zip archive ({e})")))?;
    let dir = TempDir::new("corrugation-fmu")?;
    for index in 0..zip.len() {
        let mut entry = zip
            .by_index(index)
            .map_err(|e| bad(format!("entry {index}: {e}")))?;
        let name = entry
            .name()
            .map_err(|e| bad(format!("entry {index}: {e}")))?
            .into_owned();
        let relative = safe_relative_path(archive, &name)?;
        // The zip crate's own check, as a second line of defence.
        if entry.enclosed_name().is_none() {
            return Err(bad(format!("entry {name:?} escapes the archive directory")));
        }
        if entry.is_symlink() {
            return Err(bad(format!("entry {name:?} is a symbolic link (refused)")));
        }
        let target = dir.path().join(&relative);
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(|e| FmiError::io(&target, e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(|e| FmiError::io(parent, e))?;
        }
        let mut bytes = Vec::with_capacity(entry.size().min(1 << 30) as usize);
        entry
            .read_to_end(&mut bytes)
            .map_err(|e| bad(format!("entry {name:?}: {e}")))?;
        let mut out = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&target)
            .map_err(|e| FmiError::io(&target, e))?;
        out.write_all(&bytes)
            .map_err(|e| FmiError::io(&target, e))?;
    }
    Ok(dir)
}

/// Reads every file entry of a zip archive into memory: (name, bytes), in archive order.
/// Directory entries are skipped. Entry names are returned as stored (not checked).
pub fn read_entries(archive: &Path) -> Result<Vec<(String, Vec<u8>)>> {
    let file = fs::File::open(archive).map_err(|e| FmiError::io(archive, e))?;
    let bad = |reason: String| FmiError::Archive {
        path: archive.to_path_buf(),
        reason,
    };
    let mut zip = ZipArchive::new(file).map_err(|e| bad(format!("not a zip archive ({e})")))?;
    let mut entries = Vec::with_capacity(zip.len());
    for index in 0..zip.len() {
        let mut entry = zip
            .by_index(index)
            .map_err(|e| bad(format!("entry {index}: {e}")))?;
        if entry.is_dir() {
            continue;
        }
        let name = entry
            .name()
            .map_err(|e| bad(format!("entry {index}: {e}")))?
            .into_owned();
        let mut bytes = Vec::new();
        entry
            .read_to_end(&mut bytes)
            .map_err(|e| bad(format!("entry {name:?}: {e}")))?;
        entries.push((name, bytes));
    }
    Ok(entries)
}

/// Writes a deflated zip archive at `path` (replacing it) from (name, bytes) entries; the
/// parent directory is created if needed. Names use '/' as the separator.
pub fn write_zip<N: AsRef<str>, B: AsRef<[u8]>>(path: &Path, entries: &[(N, B)]) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(|e| FmiError::io(parent, e))?;
    }
    let file = fs::File::create(path).map_err(|e| FmiError::io(path, e))?;
    let mut zip = ZipWriter::new(std::io::BufWriter::new(file));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .unix_permissions(0o644)
        .large_file(false);
    let failed = |e: zip::result::ZipError| FmiError::Archive {
        path: path.to_path_buf(),
        reason: format!("cannot write: {e}"),
    };
    for (name, bytes) in entries {
        zip.start_file(name.as_ref(), options).map_err(failed)?;
        zip.write_all(bytes.as_ref())
            .map_err(|e| FmiError::io(path, e))?;
    }
    let mut writer = zip.finish().map_err(failed)?;
    writer.flush().map_err(|e| FmiError::io(path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_traversal_refused() {
        let dir = TempDir::new("corrugation-archive-test").unwrap();
        let good = dir.path().join("good.zip");
        write_zip(
            &good,
            &[
                ("modelDescription.xml", b"<x/>".as_slice()),
                ("binaries/linux64/a.so", b"\x7fELF".as_slice()),
            ],
        )
        .unwrap();
        let out = extract(&good).unwrap();
        assert_eq!(
            fs::read(out.path().join("binaries/linux64/a.so")).unwrap(),
            b"\x7fELF"
        );
        assert_eq!(read_entries(&good).unwrap().len(), 2);
        let extracted = out.path().to_path_buf();
        drop(out);
        assert!(!extracted.exists(), "the temporary directory is removed");

        for evil in ["../evil.txt", "/etc/evil", "a/../../evil", "a\\..\\evil"] {
            let path = dir.path().join("evil.zip");
            write_zip(&path, &[(evil, b"x".as_slice())]).unwrap();
            let error = extract(&path).unwrap_err().to_string();
            assert!(
                error.contains("refused") || error.contains("backslash"),
                "{evil}: {error}"
            );
        }
        let not_zip = dir.path().join("not.fmu");
        fs::write(&not_zip, b"hello").unwrap();
        let error = extract(&not_zip).unwrap_err().to_string();
        assert!(error.contains("not a zip archive"), "{error}");
    }
}

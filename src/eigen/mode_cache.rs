//! A disk cache of real modes, keyed by the matrices and settings that produced them.
//!
//! The key is a 128-bit hash of K's pattern and values, M's values, the extraction settings
//! and this crate's version, so a changed model or solver can only miss. A hit is not trusted
//! blindly either: before use, every cached mode's residual ‖Kφ − λMφ‖ is recomputed on the
//! current matrices and the inertia of K − ω_max² M is compared with the cached count; a
//! cached set that fails either check is discarded and recomputed.
//!
//! File layout (little-endian): the magic `CORRMOD2`; n, m, the Sturm count and the factor's
//! non-zeros as u64; the two Sturm shifts, m eigenvalues, m residuals and the n × m shapes
//! (column-major) as f64; last, the CRC-32 (IEEE) of everything before it as u32. Decoding
//! checks the length with checked arithmetic before it allocates and the CRC before it trusts
//! a value, so a damaged file (a flipped bit anywhere, a truncation) is a miss, deleted and
//! recomputed — never a panic, never a silently different mode. Files are written to a
//! temporary name unique to the process, thread and call, and renamed, so concurrent writers
//! never leave a torn file.

use std::fs;
use std::hash::Hasher;
use std::io::Write;
use std::path::{Path, PathBuf};

use faer::sparse::SparseColMat;
use faer::Mat;

use super::factor::PencilAnalysis;
use super::real_modes::{RealModeSettings, RealModes, SturmCheck};
use super::sparse_ops::{matvec, norm};
use crate::fe::SystemMatrices;

const MAGIC: &[u8; 8] = b"CORRMOD2";

/// Bytes of the trailing CRC-32.
const CHECKSUM_BYTES: usize = 4;

/// The default cache folder: `$CORRUGATION_CACHE_DIR`, else `$XDG_CACHE_HOME/corrugation`,
/// else `$HOME/.cache/corrugation`; `None` when none is set.
pub fn default_cache_dir() -> Option<PathBuf> {
    let var = |name: &str| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("CORRUGATION_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|p| p.join("corrugation")))
        .or_else(|| var("HOME").map(|p| p.join(".cache").join("corrugation")))
}

/// The cache key of the modes of `system` under `settings` (32 hex digits).
pub fn cache_key(system: &SystemMatrices, settings: &RealModeSettings) -> String {
    let mut fnv = Fnv1a::default();
    let mut sip = std::collections::hash_map::DefaultHasher::new();
    let mut feed = |bytes: &[u8]| {
        fnv.write(bytes);
        sip.write(bytes);
    };
    feed(env!("CARGO_PKG_VERSION").as_bytes());
    feed(MAGIC);
    feed_matrix(&mut feed, &system.stiffness, true);
    feed_matrix(&mut feed, &system.mass, false);
    // The time limit does not change the modes, so it is not part of the key.
    let modes_settings = RealModeSettings {
        max_solve_seconds: None,
        ..settings.clone()
    };
    let settings_json = serde_json::to_string(&modes_settings).unwrap_or_default();
    feed(settings_json.as_bytes());
    format!("{:016x}{:016x}", fnv.finish(), sip.finish())
}

fn feed_matrix(feed: &mut dyn FnMut(&[u8]), a: &SparseColMat<usize, f64>, pattern: bool) {
    feed(&(a.nrows() as u64).to_le_bytes());
    if pattern {
        for &p in a.symbolic().col_ptr() {
            feed(&(p as u64).to_le_bytes());
        }
        for &i in a.symbolic().row_idx() {
            feed(&(i as u64).to_le_bytes());
        }
    }
    for v in a.val() {
        feed(&v.to_bits().to_le_bytes());
    }
}

/// 64-bit FNV-1a (Fowler–Noll–Vo), a second, independent hash beside SipHash.
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Hasher for Fnv1a {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// Loads the cached modes of `key` from `dir` when they exist and pass the checks on
/// `system`; `None` otherwise (a failed file is removed).
pub fn load(dir: &Path, key: &str, system: &SystemMatrices, tolerance: f64) -> Option<RealModes> {
    let path = dir.join(format!("{key}.modes"));
    let bytes = fs::read(&path).ok()?;
    let modes = decode(&bytes, system.size());
    let verified = modes.filter(|m| verify(m, system, tolerance));
    if verified.is_none() {
        let _ = fs::remove_file(&path);
    }
    verified
}

/// Stores `modes` under `key` in `dir` (errors are returned for the caller to report; a
/// failed store costs only a recomputation next time).
pub fn store(dir: &Path, key: &str, modes: &RealModes) -> std::io::Result<()> {
    fs::create_dir_all(dir)?;
    let tmp = dir.join(unique_temporary_name(key));
    let written = (|| {
        let mut file = fs::File::create_new(&tmp)?;
        file.write_all(&encode(modes))?;
        file.sync_all()
    })();
    let result = written.and_then(|()| fs::rename(&tmp, dir.join(format!("{key}.modes"))));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `KEY.PID.THREAD.COUNT.tmp`: no two writers, in one process or several, share a name.
fn unique_temporary_name(key: &str) -> String {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let count = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let thread = format!("{:?}", std::thread::current().id());
    let thread: String = thread.chars().filter(char::is_ascii_digit).collect();
    format!("{key}.{}.{thread}.{count}.tmp", std::process::id())
}

/// The file's length for n equations and m modes, `None` when it overflows.
fn encoded_len(n: usize, m: usize) -> Option<usize> {
    let values = n
        .checked_mul(m)?
        .checked_add(m.checked_mul(2)?)?
        .checked_add(4 + 2)?;
    values
        .checked_mul(8)?
        .checked_add(MAGIC.len() + CHECKSUM_BYTES)
}

fn encode(modes: &RealModes) -> Vec<u8> {
    let (n, m) = (modes.shapes.nrows(), modes.shapes.ncols());
    let mut out = Vec::with_capacity(64 + 8 * (n + 2) * m);
    out.extend_from_slice(MAGIC);
    let words = [
        n as u64,
        m as u64,
        modes.sturm.expected as u64,
        modes.factor_nonzeros as u64,
    ];
    words
        .iter()
        .for_each(|w| out.extend_from_slice(&w.to_le_bytes()));
    let reals = [modes.sturm.lower_shift, modes.sturm.upper_shift];
    let columns = (0..m).flat_map(|k| (0..n).map(move |i| (i, k)));
    reals
        .iter()
        .chain(&modes.eigenvalues)
        .chain(&modes.residuals)
        .copied()
        .chain(columns.map(|(i, k)| modes.shapes[(i, k)]))
        .for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
    let checksum = crc32fast::hash(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

fn decode(bytes: &[u8], n_expected: usize) -> Option<RealModes> {
    let (content, checksum) = bytes.split_at_checked(bytes.len().checked_sub(CHECKSUM_BYTES)?)?;
    if crc32fast::hash(content).to_le_bytes() != checksum {
        return None;
    }
    let body = content.strip_prefix(MAGIC)?;
    let word = |i: usize| -> Option<u64> {
        Some(u64::from_le_bytes(
            body.get(8 * i..8 * i + 8)?.try_into().ok()?,
        ))
    };
    let (n, m, expected, nonzeros) = (
        word(0)? as usize,
        word(1)? as usize,
        word(2)? as usize,
        word(3)? as usize,
    );
    if n != n_expected || encoded_len(n, m) != Some(bytes.len()) {
        return None;
    }
    let real = |i: usize| f64::from_bits(word(4 + i).unwrap_or(0));
    let eigenvalues: Vec<f64> = (0..m).map(|k| real(2 + k)).collect();
    let residuals: Vec<f64> = (0..m).map(|k| real(2 + m + k)).collect();
    let shapes = Mat::from_fn(n, m, |i, k| real(2 + 2 * m + k * n + i));
    Some(RealModes {
        sturm: SturmCheck {
            lower_shift: real(0),
            upper_shift: real(1),
            expected,
            found: m,
        },
        eigenvalues,
        shapes,
        residuals,
        shifts: Vec::new(),
        factorization_seconds: 0.0,
        total_seconds: 0.0,
        factor_nonzeros: nonzeros,
    })
}

/// Every mode's residual on the current matrices and the Sturm count at the interval's end.
fn verify(modes: &RealModes, system: &SystemMatrices, tolerance: f64) -> bool {
    let n = system.size();
    let floor = modes.sturm.lower_shift.abs();
    let residuals_ok = (0..modes.len()).all(|k| {
        let phi: Vec<f64> = (0..n).map(|i| modes.shapes[(i, k)]).collect();
        let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
        matvec(&system.stiffness, &phi, &mut kp);
        matvec(&system.mass, &phi, &mut mp);
        let lambda = modes.eigenvalues[k];
        let reference = norm(&kp).max(lambda.abs().max(floor) * norm(&mp));
        let r: Vec<f64> = kp.iter().zip(&mp).map(|(a, b)| a - lambda * b).collect();
        reference > 0.0 && norm(&r) <= tolerance * reference
    });
    let count_ok = || {
        let analysis = PencilAnalysis::new(&system.stiffness, &system.mass).ok()?;
        let below = analysis
            .factor(modes.sturm.upper_shift)
            .ok()?
            .negative_pivots;
        Some(below == modes.sturm.expected && below == modes.len())
    };
    residuals_ok && count_ok() == Some(true)
}

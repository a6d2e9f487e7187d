//! Issue 22's bad-input corpus (tests/data/bad_inputs/cases.txt): every input of the issue's
//! "Found" list that once crashed, hung or answered wrongly exits 2 with one line of at most
//! 500 characters naming the parameter. Runs that last a minute are killed and fail: these
//! inputs must be refused before anything is built. The cache, sweep and FMU cases of the
//! list are held by the tests named in docs/reliability.md; the cache's bit flips of the
//! list are replayed end to end here too.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs the binary with `args`; (exit code, stderr). Killed after `limit`.
fn run(args: &[String], envs: &[(&str, &Path)], limit: Duration) -> (Option<i32>, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_corrugation"));
    command
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    for (key, value) in envs {
        command.env(key, value);
    }
    let mut child = command.spawn().expect("run corrugation");
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        stderr.read_to_string(&mut text).unwrap();
        text
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?} ran for {limit:?} instead of being refused");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    (status.code(), reader.join().unwrap())
}

fn corpus_dir() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("tests/data/bad_inputs")
}

#[test]
fn every_found_input_exits_2_with_one_line_naming_the_parameter() {
    let dir = corpus_dir();
    let cases = std::fs::read_to_string(dir.join("cases.txt")).unwrap();
    let cache = std::env::temp_dir().join(format!("corrugation-corpus-{}", std::process::id()));
    let mut count = 0;
    for line in cases
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let fields: Vec<&str> = line.splitn(3, '|').map(str::trim).collect();
        let [found, expected, args] = fields[..] else {
            panic!("cases.txt: {line:?} is not `found | expected | arguments`");
        };
        let mut args: Vec<String> = args
            .split_whitespace()
            .map(|a| a.replace("{dir}", "tests/data/bad_inputs"))
            .collect();
        let model_command = matches!(args.first().map(String::as_str), Some("stability"));
        if model_command && !args.iter().any(|a| a == "--max-memory-gib") {
            args.extend(["--max-memory-gib".into(), "8".into()]);
        }
        let (code, stderr) = run(
            &args,
            &[("CORRUGATION_CACHE_DIR", &cache)],
            Duration::from_secs(60),
        );
        let message = stderr.trim_end();
        assert_eq!(code, Some(2), "Found {found}, {args:?}: {stderr}");
        assert_eq!(
            message.lines().count(),
            1,
            "Found {found}, {args:?}: {stderr}"
        );
        assert!(
            message.contains(expected),
            "Found {found}, {args:?}: {stderr}"
        );
        assert!(
            message.len() <= 500,
            "Found {found}, {args:?}: {} bytes",
            message.len()
        );
        count += 1;
    }
    assert!(count >= 30, "{count} cases");
    let _ = std::fs::remove_dir_all(&cache);
}

/// Found 4: a flipped bit 61 or 63 of a `.modes` file's mode count (bytes 16–23) once made
/// every later run panic, and a flipped low bit of a mode shape moved ξ by 3e-8 unnoticed.
/// Now each damaged file is a miss: the run recomputes, reports the modes of the undamaged
/// cache to the last bit, and writes the file again byte for byte.
#[test]
fn damaged_mode_cache_files_are_recomputed_to_the_same_bits() {
    let scratch =
        std::env::temp_dir().join(format!("corrugation-corpus-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let cache = scratch.join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    let config = scratch.join("small.toml");
    std::fs::write(
        &config,
        "[track]\ntrack_length_m = 3.6\n[solver]\nf_max_hz = 800\nf_extract_hz = 1000\n",
    )
    .unwrap();
    let stability = || -> serde_json::Value {
        let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
            .args(["stability", "--json", "--config"])
            .arg(&config)
            .env("CORRUGATION_CACHE_DIR", &cache)
            .output()
            .expect("run corrugation");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{stderr}");
        assert!(!stderr.contains("panic"), "{stderr}");
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        serde_json::json!([report["modes"], report["min_damping_ratio"]])
    };
    let files = || -> Vec<(PathBuf, Vec<u8>)> {
        let mut files: Vec<_> = std::fs::read_dir(&cache)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "modes"))
            .map(|p| {
                let bytes = std::fs::read(&p).unwrap();
                (p, bytes)
            })
            .collect();
        files.sort();
        files
    };
    let reference = stability();
    let good = files();
    assert_eq!(
        good.len(),
        2,
        "the wheelset's and the track's modes are cached"
    );
    // Byte offsets (src/eigen/mode_cache.rs): magic 8, n, m, Sturm count, non-zeros (u64),
    // two shifts, m eigenvalues, m residuals, then the shapes (f64).
    let mode_count_bit = |bit: usize| (16 + bit / 8, bit % 8);
    let first_shape_low_bit = |bytes: &[u8]| {
        let m = u64::from_le_bytes(bytes[16..24].try_into().unwrap()) as usize;
        (8 + 32 + 16 + 16 * m, 0)
    };
    let damages: [[(usize, usize); 2]; 3] = [
        [mode_count_bit(61), first_shape_low_bit(&good[1].1)],
        [first_shape_low_bit(&good[0].1), mode_count_bit(63)],
        [mode_count_bit(63), mode_count_bit(61)],
    ];
    for damage in damages {
        for ((path, bytes), (byte, bit)) in good.iter().zip(damage) {
            let mut bad = bytes.clone();
            bad[byte] ^= 1 << bit;
            std::fs::write(path, bad).unwrap();
        }
        assert_eq!(
            stability(),
            reference,
            "{damage:?}: the same modes to the last bit"
        );
        assert_eq!(
            files(),
            good,
            "{damage:?}: the files are written again as they were"
        );
    }
    let _ = std::fs::remove_dir_all(&scratch);
}

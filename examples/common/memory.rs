//! Memory readings of the benchmarks, from Linux's /proc (shared by the `bench_*` examples
//! through `#[path]`; not every example uses every function).
#![allow(dead_code)]

/// A `/proc/<who>/status` field in kB, as MiB (`who`: "self" or a process id).
fn status_mib(who: &str, field: &str) -> Option<f64> {
    let status = std::fs::read_to_string(format!("/proc/{who}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Peak resident memory of this process since the last [`reset_peak_memory`] (VmHWM, MiB).
pub fn peak_memory_mib() -> Option<f64> {
    status_mib("self", "VmHWM:")
}

/// Resets VmHWM to the current resident size (Linux ≥ 4.0), so that each phase's or model's
/// peak is its own.
pub fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Resident memory of process `pid` now (VmRSS, MiB).
pub fn resident_mib(pid: u32) -> Option<f64> {
    status_mib(&pid.to_string(), "VmRSS:")
}

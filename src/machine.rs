//! What the machine offers, read where the system tells it.

/// The machine's physical memory (bytes), from `/proc/meminfo`; `None` where it cannot be read
/// (then no memory limit is applied).
pub fn physical_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

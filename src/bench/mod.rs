//! Benchmarks: accuracy against ground truth, wall time per stage, peak memory.
//! They print figures; tests never assert on time.

pub mod contour;
pub mod discrepancy;
pub mod fe;
pub mod material;
pub mod mesh;
pub mod photos;
pub mod runin;
pub mod wear;
pub mod wear_mesh;

/// Peak resident memory of this process in MiB (Linux `VmHWM`), if known.
pub fn peak_memory_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

//! CPU-time measurement shared by the benches (included with `#[path]`: not a bench target).
//! The machine is shared, so the benches time the CPU the process used, not the wall clock: a
//! step waiting for a core costs wall time but no CPU time.

// Each bench includes the module and uses what it needs.
#![allow(dead_code)]

use std::time::{Duration, Instant};

/// The CPU time `work` takes (all threads of the process), or its wall time where Linux's
/// schedstat is missing.
pub fn cpu_timed(work: impl FnOnce()) -> Duration {
    let (cpu0, wall0) = (cpu_time_ns(), Instant::now());
    work();
    match (cpu0, cpu_time_ns()) {
        (Some(a), Some(b)) => Duration::from_nanos(b - a),
        _ => wall0.elapsed(),
    }
}

/// CPU time of every thread of this process so far (ns), where Linux's schedstat exists.
pub fn cpu_time_ns() -> Option<u64> {
    let mut total = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

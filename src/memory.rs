//! The process's memory, counted: the planner's `--memory-limit` is checked
//! against what is really in use (grounding included), not against an
//! estimate of the search's own structures. `cap` wraps the system
//! allocator with one atomic counter; no limit is set on it, so running out
//! is always reported by the planner's own poll, never as an abort.
//!
//! The counter sees the bytes asked for, not what the allocator spends on
//! them: millions of small keys (a 12-byte `Vec<u32>` takes a 32-byte
//! chunk) leave the resident size far above it. So the probe is the larger
//! of the counter and the resident set size, which is what a user (and
//! `ulimit`, and the robot's OOM killer) measures.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::Instant;

#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

/// Bytes in use now: the allocator's count or the resident set, whichever
/// is larger.
pub fn in_use() -> usize {
    ALLOCATOR.allocated().max(resident_bytes())
}

/// How often the resident size is read again: the probe is polled
/// thousands of times a second, and reading `/proc` costs microseconds.
const RESIDENT_REFRESH_NANOS: u64 = 5_000_000;

/// The resident set size, read at most every [`RESIDENT_REFRESH_NANOS`];
/// 0 where `/proc/self/status` cannot be read.
fn resident_bytes() -> usize {
    static START: OnceLock<Instant> = OnceLock::new();
    static READ_AT: AtomicU64 = AtomicU64::new(0);
    static VALUE: AtomicUsize = AtomicUsize::new(0);
    let now = u64::try_from(START.get_or_init(Instant::now).elapsed().as_nanos())
        .unwrap_or(u64::MAX)
        .max(1);
    let read_at = READ_AT.load(Ordering::Relaxed);
    if read_at != 0 && now.saturating_sub(read_at) < RESIDENT_REFRESH_NANOS {
        return VALUE.load(Ordering::Relaxed);
    }
    let value = read_resident().unwrap_or(0);
    VALUE.store(value, Ordering::Relaxed);
    READ_AT.store(now, Ordering::Relaxed);
    value
}

fn read_resident() -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kib: usize = status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))?
        .trim()
        .strip_suffix("kB")?
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probe_sees_the_resident_set() {
        // A test binary is resident for at least a megabyte of code and data.
        assert!(resident_bytes() > 1 << 20);
        assert!(in_use() >= resident_bytes());
    }
}

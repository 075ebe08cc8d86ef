//! How much memory a computation may take: what the machine, its control group and the process's
//! address-space limit leave free. Used by the algorithms whose memory grows faster than `O(n)`
//! (the arrangement) to refuse cleanly, before allocating, instead of being killed or aborting.
//!
//! On Linux the figures come from `/proc/meminfo` (`MemAvailable`), the cgroup (v2 `memory.max`
//! less `memory.current`, or v1 `memory.limit_in_bytes` less `memory.usage_in_bytes`) and
//! `/proc/self/limits` (`Max address space` less the current `VmSize`); elsewhere nothing is known
//! and only the caller's own limit applies. A final `try_reserve` of the whole amount catches what
//! these miss.

use std::fmt;

/// What limits the memory available to this process.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The memory the system reports available (`MemAvailable`).
    System,
    /// The control group's memory limit less its usage.
    ControlGroup,
    /// The process's address-space limit (`ulimit -v`) less its current size.
    AddressSpace,
    /// An allocation of the whole amount was refused.
    Allocation,
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Source::System => "memory available on this machine",
            Source::ControlGroup => "the control group's memory limit",
            Source::AddressSpace => "the address-space limit (ulimit -v)",
            Source::Allocation => "an allocation of that size was refused",
        })
    }
}

/// The memory this process can still use, and what limits it; `None` when nothing is known.
pub fn available() -> Option<(u64, Source)> {
    let mut limits = Vec::new();
    if let Some(kib) = field_kib("/proc/meminfo", "MemAvailable:") {
        limits.push((kib * 1024, Source::System));
    }
    if let Some(free) = cgroup_free() {
        limits.push((free, Source::ControlGroup));
    }
    if let Some(free) = address_space_free() {
        limits.push((free, Source::AddressSpace));
    }
    limits.into_iter().min_by_key(|&(bytes, _)| bytes)
}

/// Whether `bytes` can be allocated now: a `try_reserve` of that size, released at once. Catches an
/// address-space limit that the figures of [`available`] do not show.
pub fn can_allocate(bytes: usize) -> bool {
    let mut probe: Vec<u8> = Vec::new();
    probe.try_reserve_exact(bytes).is_ok()
}

/// `bytes` for people: `512 B`, `1.5 KiB`, `3.2 GiB`.
pub fn format_bytes(bytes: u64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        return format!("{bytes} B");
    }
    let text = if value >= 10.0 { format!("{value:.0}") } else { format!("{value:.1}") };
    format!("{} {}", text.strip_suffix(".0").unwrap_or(&text), UNITS[unit])
}

/// A `Name:   123 kB` field of a `/proc` file, in KiB.
fn field_kib(path: &str, name: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with(name))?;
    line[name.len()..].split_whitespace().next()?.parse().ok()
}

fn read_number(path: &str) -> Option<u64> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

fn cgroup_free() -> Option<u64> {
    // v2: "max" when unlimited (not a number, so None).
    if let (Some(max), Some(current)) =
        (read_number("/sys/fs/cgroup/memory.max"), read_number("/sys/fs/cgroup/memory.current"))
    {
        return Some(max.saturating_sub(current));
    }
    let (limit, usage) = (
        read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes")?,
        read_number("/sys/fs/cgroup/memory/memory.usage_in_bytes")?,
    );
    // v1 reports "unlimited" as a huge number.
    (limit < 1 << 60).then(|| limit.saturating_sub(usage))
}

fn address_space_free() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits.lines().find(|l| l.starts_with("Max address space"))?;
    // "Max address space  <soft>  <hard>  bytes": the soft limit, or "unlimited".
    let soft: u64 = line["Max address space".len()..].split_whitespace().next()?.parse().ok()?;
    let used = field_kib("/proc/self/status", "VmSize:")? * 1024;
    Some(soft.saturating_sub(used))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_read_as_people_write_them() {
        assert_eq!(format_bytes(0), "0 B");
        assert_eq!(format_bytes(1023), "1023 B");
        assert_eq!(format_bytes(1024), "1 KiB");
        assert_eq!(format_bytes(1536), "1.5 KiB");
        assert_eq!(format_bytes(4 << 30), "4 GiB");
        assert_eq!(format_bytes(3_435_973_837), "3.2 GiB");
        assert_eq!(format_bytes(250 << 20), "250 MiB");
    }

    #[test]
    fn a_huge_allocation_is_refused_not_aborted() {
        assert!(!can_allocate(usize::MAX / 2));
        assert!(can_allocate(1 << 20));
    }
}

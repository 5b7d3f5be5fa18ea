//! Memory measurements of a solve.
//!
//! - Rust heap: the peak of the bytes allocated through the global allocator during the
//!   solve, above the level at its start. The library installs no allocator; the binary
//!   that wants this number installs a counting one and hands it over as a [`HeapProbe`].
//!   Allocations of C libraries (IPOPT, MUMPS) do not pass through it and are not counted.
//! - Resident set: the growth of the process's peak resident set size (`VmHWM` in
//!   `/proc/self/status`) during the solve, after asking the allocator to return its free
//!   memory to the system ([`HeapProbe::release_free_memory`]) and resetting the peak to
//!   the current resident size (`echo 5 > /proc/self/clear_refs`, Linux ≥ 4.0). It sees
//!   every allocation that is touched, C ones included, in pages. Memory the allocator
//!   still holds from earlier solves is reused without growing the resident set, so the
//!   number is a lower bound of the solve's footprint. It is unavailable (`None`) where the
//!   reset or the file is not.

use std::fs;

/// Counters of a global allocator, read by the benchmark around each measured solve.
///
/// Implementations must be cheap and must not allocate.
pub trait HeapProbe {
    /// Bytes currently allocated (requested sizes, not counting the allocator's overhead).
    fn current_bytes(&self) -> usize;
    /// The largest [`current_bytes`](HeapProbe::current_bytes) since the last
    /// [`reset_peak`](HeapProbe::reset_peak).
    fn peak_bytes(&self) -> usize;
    /// Sets the peak to the current number of bytes.
    fn reset_peak(&self);
    /// Returns the allocator's free memory to the operating system where it can (glibc:
    /// `malloc_trim`), so that the resident set holds only live allocations. The default
    /// does nothing.
    fn release_free_memory(&self) {}
}

/// A window over one solve: started before it, read after it.
pub(super) struct MemoryWindow<'a> {
    heap: Option<(&'a dyn HeapProbe, usize)>,
    rss_start_kib: Option<u64>,
}

impl<'a> MemoryWindow<'a> {
    /// Resets the peaks and records the current levels.
    pub(super) fn start(heap: Option<&'a dyn HeapProbe>) -> Self {
        if let Some(probe) = heap {
            probe.release_free_memory();
        }
        let rss_start_kib = if reset_peak_rss() {
            status_kib("VmRSS:")
        } else {
            None
        };
        let heap = heap.map(|probe| {
            probe.reset_peak();
            (probe, probe.current_bytes())
        });
        Self {
            heap,
            rss_start_kib,
        }
    }

    /// Peak heap growth in bytes, if a probe was given.
    pub(super) fn peak_heap_bytes(&self) -> Option<u64> {
        self.heap.map(|(probe, start)| {
            let growth = probe.peak_bytes().saturating_sub(start);
            u64::try_from(growth).unwrap_or(u64::MAX)
        })
    }

    /// Peak resident-set growth in bytes, if it could be measured.
    pub(super) fn peak_rss_delta_bytes(&self) -> Option<u64> {
        let start = self.rss_start_kib?;
        let peak = status_kib("VmHWM:")?;
        Some(peak.saturating_sub(start).saturating_mul(1024))
    }
}

/// Resets the process's peak resident set size to its current one; `false` if the kernel
/// does not offer it.
fn reset_peak_rss() -> bool {
    fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// A `kB` field of `/proc/self/status`, e.g. `VmHWM:`.
fn status_kib(field: &str) -> Option<u64> {
    let status = fs::read_to_string("/proc/self/status").ok()?;
    parse_status_kib(&status, field)
}

/// The value in kB of the line starting with `field` in the text of `/proc/<pid>/status`.
fn parse_status_kib(status: &str, field: &str) -> Option<u64> {
    let line = status.lines().find(|line| line.starts_with(field))?;
    let mut words = line[field.len()..].split_whitespace();
    let value = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_fields_are_parsed_in_kib() {
        let status = "Name:\thopper\nVmHWM:\t   12345 kB\nVmRSS:\t    2048 kB\nThreads:\t1\n";
        assert_eq!(parse_status_kib(status, "VmHWM:"), Some(12345));
        assert_eq!(parse_status_kib(status, "VmRSS:"), Some(2048));
        assert_eq!(parse_status_kib(status, "VmSwap:"), None);
        assert_eq!(parse_status_kib(status, "Threads:"), None);
    }

    #[test]
    fn a_window_without_a_probe_reports_no_heap() {
        let window = MemoryWindow::start(None);
        assert_eq!(window.peak_heap_bytes(), None);
    }
}

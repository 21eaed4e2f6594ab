//! Memory: what a run of n particles needs (what this process can get is
//! [`crate::memory::available_memory`]).

/// Memory estimate per particle (measured 1.0–1.1 KB peak RSS, docs/performance.md).
pub(super) const BYTES_PER_PARTICLE: u64 = 1200;
/// Estimated peak memory \[bytes\] of a run of `n` particles: [`BYTES_PER_PARTICLE`] each and
/// 20 MB for the process.
pub(super) fn memory_estimate(n: f64) -> f64 {
    n * BYTES_PER_PARTICLE as f64 + 20e6
}

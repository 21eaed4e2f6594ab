//! What memory this process can get, for the checks that refuse a run before it allocates
//! more than the machine has (the scene's Δx and averaging radius, the builder's radius).

/// Bytes of memory a new run can get: the least of
/// - `MemAvailable` of /proc/meminfo;
/// - `CommitLimit − Committed_AS` where the kernel refuses to overcommit
///   (`/proc/sys/vm/overcommit_memory` = 2: a larger allocation fails outright);
/// - the cgroup's limit less its usage (`memory.max − memory.current`, cgroup v2, or
///   `memory.limit_in_bytes − memory.usage_in_bytes`, v1), where one is set;
///
/// 16 GB where none of these can be read (not Linux).
pub fn available_memory() -> f64 {
    let read = |path: &str| std::fs::read_to_string(path).ok();
    let number = |path: &str| read(path).and_then(|s| s.trim().parse::<f64>().ok());
    let meminfo = read("/proc/meminfo").unwrap_or_default();
    let kib = |key: &str| {
        let line = meminfo.lines().find(|l| l.starts_with(key))?;
        let v: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(v * 1024.0)
    };
    let strict = read("/proc/sys/vm/overcommit_memory")
        .as_deref()
        .map(str::trim)
        == Some("2");
    let commit = kib("CommitLimit:")
        .zip(kib("Committed_AS:"))
        .filter(|_| strict)
        .map(|(limit, used)| limit - used);
    // `memory.max` reads "max" where no limit is set: no number, no bound.
    let cgroup_v2 = number("/sys/fs/cgroup/memory.max")
        .zip(number("/sys/fs/cgroup/memory.current"))
        .map(|(limit, used)| limit - used);
    let cgroup_v1 = number("/sys/fs/cgroup/memory/memory.limit_in_bytes")
        .zip(number("/sys/fs/cgroup/memory/memory.usage_in_bytes"))
        .map(|(limit, used)| limit - used);
    [kib("MemAvailable:"), commit, cgroup_v2, cgroup_v1]
        .into_iter()
        .flatten()
        .filter(|v| v.is_finite())
        .reduce(f64::min)
        .unwrap_or(16e9)
        .max(0.0)
}

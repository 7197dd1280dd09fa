//! Shared helpers for the throughput benchmarks: repeat a kernel, report the median rate.
//! Figures are printed, never asserted (timings are not tests).

use didymos_physics::hydro::MaterialModel;
use didymos_physics::materials;
use std::time::Instant;

/// Result of a timed kernel.
#[derive(Clone, Copy, Debug)]
pub struct Rate {
    /// Median work items per second over the repetitions.
    pub median_per_s: f64,
    /// Fastest repetition, items per second.
    pub max_per_s: f64,
    /// Slowest repetition, items per second.
    pub min_per_s: f64,
}

/// Runs `kernel` (which performs `items` work items) `reps` times after one warm-up call.
pub fn measure(items: u64, reps: usize, mut kernel: impl FnMut()) -> Rate {
    kernel();
    let secs = time_repeats(reps, kernel);
    rate_of(items as f64, &secs)
}

/// Wall-clock time in seconds of each of `reps` (at least 1) calls of `kernel`, in call order.
/// No warm-up call: the caller decides what warming up means (a solver may need cycles, not
/// one call).
pub fn time_repeats(reps: usize, mut kernel: impl FnMut()) -> Vec<f64> {
    (0..reps.max(1))
        .map(|_| {
            let t = Instant::now();
            kernel();
            t.elapsed().as_secs_f64().max(1e-12)
        })
        .collect()
}

/// Rates `items / t` for wall times `secs` (s): median, fastest and slowest. An empty slice
/// gives zeros.
pub fn rate_of(items: f64, secs: &[f64]) -> Rate {
    let mut rates: Vec<f64> = secs.iter().map(|&t| items / t.max(1e-12)).collect();
    if rates.is_empty() {
        return Rate {
            median_per_s: 0.0,
            max_per_s: 0.0,
            min_per_s: 0.0,
        };
    }
    rates.sort_by(f64::total_cmp);
    Rate {
        median_per_s: rates[rates.len() / 2],
        max_per_s: rates[rates.len() - 1],
        min_per_s: rates[0],
    }
}

/// CPU time used so far by all live threads of this process, s: the sum of the per-thread run
/// times in `/proc/self/task/*/schedstat` (Linux, ns resolution). `None` where that is not
/// available. Threads that have exited are not counted, so sample it while the worker threads
/// of interest are alive.
pub fn process_cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    let mut any = false;
    for task in std::fs::read_dir("/proc/self/task").ok()?.flatten() {
        let Ok(text) = std::fs::read_to_string(task.path().join("schedstat")) else {
            continue;
        };
        if let Some(v) = text
            .split_whitespace()
            .next()
            .and_then(|f| f.parse::<u64>().ok())
        {
            ns += v;
            any = true;
        }
    }
    any.then_some(ns as f64 * 1e-9)
}

/// Busy time of the whole machine so far, CPU-seconds summed over CPUs: user, nice, system,
/// irq, softirq and steal from the first line of `/proc/stat` (Linux, in USER_HZ = 1/100 s
/// ticks). `None` where that is not available. With [`process_cpu_seconds`] it tells how much
/// of the machine other processes took during a measurement.
pub fn machine_busy_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/stat").ok()?;
    let line = text.lines().next()?;
    let ticks: Vec<u64> = line
        .split_whitespace()
        .skip(1)
        .map(|f| f.parse::<u64>().unwrap_or(0))
        .collect();
    // Fields: user nice system idle iowait irq softirq steal guest guest_nice.
    let busy: u64 = [0usize, 1, 2, 5, 6, 7]
        .iter()
        .map(|&i| ticks.get(i).copied().unwrap_or(0))
        .sum();
    Some(busy as f64 / 100.0)
}

/// A library material as the benchmarks' solver sees it: a gas is the background fill and takes
/// no tension; a solid has no tensile cut-off (no failure model yet) and no strength.
pub fn library_model(name: &str, shock_slope: f64, gas: bool) -> Result<MaterialModel, String> {
    let entry = materials::lookup(name).ok_or_else(|| format!("no library material {name}"))?;
    Ok(MaterialModel {
        name: name.into(),
        eos: entry.eos.build().map_err(|e| format!("{name}: {e}"))?,
        shock_slope,
        p_min: if gas { 0.0 } else { -1e30 },
        background: gas,
        strength: None,
    })
}

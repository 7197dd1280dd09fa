//! The benchmark cases of Stickle et al. (2020), Icarus 338, 113446, by name: their decks at a
//! chosen resolution, the published figures of the paper's Table 6, a run's figures beside
//! them (`didymos compare`), and convergence studies over resolutions (`didymos converge`).

use crate::catalog::{self, CaseInfo};
use crate::error::CommandError;
use crate::plot::{write_panels, Panel, Series};
use didymos_io::deck::{parse_deck, Deck};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Resolution of a built-in case when `--cppr` is not given (the paper's comparison
/// resolution for Case 1a).
pub const DEFAULT_CPPR: u32 = 20;

/// One row of the paper's Table 6 (Case 1a, 2-D, strengthless Al-6061 into Al-6061 at
/// 5 km/s).
#[derive(Clone, Copy, Debug)]
pub struct Published {
    /// Code.
    pub code: &'static str,
    /// Resolution as the paper gives it.
    pub resolution: &'static str,
    /// Time after impact, s.
    pub time: f64,
    /// Crater depth, m (not all codes reported one).
    pub depth: Option<f64>,
    /// Crater diameter, m.
    pub diameter: Option<f64>,
    /// Momentum enhancement β, dimensionless.
    pub beta: f64,
}

const fn row(
    code: &'static str,
    resolution: &'static str,
    t_us: f64,
    depth_cm: Option<f64>,
    diameter_cm: Option<f64>,
    beta: f64,
) -> Published {
    Published {
        code,
        resolution,
        time: t_us * 1e-6,
        depth: match depth_cm {
            Some(d) => Some(d * 1e-2),
            None => None,
        },
        diameter: match diameter_cm {
            Some(d) => Some(d * 1e-2),
            None => None,
        },
        beta,
    }
}

/// Stickle et al. (2020), Table 6: Case 1a at 100 and 400 µs.
pub const TABLE6: [Published; 9] = [
    row("iSALE", "40 cppr", 100.0, Some(3.05), Some(5.37), 4.02),
    row("CTH 2-D", "20 cppr", 100.0, Some(3.20), Some(5.54), 4.54),
    row("RAGE", "20 cppr", 100.0, None, None, 5.40),
    row("PAGOSA", "20 cppr", 100.0, Some(3.17), Some(5.47), 6.45),
    row("Spheral 2-D", "nrI = 20", 100.0, None, None, 5.92),
    row("iSALE", "40 cppr", 400.0, Some(4.87), Some(8.87), 8.68),
    row("CTH 2-D", "20 cppr", 400.0, Some(5.18), Some(9.19), 10.22),
    row("PAGOSA", "20 cppr", 400.0, Some(5.10), Some(9.12), 10.16),
    row("RAGE", "20 cppr", 400.0, Some(5.2), Some(8.4), 9.14),
];

/// The comparison times of the paper, s.
pub const COMPARISON_TIMES: [f64; 2] = [100e-6, 400e-6];

/// Share of its value by which the published inter-code range is widened on each side for
/// the acceptance band (5 %).
pub const BAND_WIDENING: f64 = 0.05;

/// The published inter-code range at `time` (s) of one quantity, widened by
/// [`BAND_WIDENING`] of each end's value: `(low, high)`, or `None` when no code reported it.
pub fn published_band(time: f64, q: fn(&Published) -> Option<f64>) -> Option<(f64, f64)> {
    let v: Vec<f64> = TABLE6
        .iter()
        .filter(|r| (r.time - time).abs() < 1e-9)
        .filter_map(q)
        .collect();
    if v.is_empty() {
        return None;
    }
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((lo * (1.0 - BAND_WIDENING), hi * (1.0 + BAND_WIDENING)))
}

/// Looks a runnable case up, or says which exist.
pub fn runnable_case(name: &str) -> Result<&'static CaseInfo, CommandError> {
    let names = || {
        catalog::CASES
            .iter()
            .filter(|c| c.runnable)
            .map(|c| c.name)
            .collect::<Vec<_>>()
            .join(", ")
    };
    match catalog::find(name) {
        Some(c) if c.runnable => Ok(c),
        Some(c) => Err(CommandError::NotAvailable(format!(
            "benchmark case `{}` ({}) needs models this build does not have yet; runnable \
             cases: {}",
            c.name,
            c.summary,
            names()
        ))),
        None => Err(CommandError::Input(format!(
            "`{name}` is not a built-in case; runnable cases: {}",
            names()
        ))),
    }
}

/// The deck of built-in case `case` at `cppr` cells per projectile radius (default
/// [`DEFAULT_CPPR`]), named `<case>-<cppr>cppr`, with `set` (`path=value`) applied last.
pub fn case_deck(case: &CaseInfo, cppr: Option<u32>, set: &[String]) -> Result<Deck, CommandError> {
    let text = case.deck.ok_or_else(|| {
        CommandError::NotAvailable(format!("benchmark case `{}` has no deck", case.name))
    })?;
    let cppr = cppr.unwrap_or(DEFAULT_CPPR);
    let mut all = catalog::cppr_overrides(cppr, case).map_err(CommandError::Input)?;
    all.push(format!("run.name={}-{cppr}cppr", case.name));
    all.extend(set.iter().cloned());
    Ok(parse_deck(&format!("{}.toml", case.name), text, &all)?)
}

/// The crater and β measures of a run at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measures {
    /// Time, s.
    pub time: f64,
    /// Crater depth by the simple finder, m.
    pub depth_simple: f64,
    /// Crater diameter by the simple finder, m.
    pub diameter_simple: f64,
    /// Crater depth by the robust finder, m.
    pub depth: f64,
    /// Crater diameter by the robust finder, m.
    pub diameter: f64,
    /// β by the boundary flux (the RAGE/PAGOSA definition), dimensionless.
    pub beta_boundary_flux: f64,
    /// β by CTH's lost mass × v90, dimensionless.
    pub beta_cth_v90: f64,
    /// β by the plane crossing (iSALE's tracer definition), dimensionless.
    pub beta_plane_crossing: f64,
}

const HISTORY_COLUMNS: [&str; 8] = [
    "time[s]",
    "crater_depth_simple[m]",
    "crater_diameter_simple[m]",
    "crater_depth_robust[m]",
    "crater_diameter_robust[m]",
    "beta_boundary_flux[-]",
    "beta_cth_v90[-]",
    "beta_plane_crossing[-]",
];

/// The impact measures of a run's `history.csv`, row by row.
#[derive(Clone, Debug)]
pub struct History {
    /// Rows in time order.
    pub rows: Vec<Measures>,
    /// Largest simulated time, s.
    pub end: f64,
}

impl History {
    /// Reads `dir/history.csv`; the run must have had a `[diagnostics]` section.
    pub fn read(dir: &Path) -> Result<Self, CommandError> {
        let path = dir.join("history.csv");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| CommandError::Input(format!("{}: cannot read: {e}", path.display())))?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let mut idx = [0usize; 8];
        for (k, name) in HISTORY_COLUMNS.iter().enumerate() {
            idx[k] = header.iter().position(|h| h == name).ok_or_else(|| {
                CommandError::Input(format!(
                    "{}: no column `{name}`: the run had no [diagnostics] section",
                    path.display()
                ))
            })?;
        }
        let mut rows = Vec::new();
        for (n, line) in lines.enumerate() {
            let f: Vec<&str> = line.split(',').collect();
            let mut v = [0.0f64; 8];
            for k in 0..8 {
                v[k] = f.get(idx[k]).and_then(|x| x.parse().ok()).ok_or_else(|| {
                    CommandError::Input(format!(
                        "{}: line {}: column `{}` is not a number",
                        path.display(),
                        n + 2,
                        HISTORY_COLUMNS[k]
                    ))
                })?;
            }
            rows.push(Measures {
                time: v[0],
                depth_simple: v[1],
                diameter_simple: v[2],
                depth: v[3],
                diameter: v[4],
                beta_boundary_flux: v[5],
                beta_cth_v90: v[6],
                beta_plane_crossing: v[7],
            });
        }
        let end = rows.last().map_or(0.0, |r| r.time);
        Ok(Self { rows, end })
    }

    /// The measures at `t` (s), interpolated linearly between the rows around it; `None`
    /// beyond the run's end.
    pub fn at(&self, t: f64) -> Option<Measures> {
        let k = self.rows.iter().position(|r| r.time >= t * (1.0 - 1e-9))?;
        let b = self.rows[k];
        if k == 0 || (b.time - t).abs() <= 1e-9 * t {
            return Some(b);
        }
        let a = self.rows[k - 1];
        let w = (t - a.time) / (b.time - a.time);
        let mix = |x: f64, y: f64| x + w * (y - x);
        Some(Measures {
            time: t,
            depth_simple: mix(a.depth_simple, b.depth_simple),
            diameter_simple: mix(a.diameter_simple, b.diameter_simple),
            depth: mix(a.depth, b.depth),
            diameter: mix(a.diameter, b.diameter),
            beta_boundary_flux: mix(a.beta_boundary_flux, b.beta_boundary_flux),
            beta_cth_v90: mix(a.beta_cth_v90, b.beta_cth_v90),
            beta_plane_crossing: mix(a.beta_plane_crossing, b.beta_plane_crossing),
        })
    }
}

/// The case a run directory holds, from the run name in its `summary.json` (`<case>-<N>cppr`
/// for built-in cases).
fn case_of_run(dir: &Path) -> Result<(String, Option<u32>), CommandError> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CommandError::Input(format!("{}: cannot read: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CommandError::Input(format!("{}: not a run summary: {e}", path.display())))?;
    let name = v["name"].as_str().unwrap_or("").to_string();
    let (case, cppr) = match name.rsplit_once('-') {
        Some((c, r)) if r.ends_with("cppr") => {
            (c.to_string(), r.trim_end_matches("cppr").parse().ok())
        }
        _ => (name.clone(), None),
    };
    Ok((case, cppr))
}

/// Whether `v` lies in `band`, as a word for the tables.
fn verdict(v: f64, band: Option<(f64, f64)>) -> &'static str {
    match band {
        Some((lo, hi)) if v >= lo && v <= hi => "inside",
        Some(_) => "OUTSIDE",
        None => "-",
    }
}

/// `didymos compare RUN_DIR`: the run's crater and β at the paper's times beside the
/// published rows and the acceptance band (the inter-code range widened by 5 % each side).
pub fn compare(dir: &Path) -> Result<String, CommandError> {
    let (case, cppr) = case_of_run(dir)?;
    let h = History::read(dir)?;
    let mut s = String::new();
    let res = cppr.map_or("deck".to_string(), |c| format!("{c} cppr"));
    let _ = writeln!(
        s,
        "run {} ({case}, {res}), to {:.1} µs",
        dir.display(),
        h.end * 1e6
    );
    match case.as_str() {
        "case1a" => {}
        "case1b" => {
            let _ = writeln!(
                s,
                "Case 1b beside the Case 1a rows: the paper finds little difference in depth, \
                 diameter and β due to the EOS (CTH, non-porous basalt)."
            );
        }
        "case1a-prime" => {
            let _ = writeln!(
                s,
                "Case 1a′: the paper gives no table; it reports crater size agreeing between \
                 codes within 5 % and β within 17 %, β(t) rising to a maximum and then falling \
                 as strength stops the crater. The Case 1a rows are shown for scale."
            );
        }
        other => {
            let _ = writeln!(
                s,
                "`{other}` is not a benchmark case run by name; the Case 1a rows are shown."
            );
        }
    }
    for &t in &COMPARISON_TIMES {
        let _ = writeln!(s, "\nt = {:.0} µs", t * 1e6);
        let _ = writeln!(
            s,
            "  {:<22} {:<10} {:>10} {:>13} {:>8}",
            "code", "resolution", "depth cm", "diameter cm", "β"
        );
        let cm = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{:.2}", x * 100.0));
        for r in TABLE6.iter().filter(|r| (r.time - t).abs() < 1e-9) {
            let _ = writeln!(
                s,
                "  {:<22} {:<10} {:>10} {:>13} {:>8.2}",
                r.code,
                r.resolution,
                cm(r.depth),
                cm(r.diameter),
                r.beta
            );
        }
        let bd = published_band(t, |r| r.depth);
        let bw = published_band(t, |r| r.diameter);
        let bb = published_band(t, |r| Some(r.beta));
        let band = |b: Option<(f64, f64)>, scale: f64| {
            b.map_or("-".to_string(), |(l, h)| {
                format!("{:.2}-{:.2}", l * scale, h * scale)
            })
        };
        let _ = writeln!(
            s,
            "  {:<22} {:<10} {:>10} {:>13} {:>8}",
            "range ± 5 %",
            "",
            band(bd, 100.0),
            band(bw, 100.0),
            band(bb, 1.0)
        );
        match h.at(t) {
            None => {
                let _ = writeln!(s, "  (the run ends before {:.0} µs)", t * 1e6);
            }
            Some(m) => {
                let _ = writeln!(
                    s,
                    "  {:<22} {:<10} {:>10.2} {:>13.2} {:>8.2}   depth {}, diameter {}, β {}",
                    "didymos, robust, flux",
                    res,
                    m.depth * 100.0,
                    m.diameter * 100.0,
                    m.beta_boundary_flux,
                    verdict(m.depth, bd),
                    verdict(m.diameter, bw),
                    verdict(m.beta_boundary_flux, bb)
                );
                let _ = writeln!(
                    s,
                    "  {:<22} {:<10} {:>10.2} {:>13.2} {:>8.2}   β {}; simple finder, β by CTH's lost mass × v90",
                    "didymos, simple, CTH",
                    res,
                    m.depth_simple * 100.0,
                    m.diameter_simple * 100.0,
                    m.beta_cth_v90,
                    verdict(m.beta_cth_v90, bb)
                );
                let _ = writeln!(
                    s,
                    "  {:<22} {:<10} {:>10} {:>13} {:>8.2}   β {}; β by the plane one radius up, iSALE's",
                    "didymos, plane",
                    res,
                    "",
                    "",
                    m.beta_plane_crossing,
                    verdict(m.beta_plane_crossing, bb)
                );
            }
        }
    }
    Ok(s)
}

/// One quantity of a convergence table.
struct Quantity {
    name: &'static str,
    unit: &'static str,
    scale: f64,
    get: fn(&Measures) -> f64,
    published: fn(&Published) -> Option<f64>,
}

const QUANTITIES: [Quantity; 5] = [
    Quantity {
        name: "depth (robust)",
        unit: "cm",
        scale: 100.0,
        get: |m| m.depth,
        published: |r| r.depth,
    },
    Quantity {
        name: "diameter (robust)",
        unit: "cm",
        scale: 100.0,
        get: |m| m.diameter,
        published: |r| r.diameter,
    },
    Quantity {
        name: "β boundary flux",
        unit: "-",
        scale: 1.0,
        get: |m| m.beta_boundary_flux,
        published: |r| Some(r.beta),
    },
    Quantity {
        name: "β CTH v90",
        unit: "-",
        scale: 1.0,
        get: |m| m.beta_cth_v90,
        published: |r| Some(r.beta),
    },
    Quantity {
        name: "β plane crossing",
        unit: "-",
        scale: 1.0,
        get: |m| m.beta_plane_crossing,
        published: |r| Some(r.beta),
    },
];

/// Observed order and Richardson extrapolation from the three finest of values on grids
/// refined by 2 each: `(p, f_∞)`, `None` when the differences are not of one sign (no
/// asymptotic range) or vanish. `f` is coarsest first.
pub fn richardson(f: &[f64]) -> Option<(f64, f64)> {
    if f.len() < 3 {
        return None;
    }
    let (c, m, fi) = (f[f.len() - 3], f[f.len() - 2], f[f.len() - 1]);
    let (d1, d2) = (m - c, fi - m);
    if d1 == 0.0 || d2 == 0.0 || d1.signum() != d2.signum() {
        return None;
    }
    let p = (d1 / d2).log2();
    if !p.is_finite() || p <= 0.0 {
        return None;
    }
    Some((p, fi + d2 / (p.exp2() - 1.0)))
}

/// What a convergence study wrote.
#[derive(Debug)]
pub struct ConvergeReport {
    /// The Markdown table, as written to `convergence.md`.
    pub markdown: String,
    /// Directory of the study.
    pub dir: PathBuf,
}

/// `didymos converge CASE --cppr 5,10,20`: runs the case at each resolution (`jobs` at a time,
/// the cores shared between them; results do not depend on the thread count), tabulates the
/// measures at `times` (s; the paper's [`COMPARISON_TIMES`] by default on the command line),
/// then writes
/// `convergence.csv`, `convergence.md` and `convergence.png` into `out` (default
/// `out/<case>-convergence`). Each run keeps its own directory `<out>/<case>-<N>cppr`.
pub fn converge(
    case: &CaseInfo,
    cpprs: &[u32],
    set: &[String],
    times: &[f64],
    out: Option<&Path>,
    jobs: usize,
) -> Result<ConvergeReport, CommandError> {
    if cpprs.is_empty() {
        return Err(CommandError::Input(
            "--cppr: give at least one resolution".into(),
        ));
    }
    let mut sorted = cpprs.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let dir = out.map_or_else(
        || PathBuf::from(format!("out/{}-convergence", case.name)),
        Path::to_path_buf,
    );
    // Every deck first: a bad resolution or override stops the study before anything runs.
    let decks: Vec<(u32, Deck)> = sorted
        .iter()
        .map(|&c| case_deck(case, Some(c), set).map(|d| (c, d)))
        .collect::<Result<_, _>>()?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = jobs.clamp(1, decks.len());
    let per_job = (threads / jobs).max(1);
    let run_dirs: Vec<PathBuf> = decks
        .iter()
        .map(|(c, _)| dir.join(format!("{}-{c}cppr", case.name)))
        .collect();
    // A run directory that already holds the finished run of the same deck (a study resumed,
    // or extended by a resolution) is kept, not run again.
    let done: Vec<bool> = decks
        .iter()
        .zip(&run_dirs)
        .map(|((_, d), dir)| finished_run_of(d, dir))
        .collect();
    // Popped from the back: finest first, so the longest run starts at once.
    let next = std::sync::Mutex::new(
        (0..decks.len())
            .filter(|&k| !done[k])
            .collect::<Vec<usize>>(),
    );
    let results: std::sync::Mutex<Vec<Option<Result<(), CommandError>>>> =
        std::sync::Mutex::new((0..decks.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while let Some(k) = next.lock().ok().and_then(|mut q| q.pop()) {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(per_job).build();
                    let r = match pool {
                        Ok(pool) => pool
                            .install(|| crate::run::run_deck(&decks[k].1, Some(&run_dirs[k])))
                            .map(|_| ()),
                        Err(e) => Err(CommandError::Failed(format!("thread pool: {e}"))),
                    };
                    if let Ok(mut res) = results.lock() {
                        res[k] = Some(r);
                    }
                }
            });
        }
    });
    let results = results
        .into_inner()
        .map_err(|_| CommandError::Failed("a convergence run panicked".into()))?;
    for (k, r) in results.into_iter().enumerate() {
        match r {
            _ if done[k] => {}
            Some(Ok(())) => {}
            Some(Err(e)) => {
                return Err(CommandError::Failed(format!(
                    "convergence run at {} cppr: {e}",
                    decks[k].0
                )))
            }
            None => {
                return Err(CommandError::Failed(format!(
                    "convergence run at {} cppr did not finish",
                    decks[k].0
                )))
            }
        }
    }
    let histories: Vec<History> = run_dirs
        .iter()
        .map(|d| History::read(d))
        .collect::<Result<_, _>>()?;
    let (csv, md) = tables(case, &sorted, &histories, times);
    std::fs::create_dir_all(&dir)
        .map_err(|e| CommandError::Failed(format!("{}: {e}", dir.display())))?;
    didymos_io::atomic::write_bytes(&dir.join("convergence.csv"), csv.as_bytes())?;
    didymos_io::atomic::write_bytes(&dir.join("convergence.md"), md.as_bytes())?;
    plot(case, &sorted, &histories, &dir.join("convergence.png"))?;
    Ok(ConvergeReport { markdown: md, dir })
}

/// Whether `dir` holds a finished run (its summary written at the end) of `deck`: the resolved
/// decks agree but for the output directory, and the run reached the deck's end time.
fn finished_run_of(deck: &Deck, dir: &Path) -> bool {
    let strip = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with("directory = "))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let Ok(written) = std::fs::read_to_string(dir.join("deck.resolved.toml")) else {
        return false;
    };
    let Ok(summary) = std::fs::read_to_string(dir.join("summary.json")) else {
        return false;
    };
    let reached = serde_json::from_str::<serde_json::Value>(&summary)
        .ok()
        .and_then(|v| v["time"].as_f64())
        .zip(deck.run.end_time)
        .is_some_and(|(t, end)| t >= end * (1.0 - 1e-12));
    reached && strip(&written) == strip(&deck.resolved_toml())
}

/// The convergence tables (CSV, Markdown) of runs at `cpprs` (ascending), at `times` (s).
pub fn tables(
    case: &CaseInfo,
    cpprs: &[u32],
    histories: &[History],
    times: &[f64],
) -> (String, String) {
    let mut csv = String::from("time[s],quantity,unit");
    for c in cpprs {
        let _ = write!(csv, ",cppr_{c}");
    }
    csv.push_str(",observed_order[-],richardson\n");
    let mut md = format!(
        "# Convergence of {} ({})\n\nValues at the comparison times by resolution \
         (cells per projectile radius at the finest level); observed order and Richardson \
         extrapolation from the three finest (refinement ratio 2), where the differences are \
         of one sign. Published Case 1a range: Stickle et al. (2020) Table 6.\n",
        case.name, case.summary
    );
    for &t in times {
        let at: Vec<Option<Measures>> = histories.iter().map(|h| h.at(t)).collect();
        if at.iter().all(Option::is_none) {
            continue;
        }
        let _ = write!(md, "\n## t = {} µs\n\n| quantity |", t * 1e6);
        for c in cpprs {
            let _ = write!(md, " {c} cppr |");
        }
        md.push_str(" order | extrapolated | published range |\n|---|");
        for _ in cpprs {
            md.push_str("---|");
        }
        md.push_str("---|---|---|\n");
        for q in &QUANTITIES {
            let vals: Vec<Option<f64>> = at
                .iter()
                .map(|m| m.map(|m| (q.get)(&m) * q.scale))
                .collect();
            let _ = write!(csv, "{t:e},{},{}", q.name, q.unit);
            let _ = write!(md, "| {} [{}] |", q.name, q.unit);
            for v in &vals {
                match v {
                    Some(v) => {
                        let _ = write!(csv, ",{v:.6e}");
                        let _ = write!(md, " {v:.3} |");
                    }
                    None => {
                        csv.push(',');
                        md.push_str(" - |");
                    }
                }
            }
            let known: Option<Vec<f64>> = vals.iter().copied().collect();
            let rich = known.as_deref().and_then(richardson);
            match rich {
                Some((p, f)) => {
                    let _ = writeln!(csv, ",{p:.4},{f:.6e}");
                    let _ = write!(md, " {p:.2} | {f:.3} |");
                }
                None => {
                    csv.push_str(",,\n");
                    md.push_str(" - | - |");
                }
            }
            let band = published_band(t, q.published).map_or("-".to_string(), |(l, h)| {
                format!("{:.2}-{:.2}", l * q.scale, h * q.scale)
            });
            let _ = writeln!(md, " {band} |");
        }
    }
    (csv, md)
}

/// Overlays depth, diameter and the boundary-flux β against time for every resolution, with
/// the published Case 1a values as markers.
fn plot(
    case: &CaseInfo,
    cpprs: &[u32],
    histories: &[History],
    path: &Path,
) -> Result<(), CommandError> {
    let curves = |f: fn(&Measures) -> f64, scale: f64| -> Vec<Series> {
        cpprs
            .iter()
            .zip(histories)
            .map(|(c, h)| Series {
                label: format!("{c} cppr"),
                points: h
                    .rows
                    .iter()
                    .map(|m| (m.time * 1e6, f(m) * scale))
                    .collect(),
                markers: false,
            })
            .collect()
    };
    // Published points up to the runs' end only, so that a short study keeps its time axis.
    let end = histories.iter().map(|h| h.end).fold(0.0f64, f64::max);
    let published = |q: fn(&Published) -> Option<f64>, scale: f64| Series {
        label: "Stickle et al. 2020 (Case 1a)".into(),
        points: TABLE6
            .iter()
            .filter(|r| r.time <= end * (1.0 + 1e-9))
            .filter_map(|r| q(r).map(|v| (r.time * 1e6, v * scale)))
            .collect(),
        markers: true,
    };
    let mut depth = curves(|m| m.depth, 100.0);
    depth.push(published(|r| r.depth, 100.0));
    let mut diameter = curves(|m| m.diameter, 100.0);
    diameter.push(published(|r| r.diameter, 100.0));
    let mut beta = curves(|m| m.beta_boundary_flux, 1.0);
    beta.push(published(|r| Some(r.beta), 1.0));
    let panels = [
        Panel {
            title: "crater depth (robust)".into(),
            x_label: "time [µs]".into(),
            y_label: "depth [cm]".into(),
            series: depth,
        },
        Panel {
            title: "crater diameter (robust)".into(),
            x_label: "time [µs]".into(),
            y_label: "diameter [cm]".into(),
            series: diameter,
        },
        Panel {
            title: "β (boundary flux)".into(),
            x_label: "time [µs]".into(),
            y_label: "β [-]".into(),
            series: beta,
        },
    ];
    write_panels(path, &format!("{}: convergence", case.name), &panels, 3)?;
    Ok(())
}

//! Hydro throughput: cell updates per second per core of `Level::advance` on a 2-D r–z block
//! layout (256 × 256 cells in 32 × 32 blocks, reflecting axis, outflow elsewhere), with the
//! per-material history slots of a real run (`state::extra_fields`: four deviatoric stress
//! components, plastic strain, damage, distension per material).
//!
//! Cases:
//! - `1-mat`: Al-6061 Mie–Grüneisen everywhere, with a compressed blob (≈ 4 GPa) and a smooth
//!   velocity field, so every face has a non-trivial Riemann problem and every remap moves mass;
//! - `3-mat`: an Al-6061 sphere (radius 40 cells) at −5 km/s touching an Al-6061 half-space,
//!   both inside the `background-gas` fill. Projectile and target are separate materials, so
//!   the contact is a material interface, as in the impact decks. Sharp interfaces: about 1 %
//!   of the cells are mixed;
//! - `3-mat-band`: the same impact with each interface painted as a fraction ramp 18 cells wide,
//!   so that about 10 % of the cells are mixed (closures and PLIC at the share a refined
//!   interface region has).
//!
//! For each case and for 1 and 2 threads (a rayon pool each): the same initial state, `WARMUP`
//! cycles untimed (the first steps are shortened by the start fraction and the growth cap), then
//! `REPS` repetitions of `CYCLES` cycles. Reported per row:
//! - `Mcell/s/core`: cells × cycles / wall / threads, median and range of the repetitions;
//! - `Mcell/CPU-s`: cells × cycles / CPU time of this process (all its threads; rayon's idle
//!   spinning included), which stays meaningful when other processes share the machine;
//! - `others`: CPUs kept busy by other processes during the timed window (from `/proc/stat`);
//!   wall-clock rates are only comparable between runs when this is near 0;
//! - the fraction of mixed cells (two or more materials with volume) at the start and the end of
//!   the timed window, and the bytes of the block state vectors per interior cell (ghost layers
//!   included in the numerator).
//!
//! A solver error ends a case's repetitions: the completed ones are reported and the error is
//! printed below the table. Nothing is asserted: timings are not tests.
//!
//! Run: `cargo bench -p didymos-benches --bench hydro`.

use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_benches::{
    library_model, machine_busy_seconds, process_cpu_seconds, rate_of, time_repeats, Rate,
};
use didymos_physics::hydro::{
    Boundaries, Boundary, HydroConfig, Level, MaterialModel, SweepParams,
};
use didymos_physics::shapes::Shape;
use didymos_physics::state;

/// Cells per axis.
const N: i64 = 256;
/// Cells per block per axis.
const BLOCK: i64 = 32;
/// Untimed cycles before the repetitions.
const WARMUP: usize = 10;
/// Cycles per timed repetition.
const CYCLES: usize = 10;
/// Timed repetitions per case and thread count.
const REPS: usize = 5;
/// Thread counts measured.
const THREADS: [usize; 2] = [1, 2];

/// Shock slope dU_s/du_p of Al-6061 (Stickle et al. 2020 Table 2) for the Riemann solver.
const AL_SLOPE: f64 = 1.37;
/// Shock slope of a monatomic gas in the strong-shock limit, (γ + 1)/2 with γ = 5/3.
const GAS_SLOPE: f64 = 4.0 / 3.0;

/// An empty r–z level of N × N cells of size `dx` (m) with the run's history slots.
fn rz_level(dx: f64, mats: Vec<MaterialModel>) -> Result<Level<2>, String> {
    let side = N as f64 * dx;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [side, side],
        IntVect::new([N, N]),
    )
    .map_err(|e| format!("geometry: {e}"))?;
    let boundaries = Boundaries {
        lo: [Boundary::Reflecting, Boundary::Outflow],
        hi: [Boundary::Outflow, Boundary::Outflow],
    };
    let nx = state::extra_fields(2, true).len();
    let mut lvl = Level::new(
        geom,
        [BLOCK, BLOCK],
        mats,
        boundaries,
        // As a run configures it: the fill's speed cap at the fastest initial speed.
        HydroConfig {
            sweep: SweepParams {
                fill_speed_cap: 5000.0,
                ..SweepParams::default()
            },
            ..HydroConfig::default()
        },
        nx,
    )?;
    // Dense materials: distension 1 in every material's slot, as a run initialises it.
    let di = state::distension_index(2, true);
    let nm = lvl.nmat();
    for b in &mut lvl.blocks {
        let n = b.ncell();
        for m in 0..nm {
            b.extra[(m * nx + di) * n..(m * nx + di + 1) * n].fill(1.0);
        }
    }
    Ok(lvl)
}

/// Single material: Al at ρ0 with a 5 % compressed Gaussian blob on the axis (≈ 4 GPa) and a
/// 100 m/s sinusoidal velocity field.
fn single_material() -> Result<Level<2>, String> {
    let dx = 1.0e-4;
    let mut lvl = rz_level(dx, vec![library_model("al6061-mg", AL_SLOPE, false)?])?;
    let rho0 = lvl.materials[0].eos.reference_density();
    let e0 = lvl.materials[0].eos.reference_energy();
    let side = N as f64 * dx;
    let (zc, w) = (0.5 * side, 0.125 * side);
    let k = 2.0 * std::f64::consts::PI / side;
    let geom = lvl.geom;
    for b in &mut lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let [r, z] = geom.cell_center(0, c);
            let v = geom.cell_volume(0, c);
            let blob = (-((r * r + (z - zc) * (z - zc)) / (w * w))).exp();
            let mass = rho0 * (1.0 + 0.05 * blob) * v;
            b.vol[i] = v;
            b.mass[i] = mass;
            b.ie[i] = mass * e0;
            b.mom[i] = mass * 100.0 * (k * r).sin() * (k * z).cos();
            b.mom[n + i] = mass * 100.0 * (k * z).sin();
        }
    }
    Ok(lvl)
}

/// Projectile radius, m (Stickle et al. 2020); 40 cells.
const RADIUS: f64 = 3.175e-3;

/// Three materials: projectile sphere (material 0) of radius 40 cells at −5 km/s touching the
/// target half-space (material 1), in the background gas (material 2). With `band` = 0 the
/// interfaces are sharp (exact cell fractions; the target surface, at 40 % of the height, cuts
/// cell row 102). With `band` > 0 each interface is painted as a linear ramp of the volume
/// fraction over `band` cells of signed distance, so that about 10 % of the cells are mixed:
/// on this mesh two sharp interfaces cut only about 1 % of the cells, while the refined blocks
/// of an AMR run sit on the interfaces and hold a larger share of mixed cells.
fn impact(band: f64) -> Result<Level<2>, String> {
    let dx = RADIUS / 40.0;
    let mats = vec![
        library_model("al6061-mg", AL_SLOPE, false)?,
        library_model("al6061-mg", AL_SLOPE, false)?,
        library_model("background-gas", GAS_SLOPE, true)?,
    ];
    let mut lvl = rz_level(dx, mats)?;
    let (rho_al, e_al) = (
        lvl.materials[0].eos.reference_density(),
        lvl.materials[0].eos.reference_energy(),
    );
    let (rho_gas, e_gas) = (
        lvl.materials[2].eos.reference_density(),
        lvl.materials[2].eos.reference_energy(),
    );
    let z_surface = 0.4 * N as f64 * dx;
    let z_centre = z_surface + RADIUS;
    lvl.paint(2, rho_gas, e_gas, [0.0; 3], &|_, _| 1.0);
    if band > 0.0 {
        // Fraction from the signed distance d (m, positive outside) at the cell centre.
        let ramp = move |d: f64| (0.5 - d / (band * dx)).clamp(0.0, 1.0);
        let centre = |lo: [f64; 3], hi: [f64; 3]| [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        lvl.paint(1, rho_al, e_al, [0.0; 3], &|lo, hi| {
            ramp(centre(lo, hi)[1] - z_surface)
        });
        lvl.paint(0, rho_al, e_al, [0.0, -5000.0, 0.0], &|lo, hi| {
            let [r, z] = centre(lo, hi);
            ramp((r * r + (z - z_centre) * (z - z_centre)).sqrt() - RADIUS)
        });
    } else {
        let target = Shape::HalfSpace {
            point: [0.0, z_surface, 0.0],
            normal: [0.0, 1.0, 0.0],
        };
        let projectile = Shape::Sphere {
            centre: [0.0, z_centre, 0.0],
            radius: RADIUS,
        };
        let frac = |s: Shape| {
            move |lo: [f64; 3], hi: [f64; 3]| s.cell_fraction(lo, hi, 2, true, 8).unwrap_or(0.0)
        };
        lvl.paint(1, rho_al, e_al, [0.0; 3], &frac(target));
        lvl.paint(0, rho_al, e_al, [0.0, -5000.0, 0.0], &frac(projectile));
    }
    Ok(lvl)
}

/// The impact with sharp interfaces.
fn impact_sharp() -> Result<Level<2>, String> {
    impact(0.0)
}

/// The impact with interfaces spread over 18 cells (about 10 % mixed cells).
fn impact_banded() -> Result<Level<2>, String> {
    impact(18.0)
}

/// Fraction of interior cells holding two or more materials with positive volume.
fn mixed_fraction(lvl: &Level<2>) -> f64 {
    let nm = lvl.nmat();
    let (mut mixed, mut total) = (0u64, 0u64);
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let present = (0..nm).filter(|&m| b.vol[m * n + i] > 0.0).count();
            mixed += u64::from(present > 1);
            total += 1;
        }
    }
    mixed as f64 / total.max(1) as f64
}

/// Bytes of the block state vectors per interior cell.
fn bytes_per_cell(lvl: &Level<2>) -> f64 {
    let (mut bytes, mut cells) = (0usize, 0u64);
    for b in &lvl.blocks {
        let doubles = b.mom.len() + b.vol.len() + b.mass.len() + b.ie.len() + b.extra.len();
        bytes += doubles * std::mem::size_of::<f64>();
        cells += b.interior.num_cells();
    }
    bytes as f64 / cells.max(1) as f64
}

struct Row {
    case: &'static str,
    threads: usize,
    rate: Rate,
    /// Cell updates per CPU-second of this process (all its threads).
    per_cpu_s: Option<f64>,
    /// CPUs kept busy by other processes during the timed window (machine busy − own CPU).
    others: Option<f64>,
    /// Repetitions completed (fewer than `REPS` if the solver failed).
    reps: usize,
    /// The solver error that stopped the repetitions, if any.
    failure: Option<String>,
    mixed: (f64, f64),
    bytes: f64,
    cycles: u64,
    sim_time: f64,
}

fn run(
    case: &'static str,
    build: fn() -> Result<Level<2>, String>,
    threads: usize,
) -> Result<Row, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("thread pool: {e}"))?;
    pool.install(|| {
        let mut lvl = build()?;
        lvl.fill_ghosts();
        let cells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
        let mut failure: Option<String> = None;
        let cycles = |lvl: &mut Level<2>, k: usize, failure: &mut Option<String>| {
            for _ in 0..k {
                if failure.is_some() {
                    return;
                }
                if let Err(e) = lvl.advance(f64::INFINITY) {
                    *failure = Some(e.to_string());
                }
            }
        };
        cycles(&mut lvl, WARMUP, &mut failure);
        if let Some(e) = failure {
            return Err(format!("during warm-up: {e}"));
        }
        let mixed0 = mixed_fraction(&lvl);
        // Repetitions one at a time, each with its own CPU and machine-load window, so that a
        // solver failure keeps the repetitions completed before it.
        let (mut secs, mut cpu, mut busy) = (Vec::new(), Some(0.0), Some(0.0));
        for _ in 0..REPS {
            let (cpu0, busy0) = (process_cpu_seconds(), machine_busy_seconds());
            let t = time_repeats(1, || cycles(&mut lvl, CYCLES, &mut failure));
            let (cpu1, busy1) = (process_cpu_seconds(), machine_busy_seconds());
            if failure.is_some() {
                break;
            }
            secs.extend(t);
            let add = |acc: Option<f64>, a: Option<f64>, b: Option<f64>| {
                acc.zip(a.zip(b)).map(|(s, (a, b))| s + (b - a))
            };
            cpu = add(cpu, cpu0, cpu1);
            busy = add(busy, busy0, busy1);
        }
        if secs.is_empty() {
            return Err(failure.unwrap_or_default());
        }
        let items = (cells * CYCLES as u64) as f64 / threads as f64;
        let wall: f64 = secs.iter().sum();
        let updates = (cells * (CYCLES * secs.len()) as u64) as f64;
        Ok(Row {
            per_cpu_s: cpu.map(|c| updates / c.max(1e-9)),
            others: cpu.zip(busy).map(|(c, b)| ((b - c) / wall).max(0.0)),
            reps: secs.len(),
            failure,
            case,
            threads,
            rate: rate_of(items, &secs),
            mixed: (mixed0, mixed_fraction(&lvl)),
            bytes: bytes_per_cell(&lvl),
            cycles: lvl.cycle,
            sim_time: lvl.time,
        })
    })
}

fn main() {
    type Build = fn() -> Result<Level<2>, String>;
    let cases: [(&'static str, Build); 3] = [
        ("1-mat", single_material),
        ("3-mat", impact_sharp),
        ("3-mat-band", impact_banded),
    ];
    println!(
        "r–z {N}×{N} cells, {BLOCK}×{BLOCK} blocks; {WARMUP} warm-up cycles, then {REPS} × {CYCLES} timed"
    );
    println!(
        "{:<10} {:>3} {:>12} {:>15} {:>12} {:>7} {:>16} {:>6} {:>6} {:>8}",
        "case",
        "thr",
        "Mcell/s/core",
        "range",
        "Mcell/CPU-s",
        "others",
        "mixed start→end",
        "B/cell",
        "cycles",
        "t (µs)"
    );
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (case, build) in cases {
        for threads in THREADS {
            match run(case, build, threads) {
                Ok(r) => {
                    let opt = |v: Option<f64>, scale: f64| {
                        v.map_or("n/a".to_string(), |x| format!("{:.2}", x * scale))
                    };
                    println!(
                        "{:<10} {:>3} {:>12.3} {:>6.3} – {:<6.3} {:>12} {:>7} {:>6.2}% → {:>5.2}% {:>6.0} {:>6} {:>8.3}",
                        r.case,
                        r.threads,
                        r.rate.median_per_s * 1e-6,
                        r.rate.min_per_s * 1e-6,
                        r.rate.max_per_s * 1e-6,
                        opt(r.per_cpu_s, 1e-6),
                        opt(r.others, 1.0),
                        100.0 * r.mixed.0,
                        100.0 * r.mixed.1,
                        r.bytes,
                        r.cycles,
                        r.sim_time * 1e6
                    );
                    if let Some(e) = &r.failure {
                        failures.push(format!(
                            "{case} ({threads} thread(s)): stopped after {} of {REPS} repetitions: {e}",
                            r.reps
                        ));
                    }
                    rows.push(r);
                }
                Err(e) => println!("{case:<10} {threads:>3} failed: {e}"),
            }
        }
    }
    for f in &failures {
        println!("{f}");
    }
    // Parallel efficiency: per-core rate with 2 threads over the 1-thread rate.
    for (case, _) in cases {
        let per = |t: usize| {
            rows.iter()
                .find(|r| r.case == case && r.threads == t)
                .map(|r| r.rate.median_per_s)
        };
        if let (Some(one), Some(two)) = (per(1), per(2)) {
            println!(
                "{case}: 2-thread speed-up {:.2}× (per-core efficiency {:.0} %)",
                2.0 * two / one,
                100.0 * two / one
            );
        }
    }
}

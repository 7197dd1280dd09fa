//! AMR overhead: the share of the wall time of an adaptive r–z impact that goes to ghost
//! filling, the coarse–fine flux correction and regridding, against the sweeps themselves.
//!
//! The case: an Al-6061 sphere (radius 3.175 mm) at −5 km/s touching an Al-6061 half-space in
//! the background gas, on a base mesh of 128 × 128 cells (5 cells per projectile radius) in
//! blocks of 32² with two levels above it (20 cells per radius on the finest), refined on the
//! projectile, the interfaces and the Löhner estimator on density, regridded every 4 cycles
//! (the defaults of `[amr]`). The initial refinement is done untimed, then `WARMUP` cycles,
//! then `CYCLES` timed cycles (with their regrids) on 1 and 2 threads.
//!
//! Reported per thread count: cells per level, wall time per cycle, and the shares of the
//! cycles' wall time spent in each phase (`Level::phase_seconds`; the regrid column is the
//! adapt calls — tagging, tree regrid and transfer — less their ghost fill). The AMR overhead is
//! ghost filling + flux correction + regrid; the bar is 15 %. Nothing is asserted: timings are not
//! tests.
//!
//! Run: `cargo bench -p didymos-benches --bench amr`.

use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_benches::library_model;
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, Level, PhaseTimes, SweepParams,
};
use didymos_physics::shapes::Shape;
use std::time::Instant;

/// Base cells per axis.
const N: i64 = 128;
/// Cells per block per axis.
const BLOCK: i64 = 32;
/// Untimed cycles after the initial refinement.
const WARMUP: u64 = 20;
/// Timed cycles.
const CYCLES: u64 = 80;
/// Projectile radius, m (Stickle et al. 2020).
const RADIUS: f64 = 3.175e-3;
/// Shock slope dU_s/du_p of Al-6061 (Stickle et al. 2020 Table 2).
const AL_SLOPE: f64 = 1.37;
/// Shock slope of a monatomic gas in the strong-shock limit, (γ + 1)/2 with γ = 5/3.
const GAS_SLOPE: f64 = 4.0 / 3.0;

fn paint(lvl: &mut Level<2>, z_surface: f64) {
    let (rho_al, e_al) = (
        lvl.materials[0].eos.reference_density(),
        lvl.materials[0].eos.reference_energy(),
    );
    let (rho_gas, e_gas) = (
        lvl.materials[2].eos.reference_density(),
        lvl.materials[2].eos.reference_energy(),
    );
    let target = Shape::HalfSpace {
        point: [0.0, z_surface, 0.0],
        normal: [0.0, 1.0, 0.0],
    };
    let projectile = Shape::Sphere {
        centre: [0.0, z_surface + RADIUS, 0.0],
        radius: RADIUS,
    };
    let frac = |s: Shape| {
        move |lo: [f64; 3], hi: [f64; 3]| s.cell_fraction(lo, hi, 2, true, 8).unwrap_or(0.0)
    };
    lvl.paint(2, rho_gas, e_gas, [0.0; 3], &|_, _| 1.0);
    lvl.paint(1, rho_al, e_al, [0.0; 3], &frac(target));
    lvl.paint(0, rho_al, e_al, [0.0, -5000.0, 0.0], &frac(projectile));
}

struct Row {
    threads: usize,
    cells: Vec<u64>,
    wall: f64,
    phases: PhaseTimes,
}

fn run(threads: usize) -> Result<Row, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("thread pool: {e}"))?;
    pool.install(|| {
        let dx = RADIUS / 5.0;
        let side = N as f64 * dx;
        let geom = Geometry::<2>::from_bounds(
            CoordSys::Axisymmetric,
            [0.0, 0.0],
            [side, side],
            IntVect::new([N, N]),
        )
        .map_err(|e| format!("geometry: {e}"))?;
        let mats = vec![
            library_model("al6061-mg", AL_SLOPE, false)?,
            library_model("al6061-mg", AL_SLOPE, false)?,
            library_model("background-gas", GAS_SLOPE, true)?,
        ];
        let mut lvl = Level::new(
            geom,
            [BLOCK, BLOCK],
            mats,
            Boundaries {
                lo: [Boundary::Reflecting, Boundary::Outflow],
                hi: [Boundary::Outflow, Boundary::Outflow],
            },
            HydroConfig {
                sweep: SweepParams {
                    fill_speed_cap: 5000.0,
                    ..SweepParams::default()
                },
                ..HydroConfig::default()
            },
            // As a run configures a strengthless impact: no advected history fields.
            0,
        )?;
        let z_surface = 0.75 * side;
        paint(&mut lvl, z_surface);
        lvl.fill_ghosts();
        let cfg = AmrConfig {
            max_level: 2,
            refine_materials: vec![0],
            ..AmrConfig::default()
        };
        let every = cfg.regrid_interval;
        let mut ad = Adaptor::new(&mut lvl, cfg)?;
        for _ in 0..2 {
            if !ad.adapt(&mut lvl)? {
                break;
            }
            paint(&mut lvl, z_surface);
            lvl.fill_ghosts();
        }
        // Wall time of the adapt calls (tagging, tree regrid, transfer) less their ghost fill,
        // which `phase_seconds.ghost_fill` counts.
        let mut adapt_secs = 0.0;
        let cycle =
            |lvl: &mut Level<2>, ad: &mut Adaptor<2>, acc: &mut f64| -> Result<(), String> {
                lvl.advance(f64::INFINITY).map_err(|e| e.to_string())?;
                if lvl.cycle % every == 0 {
                    let (t0, fill0) = (Instant::now(), lvl.phase_seconds.ghost_fill);
                    ad.adapt(lvl)?;
                    *acc += t0.elapsed().as_secs_f64() - (lvl.phase_seconds.ghost_fill - fill0);
                }
                Ok(())
            };
        for _ in 0..WARMUP {
            cycle(&mut lvl, &mut ad, &mut adapt_secs)?;
        }
        adapt_secs = 0.0;
        let p0 = lvl.phase_seconds;
        let t0 = Instant::now();
        for _ in 0..CYCLES {
            cycle(&mut lvl, &mut ad, &mut adapt_secs)?;
        }
        let wall = t0.elapsed().as_secs_f64();
        let p1 = lvl.phase_seconds;
        Ok(Row {
            threads,
            cells: ad.cells_per_level(),
            wall,
            phases: PhaseTimes {
                ghost_fill: p1.ghost_fill - p0.ghost_fill,
                sweeps: p1.sweeps - p0.sweeps,
                flux_correction: p1.flux_correction - p0.flux_correction,
                regrid: adapt_secs,
            },
        })
    })
}

fn main() {
    println!(
        "AMR overhead, r–z impact, base {N}² in {BLOCK}² blocks + 2 levels, {CYCLES} timed cycles"
    );
    println!(
        "| threads | cells per level (end) | ms/cycle | sweeps | ghost fill | flux correction | regrid | AMR overhead |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for threads in [1, 2] {
        match run(threads) {
            Ok(r) => {
                let share = |x: f64| 100.0 * x / r.wall;
                let p = r.phases;
                println!(
                    "| {} | {:?} | {:.1} | {:.1} % | {:.1} % | {:.1} % | {:.1} % | {:.1} % |",
                    r.threads,
                    r.cells,
                    1e3 * r.wall / CYCLES as f64,
                    share(p.sweeps),
                    share(p.ghost_fill),
                    share(p.flux_correction),
                    share(p.regrid),
                    share(p.ghost_fill + p.flux_correction + p.regrid)
                );
            }
            Err(e) => println!("| {threads} | failed: {e} | | | | | | |"),
        }
    }
}

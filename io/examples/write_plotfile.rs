//! Writes the plotfile of a short impact, for trying the plotfile with pyvista
//! (docs/examples/check_plotfile.py, docs/examples/plotfile_pyvista.py).
//!
//! The set-up is that of the benchmark's Case 1a′ at low resolution: an Al-6061 sphere of
//! 3.175 mm radius into an Al-6061 half-space at 5 km/s, both Mie–Grüneisen with von Mises
//! strength (275 MPa, Poisson ratio 0.33), in the 100 µbar background gas; axisymmetric r–z,
//! 2.5 cells per projectile radius on the base mesh and two refinement levels (10 on the
//! finest) following the projectile, the interfaces and the shock.
//!
//! ```text
//! cargo run -p didymos-io --release --example write_plotfile -- OUT.vtkhdf [END_TIME_US] [--compress]
//! ```
//! The end time defaults to 4 µs (about 15 s on two cores); `--compress` writes the datasets
//! with shuffle + deflate.

use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_io::plotfile::{write_plotfile, PlotMeta};
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, Level, MaterialModel,
};
use didymos_physics::materials;
use didymos_physics::shapes::Shape;
use didymos_physics::state;
use didymos_physics::strength::{StrengthSpec, VonMisesParams, YieldConvention};
use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

/// Projectile radius, m.
const RADIUS: f64 = 3.175e-3;
/// Impact speed, m/s.
const SPEED: f64 = 5000.0;

fn material(
    name: &str,
    library: &str,
    strength: bool,
    background: bool,
) -> Result<MaterialModel, Box<dyn Error>> {
    let entry = materials::lookup(library).ok_or(format!("no library material {library}"))?;
    let strength = if strength {
        let spec = StrengthSpec::VonMises(VonMisesParams {
            yield_stress: 275e6,
            poisson_ratio: Some(0.33),
            shear_modulus: None,
            yield_convention: YieldConvention::Equivalent,
            melt: None,
            tensile_strength: None,
        });
        Some(spec.build()?)
    } else {
        None
    };
    Ok(MaterialModel {
        name: name.into(),
        eos: entry.eos.build()?,
        shock_slope: entry.eos.shock_slope(),
        p_min: if background { 0.0 } else { f64::NEG_INFINITY },
        background,
        strength,
    })
}

/// Zeroes the state (distension 1 in every material's slot), then paints the gas, the target
/// half-space z ≤ 0 and the projectile touching it, each at its reference density and
/// temperature.
fn initialise(lvl: &mut Level<2>) -> Result<(), Box<dyn Error>> {
    let di = state::distension_index(2, true);
    let (nm, nx) = (lvl.nmat(), lvl.nextra);
    for b in &mut lvl.blocks {
        let n = b.ncell();
        for v in [&mut b.mom, &mut b.vol, &mut b.mass, &mut b.ie, &mut b.extra] {
            v.fill(0.0);
        }
        for m in 0..nm {
            b.extra[(m * nx + di) * n..(m * nx + di + 1) * n].fill(1.0);
        }
    }
    let shapes = [
        None,
        Some(Shape::HalfSpace {
            point: [0.0; 3],
            normal: [0.0, 1.0, 0.0],
        }),
        Some(Shape::Sphere {
            centre: [0.0, RADIUS, 0.0],
            radius: RADIUS,
        }),
    ];
    // Material indices: 0 projectile, 1 target, 2 gas; painted gas, target, projectile.
    for (m, shape, vz) in [
        (2, &shapes[0], 0.0),
        (1, &shapes[1], 0.0),
        (0, &shapes[2], -SPEED),
    ] {
        let eos = lvl.materials[m].eos.as_ref();
        let rho = eos.reference_density();
        let e = eos.energy_at_temperature(
            rho,
            eos.temperature(eos.reference_density(), eos.reference_energy()),
        );
        let frac = |lo: [f64; 3], hi: [f64; 3]| -> f64 {
            match shape {
                None => 1.0,
                Some(s) => s.cell_fraction(lo, hi, 2, true, 8).unwrap_or(0.0),
            }
        };
        lvl.paint(m, rho, e, [0.0, vz, 0.0], &frac);
    }
    // The first sweep reads the ghost cells: fill them from the painted interiors.
    lvl.fill_ghosts();
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let compress = args.iter().any(|a| a == "--compress");
    args.retain(|a| a != "--compress");
    let usage = "usage: write_plotfile OUT.vtkhdf [END_TIME_US] [--compress]";
    let out = PathBuf::from(args.first().ok_or(usage)?);
    let t_end = match args.get(1) {
        Some(s) => s.parse::<f64>().map_err(|e| format!("END_TIME_US: {e}"))? * 1e-6,
        None => 4e-6,
    };
    let started = Instant::now();
    // r ∈ [0, 9.6R], z ∈ [−9.6R, 3.2R], 24 × 32 base cells in 8 × 8-cell blocks.
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, -9.6 * RADIUS],
        [9.6 * RADIUS, 3.2 * RADIUS],
        IntVect::new([24, 32]),
    )?;
    let models = vec![
        material("projectile", "al6061-mg", true, false)?,
        material("target", "al6061-mg", true, false)?,
        material("gas", "background-gas", false, true)?,
    ];
    let boundaries = Boundaries {
        lo: [Boundary::Reflecting, Boundary::Outflow],
        hi: [Boundary::Outflow, Boundary::Outflow],
    };
    let nextra = state::extra_fields(2, true).len();
    // The background gas moves no faster than the impact (the deck reader's default cap): a
    // wisp of it shock-heated between the sphere and the target would otherwise set the step.
    let mut config = HydroConfig::default();
    config.sweep.fill_speed_cap = SPEED;
    let mut lvl = Level::new(geom, [8, 8], models, boundaries, config, nextra)?;
    let cfg = AmrConfig {
        max_level: 2,
        refine_materials: vec![0],
        lohner: Some((0.8, 0.6)),
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg)?;
    // Refine onto the initial geometry, repainting it at each new resolution.
    for _ in 0..2 {
        initialise(&mut lvl)?;
        ad.adapt(&mut lvl)?;
    }
    initialise(&mut lvl)?;
    while lvl.time < t_end {
        lvl.advance(t_end)?;
        if lvl.cycle % ad.config().regrid_interval == 0 {
            ad.adapt(&mut lvl)?;
        }
    }
    let run = started.elapsed().as_secs_f64();
    let meta = PlotMeta {
        run_name: "impact-al-rz-example".into(),
        compress,
    };
    let s = write_plotfile(&out, &lvl, &meta)?;
    println!(
        "t = {:.3e} s after {} cycles ({run:.1} s); cells per level {:?}",
        lvl.time,
        lvl.cycle,
        ad.cells_per_level()
    );
    println!(
        "wrote {}: {} cells, {} points, {} arrays, {:.2} MB in {:.4} s",
        out.display(),
        s.cells,
        s.points,
        s.arrays,
        s.bytes as f64 / 1e6,
        s.seconds
    );
    Ok(())
}

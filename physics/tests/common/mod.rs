//! Helpers shared by the hydro verification tests: materials, 1-D set-ups and cell readers.
#![allow(dead_code)]

use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::eos::{EosSpec, IdealGasParams, StiffenedGasParams};
use didymos_physics::hydro::{BlockState, Boundaries, Boundary, HydroConfig, Level, MaterialModel};
use didymos_physics::materials;
use didymos_physics::strength::{ShearModulus, StrengthModel, VonMises};

/// Ideal gas with c_v = 1 (the verification problems are dimensionless).
pub fn ideal_gas(gamma: f64) -> MaterialModel {
    let spec = EosSpec::IdealGas(IdealGasParams {
        gamma,
        cv: Some(1.0),
        molar_mass: None,
        rho0: 1.0,
        t0: 1.0,
    });
    MaterialModel {
        name: format!("gas{gamma}"),
        eos: spec.build().unwrap(),
        shock_slope: 0.5 * (gamma + 1.0),
        p_min: 0.0,
        background: false,
        strength: None,
    }
}

/// Stiffened gas.
pub fn stiffened(gamma: f64, p_inf: f64, rho0: f64) -> MaterialModel {
    let spec = EosSpec::StiffenedGas(StiffenedGasParams {
        gamma,
        p_inf,
        cv: 1000.0,
        rho0,
        t0: 300.0,
    });
    MaterialModel {
        name: format!("sg{gamma}"),
        eos: spec.build().unwrap(),
        shock_slope: 0.5 * (gamma + 1.0),
        p_min: -1e30,
        background: false,
        strength: None,
    }
}

/// A library material as the solver sees it.
pub fn library(name: &str, shock_slope: f64, gas: bool) -> MaterialModel {
    let e = materials::lookup(name).unwrap();
    MaterialModel {
        name: name.into(),
        eos: e.eos.build().unwrap(),
        shock_slope,
        p_min: if gas { 0.0 } else { -1e30 },
        background: gas,
        strength: None,
    }
}

/// Al-6061 Mie–Grüneisen reference density, kg/m³, and bulk sound speed, m/s (the library
/// entry `al6061-mg`, Stickle et al. 2020 Table 2).
pub const AL_RHO0: f64 = 2703.0;
pub const AL_C0: f64 = 5220.0;

/// The library Al-6061 (Mie–Grüneisen) with von Mises strength of yield `y` Pa and the
/// constant shear modulus `g` Pa, or a fluid (`None`).
pub fn aluminium_with(g: Option<f64>, y: f64) -> MaterialModel {
    let mut m = library("al6061-mg", 1.37, false);
    m.strength = g.map(|g| {
        Box::new(VonMises::new(y, ShearModulus::Constant(g), None).expect("valid parameters"))
            as Box<dyn StrengthModel>
    });
    m
}

/// Fraction of the 1-D cell [lo, hi] inside [a, b].
pub fn overlap(lo: [f64; 3], hi: [f64; 3], a: f64, b: f64) -> f64 {
    ((hi[0].min(b) - lo[0].max(a)) / (hi[0] - lo[0])).clamp(0.0, 1.0)
}

/// A 1-D level on [x0, x1] with `n` cells (blocks of 32) and outflow ends.
pub fn line(mats: Vec<MaterialModel>, x0: f64, x1: f64, n: i64) -> Level<1> {
    let geom =
        Geometry::<1>::from_bounds(CoordSys::Cartesian, [x0], [x1], IntVect::new([n])).unwrap();
    Level::new(
        geom,
        [32],
        mats,
        Boundaries::all(Boundary::Outflow),
        HydroConfig::default(),
        0,
    )
    .unwrap()
}

/// Runs to `t_end`.
pub fn run_to<const D: usize>(lvl: &mut Level<D>, t_end: f64) {
    lvl.fill_ghosts();
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
    }
}

/// Per-cell mixture values of a block cell: (density, velocity along axis 0, pressure as the
/// volume-weighted material pressures of materials above 1e-6 of the cell).
pub fn cell_state<const D: usize>(lvl: &Level<D>, b: &BlockState<D>, i: usize) -> (f64, f64, f64) {
    let (rho, u, p) = lvl.mixture(b, i);
    (rho, u[0], p)
}

/// (x centre, density, velocity, pressure, material-0 fraction) of every cell of a 1-D level,
/// in order.
pub fn profile(lvl: &Level<1>) -> Vec<(f64, f64, f64, f64, f64)> {
    let mut out = Vec::new();
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let (rho, u, p) = cell_state(lvl, b, i);
            let v: f64 = (0..lvl.nmat()).map(|k| b.vol[k * n + i]).sum();
            let x = lvl.geom.cell_center(0, c)[0];
            out.push((x, rho, u, p, b.vol[i] / v));
        }
    }
    out
}

/// Volume fraction of a disk (centre `c`, radius `r`, m) in the cell [lo, hi], sub-sampled on
/// 8 × 8 points; periodic images are ignored (set-ups keep disks away from the edges).
pub fn disk(c: [f64; 2], r: f64) -> impl Fn([f64; 3], [f64; 3]) -> f64 + Sync {
    move |lo, hi| {
        let mut k = 0;
        for a in 0..8 {
            for b in 0..8 {
                let x = lo[0] + (a as f64 + 0.5) / 8.0 * (hi[0] - lo[0]);
                let y = lo[1] + (b as f64 + 0.5) / 8.0 * (hi[1] - lo[1]);
                if (x - c[0]).powi(2) + (y - c[1]).powi(2) < r * r {
                    k += 1;
                }
            }
        }
        k as f64 / 64.0
    }
}

/// Shock radius of a radially symmetric run: in each of 12 angular sectors, the first radius
/// beyond `band.0 · r_ref` where the density (sorted by radius) drops through `threshold`,
/// linearly interpolated; averaged over the sectors. Also the mean density of cells with r in
/// [lo, hi]·`r_ref`.
pub fn shock_radius(lvl: &Level<2>, threshold: f64, r_ref: f64, band: (f64, f64)) -> (f64, f64) {
    let (radii, rho) = sector_radii(lvl, threshold, r_ref, band);
    (radii.iter().sum::<f64>() / radii.len() as f64, rho)
}

/// The 12 sector radii of [`shock_radius`] and the band density.
pub fn sector_radii(
    lvl: &Level<2>,
    threshold: f64,
    r_ref: f64,
    band: (f64, f64),
) -> (Vec<f64>, f64) {
    let mut sectors: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 12];
    let mut band_rho = Vec::new();
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let i = b.index(c);
            let x = lvl.geom.cell_center(b.level, c);
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            let (rho, _, _) = cell_state(lvl, b, i);
            let s = ((x[1].atan2(x[0]) / std::f64::consts::FRAC_PI_2) * 12.0) as usize;
            sectors[s.min(11)].push((r, rho));
            if r > band.0 * r_ref && r < band.1 * r_ref {
                band_rho.push(rho);
            }
        }
    }
    let mut radii = Vec::with_capacity(12);
    for sec in &mut sectors {
        sec.sort_by(|a, b| a.0.total_cmp(&b.0));
        // First downward crossing outside the inner part of the shocked region.
        let mut r_s = 0.0;
        for w in sec.windows(2) {
            if w[0].0 > band.0 * r_ref && w[0].1 >= threshold && w[1].1 < threshold {
                r_s = w[0].0 + (w[0].1 - threshold) / (w[0].1 - w[1].1) * (w[1].0 - w[0].0);
                break;
            }
        }
        radii.push(r_s);
    }
    (radii, band_rho.iter().sum::<f64>() / band_rho.len() as f64)
}

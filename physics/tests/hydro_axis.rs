//! The strength terms of the split sweeps next to the r–z symmetry axis.
//!
//! - the shear strain rate and the shear-stress divergence of the r-sweep are exact, in every
//!   column including the one on the axis, for the fields the axis allows to leading order:
//!   u_z = β r² gives ∂u_z/∂r = 2βr̄ and s_rz = c r gives (1/r)∂(r s_rz)/∂r = 2c, and the
//!   half-step (Lax–Wendroff) terms leave s_rz = c r unchanged;
//! - the axial shear standing wave u_z = J0(kr) cos ωt converges at second order;
//! - z-periodic standing shear and pressure modes of an elastic cylinder (J0/J1 in r, sin/cos
//!   in z) are as accurate on the axis as off it, and as in the planar analogue;
//! - the static field outside a pressurised sphere is in discrete equilibrium near the axis;
//! - under homologous radial expansion the r and θ directions are equivalent, so s_rr = s_θθ,
//!   in mixed cells with a gas layer below a solid sheet as well as in pure ones.
//!
//! Conventions: σ = −p I + s, tension positive; x = r, y = z, zz = θθ.

mod common;
use common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{BlockState, Boundaries, Boundary, HydroConfig, Level, MaterialModel};
use didymos_physics::state::extra_fields;
use didymos_physics::strength::{shear_from_bulk, ShearModulus, StrengthModel, VonMises};

/// Al-6061 Mie–Grüneisen reference density, kg/m³, and bulk sound speed, m/s (the library
/// entry `al6061-mg`, Stickle et al. 2020 Table 2).
const RHO0: f64 = 2703.0;
const C0: f64 = 5220.0;
/// Poisson ratio chosen for the tests.
const NU: f64 = 1.0 / 3.0;
/// A yield stress no state of these tests reaches (elastic), Pa.
const Y_ELASTIC: f64 = 1e12;

/// Shear modulus from K = ρ0 c0² and ν, Pa.
fn g_al() -> f64 {
    shear_from_bulk(RHO0 * C0 * C0, NU)
}

/// Elastic aluminium of constant shear modulus.
fn aluminium() -> MaterialModel {
    let mut m = library("al6061-mg", 1.37, false);
    m.strength = Some(Box::new(
        VonMises::new(Y_ELASTIC, ShearModulus::Constant(g_al()), None).expect("valid"),
    ) as Box<dyn StrengthModel>);
    m
}

/// Bessel function J_n(x) by the trapezoidal rule on (1/π)∫₀^π cos(nθ − x sin θ) dθ (the
/// integrand is smooth and periodic: spectrally accurate, 1e-15 for x < 10 with 200 points).
fn bessel(n: i32, x: f64) -> f64 {
    let m = 200;
    let h = std::f64::consts::PI / m as f64;
    let mut s = 0.0;
    for k in 0..=m {
        let th = k as f64 * h;
        let w = if k == 0 || k == m { 0.5 } else { 1.0 };
        s += w * (n as f64 * th - x * th.sin()).cos();
    }
    s * h / std::f64::consts::PI
}

/// Deviator component `x` of material 0, Pa.
fn deviator(b: &BlockState<2>, i: usize, x: usize) -> f64 {
    b.extra[x * b.ncell() + i]
}

fn standing_wave(nr: i64, axisym: bool) -> f64 {
    let len = 0.032;
    let dr = len / nr as f64;
    let nz = 16;
    let coord = if axisym {
        CoordSys::Axisymmetric
    } else {
        CoordSys::Cartesian
    };
    let geom = Geometry::<2>::from_bounds(
        coord,
        [0.0, 0.0],
        [len, nz as f64 * dr],
        IntVect::new([nr, nz]),
    )
    .unwrap();
    let nx = extra_fields(2, axisym).len();
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![aluminium()],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Reflecting, Boundary::Periodic],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    let j11 = 3.831_705_970_207_512;
    let k = if axisym {
        j11 / len
    } else {
        std::f64::consts::PI / len
    };
    let u0 = 1.0;
    // Exact cell average (r-weighted in r–z) of the profile.
    let avg = move |a: f64, b: f64| {
        if axisym {
            (b * bessel(1, k * b) - a * bessel(1, k * a)) / (k * 0.5 * (b * b - a * a))
        } else {
            ((k * b).sin() - (k * a).sin()) / (k * (b - a))
        }
    };
    for c in 0..nr {
        let (a, b) = (c as f64 * dr, (c + 1) as f64 * dr);
        let u = u0 * avg(a, b);
        lvl.paint(0, RHO0, 0.0, [0.0, u, 0.0], &move |lo, _| {
            if (lo[0] - a).abs() < 0.25 * dr {
                1.0
            } else {
                0.0
            }
        });
    }
    let cs = (g_al() / RHO0).sqrt();
    let w = cs * k;
    let t_end = 0.5 * 2.0 * std::f64::consts::PI / w;
    run_to(&mut lvl, t_end);
    let mut err = vec![0.0; nr as usize];
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            if c.0[1] != 3 {
                continue;
            }
            let i = b.index(c);
            let (a, bb) = (c.0[0] as f64 * dr, (c.0[0] + 1) as f64 * dr);
            let exact = u0 * avg(a, bb) * (w * lvl.time).cos();
            err[c.0[0] as usize] = (lvl.mixture(b, i).1[1] - exact) / u0;
        }
    }
    println!(
        "{} nr = {nr}: t = {:.4e} s ({} cycles); u error (of U) first cells {:?}; max {:.3e}",
        if axisym { "r–z" } else { "planar" },
        lvl.time,
        lvl.cycle,
        &err[..6]
            .iter()
            .map(|e| format!("{e:.3e}"))
            .collect::<Vec<_>>(),
        err.iter().fold(0.0f64, |m, e| m.max(e.abs()))
    );
    err.iter().fold(0.0f64, |m, e| m.max(e.abs()))
}

const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_86),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_86),
];

/// Average of `f(r, z)` over the cell [r0, r1] × [z0, z1], r-weighted in r–z.
fn cell_avg(axisym: bool, r0: f64, r1: f64, z0: f64, z1: f64, f: &dyn Fn(f64, f64) -> f64) -> f64 {
    let (mut s, mut w) = (0.0, 0.0);
    for &(xa, wa) in &GL4 {
        let r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * xa;
        let wr = if axisym { wa * r } else { wa };
        for &(xb, wb) in &GL4 {
            let z = 0.5 * (z0 + z1) + 0.5 * (z1 - z0) * xb;
            s += wr * wb * f(r, z);
            w += wr * wb;
        }
    }
    s / w
}

/// A z-periodic standing mode of the elastic medium: `shear` the divergence-free one
/// (potential ψ θ̂, ψ = J1(b r) sin kz: u_r = −k J1 cos kz, u_z = b J0 sin kz, ω = c_S √(b² + k²)),
/// otherwise the irrotational one (φ = J0(a r) cos kz: u_r = −a J1 cos kz, u_z = −k J0 sin kz,
/// ω = c_L √(a² + k²)), times cos ωt; the planar analogues with sin/cos(b x). Returns the
/// largest velocity errors (of the amplitude) in the axis column, the next column, and the
/// rest of the inner half, at half a period.
fn mode(nr: i64, axisym: bool, shear: bool) -> [f64; 3] {
    let len = 0.032;
    let dr = len / nr as f64;
    let nz = nr;
    let lz = nz as f64 * dr;
    let coord = if axisym {
        CoordSys::Axisymmetric
    } else {
        CoordSys::Cartesian
    };
    let geom =
        Geometry::<2>::from_bounds(coord, [0.0, 0.0], [len, lz], IntVect::new([nr, nz])).unwrap();
    let nx = extra_fields(2, axisym).len();
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![aluminium()],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Reflecting, Boundary::Periodic],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    let j11 = 3.831_705_970_207_512;
    let b = if axisym {
        j11 / len
    } else {
        std::f64::consts::PI / len
    };
    let k = 2.0 * std::f64::consts::PI / lz;
    // Radial profiles: f1 (u_r, vanishes on the axis and at r = len), f0 (u_z).
    let f1 = move |r: f64| {
        if axisym {
            bessel(1, b * r)
        } else {
            (b * r).sin()
        }
    };
    let f0 = move |r: f64| {
        if axisym {
            bessel(0, b * r)
        } else {
            (b * r).cos()
        }
    };
    let (ar, az) = if shear { (-k, b) } else { (-b, -k) };
    let ur = move |r: f64, z: f64| ar * f1(r) * (k * z).cos();
    let uz = move |r: f64, z: f64| az * f0(r) * (k * z).sin();
    let amp = ar.abs().max(az.abs());
    let scale = 1.0 / amp;
    let mut cells = Vec::new();
    for i in 0..nr {
        for j in 0..nz {
            cells.push((i, j));
        }
    }
    for &(i, j) in &cells {
        let (r0, r1) = (i as f64 * dr, (i + 1) as f64 * dr);
        let (z0, z1) = (j as f64 * dr, (j + 1) as f64 * dr);
        let v = [
            scale * cell_avg(axisym, r0, r1, z0, z1, &ur),
            scale * cell_avg(axisym, r0, r1, z0, z1, &uz),
            0.0,
        ];
        lvl.paint(0, RHO0, 0.0, v, &move |lo, _| {
            if (lo[0] - r0).abs() < 0.25 * dr && (lo[1] - z0).abs() < 0.25 * dr {
                1.0
            } else {
                0.0
            }
        });
    }
    let g = g_al();
    let k_bulk = RHO0 * C0 * C0;
    let c = if shear {
        (g / RHO0).sqrt()
    } else {
        ((k_bulk + 4.0 / 3.0 * g) / RHO0).sqrt()
    };
    let w = c * (b * b + k * k).sqrt();
    let t_end = std::f64::consts::PI / w;
    run_to(&mut lvl, t_end);
    let ct = (w * lvl.time).cos();
    let mut worst = [0.0f64; 3];
    for blk in &lvl.blocks {
        for cc in blk.interior.cells() {
            let (i, j) = (cc.0[0], cc.0[1]);
            if i >= nr / 2 {
                continue;
            }
            let (r0, r1) = (i as f64 * dr, (i + 1) as f64 * dr);
            let (z0, z1) = (j as f64 * dr, (j + 1) as f64 * dr);
            let u = lvl.mixture(blk, blk.index(cc)).1;
            let e_r = u[0] - ct * scale * cell_avg(axisym, r0, r1, z0, z1, &ur);
            let e_z = u[1] - ct * scale * cell_avg(axisym, r0, r1, z0, z1, &uz);
            let e = e_r.abs().max(e_z.abs());
            let slot = (i as usize).min(2);
            worst[slot] = worst[slot].max(e);
        }
    }
    println!(
        "{} {} mode, {nr} cells: {} cycles; velocity error (of the amplitude) axis column \
         {:.3e}, next {:.3e}, inner half {:.3e}",
        if axisym { "r–z" } else { "planar" },
        if shear { "shear" } else { "pressure" },
        lvl.cycle,
        worst[0],
        worst[1],
        worst[2]
    );
    worst
}

fn one_step(beta: f64, c: f64, dt: f64) -> Vec<(f64, f64, f64)> {
    let nr = 32i64;
    let len = 0.032;
    let dr = len / nr as f64;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [len, 16.0 * dr],
        IntVect::new([nr, 16]),
    )
    .unwrap();
    let nx = extra_fields(2, true).len();
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![aluminium()],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Outflow, Boundary::Periodic],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    let cen = |a: f64, b: f64| 2.0 / 3.0 * (a * a + a * b + b * b) / (a + b);
    for i in 0..nr {
        let (a, b) = (i as f64 * dr, (i + 1) as f64 * dr);
        let uz = beta * 0.5 * (a * a + b * b);
        lvl.paint(0, RHO0, 0.0, [0.0, uz, 0.0], &move |lo, _| {
            if (lo[0] - a).abs() < 0.25 * dr {
                1.0
            } else {
                0.0
            }
        });
    }
    for blk in lvl.blocks.iter_mut() {
        let n = blk.ncell();
        for cc in blk.interior.cells() {
            let i = blk.index(cc);
            let (a, b) = (cc.0[0] as f64 * dr, (cc.0[0] + 1) as f64 * dr);
            blk.extra[2 * n + i] = c * cen(a, b);
        }
    }
    let before: Vec<f64> = (0..nr)
        .map(|i| {
            let cc = IntVect::new([i, 3]);
            let blk = lvl.blocks.iter().find(|b| b.interior.contains(cc)).unwrap();
            lvl.mixture(blk, blk.index(cc)).1[1]
        })
        .collect();
    lvl.fill_ghosts();
    lvl.step(dt).unwrap();
    let g = g_al();
    (0..nr)
        .map(|i| {
            let cc = IntVect::new([i, 3]);
            let blk = lvl.blocks.iter().find(|b| b.interior.contains(cc)).unwrap();
            let k = blk.index(cc);
            let (a, b) = (i as f64 * dr, (i + 1) as f64 * dr);
            let ds = deviator(blk, k, 2) - c * cen(a, b);
            let du = lvl.mixture(blk, k).1[1] - before[i as usize];
            (cen(a, b), ds / (g * dt), du * RHO0 / dt)
        })
        .collect()
}

fn static_field(dt: f64) -> Vec<(i64, i64, [f64; 2], [f64; 4])> {
    let nr = 32i64;
    let dx = 1e-3;
    let z0 = 32.0 * dx;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [nr as f64 * dx, nr as f64 * dx],
        IntVect::new([nr, nr]),
    )
    .unwrap();
    let nx = extra_fields(2, true).len();
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![aluminium()],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Outflow],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    lvl.paint(0, RHO0, 0.0, [0.0; 3], &|_, _| 1.0);
    let amp = 1e8 * z0.powi(3);
    let field = move |r: f64, z: f64| -> [f64; 4] {
        let z = z + z0;
        let rr = (r * r + z * z).sqrt();
        let (srr, st) = (-amp / rr.powi(3), 0.5 * amp / rr.powi(3));
        let (sn, cs) = (r / rr, z / rr);
        [
            srr * sn * sn + st * cs * cs,
            srr * cs * cs + st * sn * sn,
            (srr - st) * sn * cs,
            st,
        ]
    };
    let cells: Vec<(usize, IntVect<2>)> = lvl
        .blocks
        .iter()
        .enumerate()
        .flat_map(|(k, b)| b.interior.cells().map(move |c| (k, c)))
        .collect();
    for &(k, c) in &cells {
        let (r0, r1) = (c.0[0] as f64 * dx, (c.0[0] + 1) as f64 * dx);
        let (zlo, zhi) = (c.0[1] as f64 * dx, (c.0[1] + 1) as f64 * dx);
        let b = &mut lvl.blocks[k];
        let n = b.ncell();
        let i = b.index(c);
        for x in 0..4 {
            b.extra[x * n + i] = cell_avg(true, r0, r1, zlo, zhi, &|r, z| field(r, z)[x]);
        }
    }
    let s0: Vec<[f64; 4]> = cells
        .iter()
        .map(|&(k, c)| {
            let b = &lvl.blocks[k];
            let i = b.index(c);
            std::array::from_fn(|x| deviator(b, i, x))
        })
        .collect();
    lvl.fill_ghosts();
    lvl.step(dt).unwrap();
    cells
        .iter()
        .zip(&s0)
        .map(|(&(k, c), s_old)| {
            let b = &lvl.blocks[k];
            let i = b.index(c);
            let u = lvl.mixture(b, i).1;
            let r = (c.0[0] as f64 + 0.5) * dx;
            let z = (c.0[1] as f64 + 0.5) * dx + z0;
            let scale = amp / (r * r + z * z).powf(1.5) / dx;
            let ds: [f64; 4] =
                std::array::from_fn(|x| (deviator(b, i, x) - s_old[x]) / (scale * dx));
            (
                c.0[0],
                c.0[1],
                [u[0] * RHO0 / dt / scale, u[1] * RHO0 / dt / scale],
                ds,
            )
        })
        .collect()
}

// The r-sweep's shear terms in the first columns, one step from exact cell averages.
// (1) u_z = β r²: the s_rz rate is G ∂u_z/∂r averaged over the cell, 2Gβ r̄, in every column
//     (the face differences of the r²-linear face values, times r̄/r_mid). The plain
//     difference quotient of face means gives 0.750, 0.964, 0.987 of it in columns 0, 1, 2.
// (2) s_rz = c r at rest: ρ ∂u_z/∂t = (1/r)∂(r s_rz)/∂r = 2c in every column (tractions
//     linear in r between the r-weighted centroids, to the face); the face means give 1.111
//     of it in the axis cell.
// (3) the same with the CFL step: the half-step face velocity carries the whole
//     (1/r)∂(r s_rz)/∂r = 2c, uniform, so s_rz does not change; with the planar half-step
//     ∂s_rz/∂r alone the axis cell's s_rz fell by 1.7 % per step.
// Bounds: 1e-9 relative (round-off of the 1e-12 s step is ~1e-10), and 1e-12 of G Δt c r̄ for
// the change of s_rz.
#[test]
fn axis_shear_kinematics() {
    let dt_small = 1e-12;
    let dt_cfl = 0.45 * 1e-3 / 6400.0;
    let (beta, c) = (1e3, 1e9);
    let g = g_al();
    for dt in [dt_small, dt_cfl] {
        let a = one_step(beta, 0.0, dt);
        let b = one_step(0.0, c, dt);
        for i in 0..8 {
            let rate = a[i].1 / (2.0 * beta * a[i].0);
            let force = b[i].2 / (2.0 * c);
            let ds = b[i].1 * g * dt / (g * dt * c * b[i].0);
            println!(
                "dt {dt:.2e}, column {i}: strain rate {rate:.6}, force {force:.6}, Δs_rz {ds:.1e}"
            );
            assert!((rate - 1.0).abs() < 1e-9, "column {i}: strain rate {rate}");
            assert!((force - 1.0).abs() < 1e-9, "column {i}: force {force}");
            assert!(ds.abs() < 1e-12, "column {i}: s_rz change {ds:e}");
        }
    }
}

// Axial shear standing wave (exact: u_z = U J0(kr) cos ωt, ω = c_S k), half a period. Measured
// largest errors (of U): 1.02e-3 at 32 cells, 2.73e-4 at 64 (order 1.91); the planar analogue
// 8.8e-5 and 1.05e-5. Bounds: 5e-4 at 64 cells and an observed order above 1.5 (second-order
// scheme). The face means and plain difference quotients gave 7.1e-3 and 3.5e-3 (first order,
// the whole mode's amplitude off).
#[test]
fn axial_shear_standing_wave() {
    let planar = standing_wave(64, false);
    let e32 = standing_wave(32, true);
    let e64 = standing_wave(64, true);
    let order = (e32 / e64).log2();
    println!("r–z: {e32:.3e} (32), {e64:.3e} (64), order {order:.2}; planar {planar:.3e} (64)");
    assert!(e64 < 5e-4, "error {e64:.3e}");
    assert!(order > 1.5, "order {order:.2}");
}

// Standing modes of the elastic medium in r–z against their planar analogues, half a period:
// the divergence-free (shear) one and the irrotational (pressure) one; 64 cells across. Measured
// largest errors (of the amplitude): shear 6.9e-4 (axis column), 6.8e-4 (next), 1.0e-3 (inner
// half), planar 1.2e-3; pressure 6.9e-4, 6.9e-4, 6.8e-4, planar 6.4e-4. Bounds: every r–z
// figure within twice the planar analogue's largest (the scheme is the same away from the
// axis, so the axis terms may cost no more than the planar truncation error).
#[test]
fn standing_modes() {
    for shear in [true, false] {
        let planar = mode(64, false, shear);
        let rz = mode(64, true, shear);
        let bound = 2.0 * planar.iter().fold(0.0f64, |m, e| m.max(*e));
        for (k, e) in rz.iter().enumerate() {
            assert!(
                *e < bound,
                "shear {shear}, slot {k}: {e:.3e} (bound {bound:.3e})"
            );
        }
    }
}

// The static field outside a pressurised sphere (centre 32 cells below the mesh, so R = 32–64
// cells) in the first eight columns: the one-step accelerations are the discrete equilibrium
// residual, of the order of the truncation error (Δ/R)² ≤ 1e-3 of σ/Δ. Measured: at most
// 1.2e-3 of σ/Δ. Bound 3e-3 (the estimate with a factor 3).
#[test]
fn static_equilibrium_near_axis() {
    let out = static_field(1e-12);
    let mut worst = 0.0f64;
    for &(i, j, a, _) in &out {
        if i < 8 && (4..28).contains(&j) {
            worst = worst.max(a[0].abs()).max(a[1].abs());
        }
    }
    println!("largest residual acceleration {worst:.3e} of σ/Δ");
    assert!(worst < 3e-3, "residual {worst:.3e}");
}

// Homologous radial expansion u_r = α r (α = 400 1/s, as in the r–z hoop test of
// hydro_strength) of an aluminium sheet lying on a gas layer at zero pressure, the interface
// running through row 7, so that the cells of that row hold gas below and solid above: an
// interface across the r-sweep, as at the pole of an r–z cavity. On the axis the r and θ
// directions coincide, so the axis cell's deviator has s_rr = s_θθ (to O((Δr/r)²) of the
// cell average), mixed or not. The former blend gave the solid the cell's hoop rate and the
// rest of its own volume change as its radial rate, D_rr ≈ −D_θθ when the gas takes the volume
// change: measured |s_rr − s_θθ| = 2.5 MPa in the mixed axis cell (3.4e-2 of the pure cells'
// 77 MPa), and 200 MPa shear stresses in the sheet at the pole of the Sharpe cavity. Now both
// rates are blended alike: measured 1.2 kPa (1.6e-5). Bound 1e-3 of the pure cells' s_θθ.
#[test]
fn mixed_cell_hoop_symmetry() {
    let (nr, nz) = (32i64, 16i64);
    let dr = 1e-3;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [nr as f64 * dr, nz as f64 * dr],
        IntVect::new([nr, nz]),
    )
    .unwrap();
    let nx = extra_fields(2, true).len();
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![aluminium(), ideal_gas(1.4)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Reflecting],
            hi: [Boundary::Outflow, Boundary::Reflecting],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    let alpha = 400.0;
    let z_i = 7.5 * dr;
    let cen = |a: f64, b: f64| 2.0 / 3.0 * (a * a + a * b + b * b) / (a + b);
    for k in 0..nr {
        let (a, b) = (k as f64 * dr, (k + 1) as f64 * dr);
        let u = alpha * cen(a, b);
        let column = move |lo: [f64; 3]| (lo[0] - a).abs() < 0.25 * dr;
        lvl.paint(0, RHO0, 0.0, [u, 0.0, 0.0], &move |lo, hi| {
            if column(lo) {
                ((hi[1] - z_i.max(lo[1])) / (hi[1] - lo[1])).clamp(0.0, 1.0)
            } else {
                0.0
            }
        });
        // Gas at 1 kg/m³ and zero pressure (e = 0): no load on the sheet.
        lvl.paint(1, 1.0, 0.0, [u, 0.0, 0.0], &move |lo, hi| {
            if column(lo) {
                ((z_i.min(hi[1]) - lo[1]) / (hi[1] - lo[1])).clamp(0.0, 1.0)
            } else {
                0.0
            }
        });
    }
    run_to(&mut lvl, 5e-6);
    let (mut worst, mut scale, mut mixed) = (0.0f64, 0.0f64, 0);
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let r = lvl.geom.cell_center(0, c)[0];
            if r > 0.02 {
                continue;
            }
            let i = b.index(c);
            if c.0[1] == 12 {
                scale = scale.max(deviator(b, i, 3).abs());
            }
            if c.0[0] == 0 && c.0[1] == 7 && b.vol[i] > 0.0 && b.vol[n + i] > 0.0 {
                worst = worst.max((deviator(b, i, 0) - deviator(b, i, 3)).abs());
                mixed += 1;
            }
        }
    }
    println!(
        "mixed axis cell: |s_rr − s_θθ| {worst:.3e} Pa; pure cells' s_θθ up to {scale:.3e} Pa"
    );
    assert_eq!(mixed, 1, "the axis cell of row 7 is mixed");
    assert!(
        scale > 1e6,
        "the pure cells carry a hoop deviator: {scale:e}"
    );
    assert!(worst < 1e-3 * scale, "|s_rr − s_θθ| {worst:.3e} Pa");
}

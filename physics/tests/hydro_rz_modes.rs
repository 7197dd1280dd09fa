//! Standing elastic waves of a solid cylinder in r–z, uniform along the axis: exact Bessel
//! modes that isolate the radial operators next to the axis.
//!
//! - The radial (P) mode u_r = U J1(kr) cos ωt: ρ ü = ∂σ_rr/∂r + (σ_rr − σ_θθ)/r with
//!   σ_rr = (λ + 2G) ∂u/∂r + λ u/r and σ_θθ = λ ∂u/∂r + (λ + 2G) u/r gives
//!   ü = c_L² (u″ + u′/r − u/r²), so ω = c_L k. It needs the hoop strain rate u/r in the
//!   deviator, the hoop stress σ_θθ in the radial momentum, and both on the axis cell.
//! - The axial shear (S) mode u_z = U J0(kr) cos ωt: ρ ü_z = (1/r) ∂(r σ_rz)/∂r with
//!   σ_rz = G ∂u_z/∂r gives ü_z = c_S² (u_z″ + u_z′/r), so ω = c_S k. It needs the shear
//!   traction on the radial faces weighted by their area, down to the axis.
//!
//! The outer surface r = R is a reflecting (slip) wall: u_r(R) = 0 and σ_rz(R) = 0, so both
//! modes take kR = j₁,₁ = 3.831 705 97 (the first positive zero of J1; J0′ = −J1). Without
//! strength the P mode is the acoustic one, ω = c0 k, a control on the geometry of the
//! fluid scheme alone.
//!
//! Medium: library Al-6061 (Mie–Grüneisen, ρ0 = 2703 kg/m³, c0 = 5220 m/s) at its reference
//! state (p = 0), elastic (von Mises, Y = 1e15 Pa) with G from ν = 1/3 and K = ρ0 c0². The
//! amplitude U = 1 m/s strains it by U/c ~ 2e-4: linear to 1e-3 (dK/dp ≈ 4.5).

use crate::common::*;
use crate::common::{AL_C0 as C0, AL_RHO0 as RHO0};
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, Level, MaterialModel};
use didymos_physics::state::extra_fields;
use didymos_physics::strength::shear_from_bulk;

/// Poisson ratio of the test medium.
const NU: f64 = 1.0 / 3.0;
/// First positive zero of J1 (Abramowitz & Stegun Table 9.5).
const J11: f64 = 3.831_705_970_207_512;
/// Cylinder radius, m.
const RADIUS: f64 = 0.1;
/// Velocity amplitude, m/s.
const AMP: f64 = 1.0;

/// Bessel function of the first kind J_n(x) by its power series (exact to round-off for
/// the 0 ≤ x ≤ 4 used here: the terms fall below 1e-17 of the sum by m = 20).
fn bessel_j(n: u32, x: f64) -> f64 {
    let h = 0.5 * x;
    let mut term = h.powi(n as i32) / (1..=n).map(f64::from).product::<f64>();
    let mut sum = term;
    for m in 1..40u32 {
        term *= -h * h / (f64::from(m) * f64::from(m + n));
        sum += term;
    }
    sum
}

/// Mean of f over the r-weighted interval [a, b] (5-point Gauss–Legendre on r f(r)).
fn r_mean(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let num: f64 = X
        .iter()
        .zip(W)
        .map(|(x, w)| w * (c + h * x) * f(c + h * x))
        .sum();
    num * h / (0.5 * (b * b - a * a))
}

/// Which mode.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// u_r = U J1(kr) cos ωt, uniform in z.
    Radial,
    /// u_z = U J0(kr) cos ωt, uniform in z.
    AxialShear,
    /// The dilatational mode of the potential φ = J0(kr) cos(mz): u = ∇φ, so
    /// u_r = −k J1(kr) cos(mz), u_z = −m J0(kr) sin(mz) (scaled to amplitude U), with
    /// ω = c_L √(k² + m²); σ_rz = 2G k m J1(kr) sin(mz) vanishes at the wall with u_r. Its
    /// shear stress and the z-variation next to the axis couple the two sweeps there.
    Coupled,
}

/// Result of one run: the largest error of the cell velocity over the cells and the sampled
/// times, relative to U; the largest in the two cells next to the axis and the largest over
/// r < 0.75 R; and the volume-weighted mean (L1).
struct ModeRun {
    worst: f64,
    axis: f64,
    inner: f64,
    l1: f64,
    cycles: u64,
}

/// Mean of cos(mz) (`odd`: sin) over [z0, z1].
fn z_mean(m: f64, z0: f64, z1: f64, odd: bool) -> f64 {
    if m == 0.0 {
        return if odd { 0.0 } else { 1.0 };
    }
    if odd {
        ((m * z0).cos() - (m * z1).cos()) / (m * (z1 - z0))
    } else {
        ((m * z1).sin() - (m * z0).sin()) / (m * (z1 - z0))
    }
}

/// The mode on `nr` radial cells (16 along z, periodic; `nr` for the coupled mode, whose
/// wavelength along z is R), elastic when `strength`, run over one period, the velocity
/// compared every eighth of it.
fn run_mode(mode: Mode, nr: i64, strength: bool) -> ModeRun {
    let k_bulk = RHO0 * C0 * C0;
    let g = shear_from_bulk(k_bulk, NU);
    let c_l = if strength {
        ((k_bulk + 4.0 / 3.0 * g) / RHO0).sqrt()
    } else {
        C0
    };
    let k = J11 / RADIUS;
    let dr = RADIUS / nr as f64;
    let nz = if mode == Mode::Coupled { nr } else { 16 };
    let lz = nz as f64 * dr;
    let m = if mode == Mode::Coupled {
        2.0 * std::f64::consts::PI / lz
    } else {
        0.0
    };
    let omega = match mode {
        Mode::Radial => c_l * k,
        Mode::AxialShear => (g / RHO0).sqrt() * k,
        Mode::Coupled => c_l * (k * k + m * m).sqrt(),
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [RADIUS, lz],
        IntVect::new([nr, nz]),
    )
    .unwrap();
    let mat = aluminium_with(strength.then_some(g), 1e15);
    let mats: Vec<MaterialModel> = vec![mat];
    let mut lvl = Level::new(
        geom,
        [16, 16],
        mats,
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Reflecting, Boundary::Periodic],
        },
        HydroConfig::default(),
        extra_fields(2, true).len(),
    )
    .unwrap();
    // Cell means of the velocity at phase cos ωt = 1, m/s: (u_r, u_z) of cell (i, j).
    let norm = match mode {
        Mode::Coupled => {
            // Largest |u| of the mode: |u_r| peaks at k·0.5819 (J1's maximum, 0.5819 at
            // kr = 1.8412), |u_z| at m (J0(0) = 1); U scales the larger.
            (k * 0.581_865_224_5).max(m)
        }
        _ => 1.0,
    };
    let exact_cell = move |i: i64, j: i64| -> [f64; 2] {
        let (a, b) = (i as f64 * dr, (i + 1) as f64 * dr);
        let (z0, z1) = (j as f64 * dr, (j + 1) as f64 * dr);
        match mode {
            Mode::Radial => [AMP * r_mean(a, b, |r| bessel_j(1, k * r)), 0.0],
            Mode::AxialShear => [0.0, AMP * r_mean(a, b, |r| bessel_j(0, k * r))],
            Mode::Coupled => [
                -AMP / norm * k * r_mean(a, b, |r| bessel_j(1, k * r)) * z_mean(m, z0, z1, false),
                -AMP / norm * m * r_mean(a, b, |r| bessel_j(0, k * r)) * z_mean(m, z0, z1, true),
            ],
        }
    };
    for i in 0..nr {
        for j in 0..nz {
            let u = exact_cell(i, j);
            let (a, z0) = (i as f64 * dr, j as f64 * dr);
            lvl.paint(0, RHO0, 0.0, [u[0], u[1], 0.0], &move |lo, _| {
                if (lo[0] - a).abs() < 0.25 * dr && (lo[1] - z0).abs() < 0.25 * dr {
                    1.0
                } else {
                    0.0
                }
            });
        }
    }
    lvl.fill_ghosts();
    let (mut worst, mut axis, mut inner) = (0.0f64, 0.0f64, 0.0f64);
    let (mut l1, mut wsum) = (0.0, 0.0);
    for step in 1..=8 {
        let t = period * step as f64 / 8.0;
        while lvl.time < t {
            lvl.advance(t).unwrap();
        }
        let phase = (omega * lvl.time).cos();
        for b in &lvl.blocks {
            for cell in b.interior.cells() {
                let (i, j) = (cell.0[0], cell.0[1]);
                let exact = exact_cell(i, j);
                let u = lvl.mixture(b, b.index(cell)).1;
                let e = (0..2)
                    .map(|d| (u[d] - exact[d] * phase).abs() / AMP)
                    .fold(0.0f64, f64::max);
                worst = worst.max(e);
                if i < 2 {
                    axis = axis.max(e);
                }
                if (i as f64 + 0.5) * dr < 0.75 * RADIUS {
                    inner = inner.max(e);
                }
                let w = (2 * i + 1) as f64;
                l1 += w * e;
                wsum += w;
            }
        }
    }
    ModeRun {
        worst,
        axis,
        inner,
        l1: l1 / wsum,
        cycles: lvl.cycle,
    }
}

/// Runs `mode` at 32 and 64 cells and prints the errors; returns the runs and the observed
/// orders of the inner largest error and of the mean error.
fn study(mode: Mode, strength: bool) -> ([ModeRun; 2], [f64; 2]) {
    let runs = [run_mode(mode, 32, strength), run_mode(mode, 64, strength)];
    for (nr, r) in [32, 64].iter().zip(&runs) {
        println!(
            "{mode:?} (strength {strength}), {nr} radial cells: {} cycles; velocity error / U: \
             largest {:.3e}, next to the axis {:.3e}, over r < 0.75 R {:.3e}, mean {:.3e}",
            r.cycles, r.worst, r.axis, r.inner, r.l1
        );
    }
    let orders = [
        (runs[0].inner / runs[1].inner).log2(),
        (runs[0].l1 / runs[1].l1).log2(),
    ];
    println!(
        "{mode:?} (strength {strength}): observed order {:.2} (largest, r < 0.75 R), {:.2} (mean)",
        orders[0], orders[1]
    );
    (runs, orders)
}

/// Asserts the bars of a mode study: the observed orders of the largest error over r < 0.75 R
/// and of the mean error above 1.5 and 1.8 (MUSCL–Hancock is second order on smooth flow;
/// a missing geometric term shows as order 1), and the largest error over r < 0.75 R at 64
/// cells below `bound` (the measured value with a margin of about 1.5).
fn assert_study(mode: Mode, strength: bool, bound: f64) {
    let (runs, orders) = study(mode, strength);
    assert!(
        orders[0] > 1.5,
        "{mode:?}: observed order {:.2} (largest)",
        orders[0]
    );
    assert!(
        orders[1] > 1.8,
        "{mode:?}: observed order {:.2} (mean)",
        orders[1]
    );
    assert!(
        runs[1].inner < bound,
        "{mode:?}: error {:.3e} U",
        runs[1].inner
    );
}

// Measured at 32 / 64 radial cells (largest error over r < 0.75 R, mean error; orders):
// - radial, fluid: 9.9e-4 / 2.9e-4, 2.5e-4 / 5.3e-5 (1.76, 2.22);
// - radial, elastic: 9.2e-4 / 2.7e-4, 2.3e-4 / 5.5e-5 (1.77, 2.05); before the half-step
//   predictor held the hoop source (s_rr − s_θθ)/r: 7.6e-3 / 4.2e-3 (0.84, 0.87);
// - axial shear: 7.2e-3 / 1.9e-3, 1.1e-3 / 2.8e-4 (1.95, 2.01), largest on the axis; before
//   the transverse half-step velocity held τ/r: 1.4e-2 / 7.4e-3 (0.92, 0.98);
// - coupled, fluid: 6.2e-3 / 1.7e-3, 9.5e-4 / 1.5e-4 (1.84, 2.65);
// - coupled, elastic: 5.8e-3 / 1.3e-3, 1.1e-3 / 2.1e-4 (2.11, 2.38).
// The elastic radial mode's wall cell (r = R) stays first order (7.7e-4 at 64 cells): the
// mirror ghost of a slip wall gives σ_rr a zero slope there, right in a fluid but not with
// strength, where ∂σ_rr/∂r = −(σ_rr − σ_θθ)/R at the wall.
#[test]
fn radial_mode_fluid() {
    assert_study(Mode::Radial, false, 5e-4);
}

#[test]
fn radial_mode_elastic() {
    assert_study(Mode::Radial, true, 5e-4);
}

#[test]
fn axial_shear_mode_elastic() {
    assert_study(Mode::AxialShear, true, 3e-3);
}

#[test]
fn coupled_mode_fluid() {
    assert_study(Mode::Coupled, false, 3e-3);
}

#[test]
fn coupled_mode_elastic() {
    assert_study(Mode::Coupled, true, 2.5e-3);
}

/// Exact spherical P wave from rest with the velocity potential ψ0(R) = A exp(−R²/w²)
/// (zero displacement and stress at t = 0): an irrotational field stays irrotational in a
/// linear elastic (or acoustic) medium, and R ψ solves the 1-D wave equation with c, so
/// ψ(R, t) = [g(R − ct) + g(R + ct)]/(2R), g(x) = x ψ0(x); the velocity is ∂ψ/∂R radially.
fn pulse_velocity(a: f64, w: f64, c: f64, rr: f64, t: f64) -> f64 {
    let g = |x: f64| a * x * (-(x * x) / (w * w)).exp();
    let dg = |x: f64| a * (1.0 - 2.0 * x * x / (w * w)) * (-(x * x) / (w * w)).exp();
    let (m, p) = (rr - c * t, rr + c * t);
    (dg(m) + dg(p)) / (2.0 * rr) - (g(m) + g(p)) / (2.0 * rr * rr)
}

/// Errors of the spherical pulse on `n`² cells: (largest radial-velocity error over the cells
/// within 15° of the mirror plane z = 0, within 15° of 45°, within 15° of the axis), relative to
/// the peak velocity, sampled at four times.
fn spherical_pulse(n: i64, strength: bool) -> [f64; 3] {
    let len = 0.06;
    let w = 0.01;
    let k_bulk = RHO0 * C0 * C0;
    let g = shear_from_bulk(k_bulk, NU);
    let c = if strength {
        ((k_bulk + 4.0 / 3.0 * g) / RHO0).sqrt()
    } else {
        C0
    };
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [len, len],
        IntVect::new([n, n]),
    )
    .unwrap();
    let mat = aluminium_with(strength.then_some(g), 1e15);
    let mut lvl = Level::new(
        geom,
        [16, 16],
        vec![mat],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Reflecting],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
        HydroConfig::default(),
        extra_fields(2, true).len(),
    )
    .unwrap();
    // ψ0′(R) = −2A R/w² e^{−R²/w²} peaks at R = w/√2 with 2A/(w√2) e^{−1/2}: 1 m/s.
    let amp = AMP * w * std::f64::consts::SQRT_2 / (2.0 * (-0.5f64).exp());
    let h = len / n as f64;
    let centre = |i: i64, j: i64| {
        let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
        [
            2.0 / 3.0 * (a * a + a * b + b * b) / (a + b),
            (j as f64 + 0.5) * h,
        ]
    };
    for i in 0..n {
        for j in 0..n {
            let x = centre(i, j);
            let rr = (x[0] * x[0] + x[1] * x[1]).sqrt();
            let v = pulse_velocity(amp, w, c, rr, 0.0);
            let (a, z0) = (i as f64 * h, j as f64 * h);
            lvl.paint(
                0,
                RHO0,
                0.0,
                [v * x[0] / rr, v * x[1] / rr, 0.0],
                &move |lo, _| {
                    if (lo[0] - a).abs() < 0.25 * h && (lo[1] - z0).abs() < 0.25 * h {
                        1.0
                    } else {
                        0.0
                    }
                },
            );
        }
    }
    lvl.fill_ghosts();
    let mut err = [0.0f64; 3];
    for q in 1..=4 {
        let t = 0.1 * q as f64 * len / c;
        while lvl.time < t {
            lvl.advance(t).unwrap();
        }
        for b in &lvl.blocks {
            for cell in b.interior.cells() {
                let x = centre(cell.0[0], cell.0[1]);
                let rr = (x[0] * x[0] + x[1] * x[1]).sqrt();
                if rr > 0.75 * len || rr < 2.0 * h {
                    continue;
                }
                let u = lvl.mixture(b, b.index(cell)).1;
                let v = (u[0] * x[0] + u[1] * x[1]) / rr;
                let e = (v - pulse_velocity(amp, w, c, rr, lvl.time)).abs() / AMP;
                let angle = x[1].atan2(x[0]).to_degrees();
                let sector = if angle < 15.0 {
                    0
                } else if (30.0..60.0).contains(&angle) {
                    1
                } else if angle > 75.0 {
                    2
                } else {
                    continue;
                };
                err[sector] = err[sector].max(e);
            }
        }
    }
    err
}

// The spherical pulse centred on the axis in the mirror plane, fluid and elastic, at 48² and
// 96² cells on [0, 6 cm]² (w = 1 cm: 8 and 16 cells per w), sampled at c t = 0.1…0.4 L over
// 2h < R < 0.75 L. Measured largest errors / peak velocity (0°, 45°, 90°): fluid 9.0e-3,
// 1.07e-2, 1.31e-2 and 2.26e-3, 3.35e-3, 3.42e-3; elastic 1.02e-2, 1.19e-2, 1.78e-2 and
// 3.12e-3, 3.40e-3, 3.23e-3. Bars: every sector below 5e-3 at 96² and converging at an
// observed order above 1.5 (second order on smooth flow), and the axis sector within 1.75 times
// the mirror-plane one at 96² (measured 1.51 fluid, 1.04 elastic: the solid is no worse on the
// axis than the fluid).
#[test]
fn spherical_pulse_fluid_and_elastic() {
    for strength in [false, true] {
        let e: Vec<[f64; 3]> = [48, 96]
            .iter()
            .map(|&n| spherical_pulse(n, strength))
            .collect();
        for (n, e) in [48, 96].iter().zip(&e) {
            println!(
                "spherical pulse (strength {strength}), {n}² cells: largest radial-velocity \
                 error / peak: 0° {:.3e}, 45° {:.3e}, 90° {:.3e}",
                e[0], e[1], e[2]
            );
        }
        for k in 0..3 {
            let order = (e[0][k] / e[1][k]).log2();
            println!("  sector {k}: observed order {order:.2}");
            assert!(
                order > 1.5,
                "strength {strength}, sector {k}: order {order:.2}"
            );
            assert!(
                e[1][k] < 5e-3,
                "strength {strength}, sector {k}: {:.3e}",
                e[1][k]
            );
        }
        assert!(
            e[1][2] < 1.75 * e[1][0],
            "strength {strength}: axis {:.3e} against mirror plane {:.3e}",
            e[1][2],
            e[1][0]
        );
    }
}

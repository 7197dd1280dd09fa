//! Hydro-level verification of material strength: the deviatoric stress carried by the sweep.
//!
//! - an elastic pulse travels at the longitudinal speed c_L = √((K + 4G/3)/ρ0), and without
//!   strength at the bulk speed;
//! - the elastic–plastic piston (uniaxial strain above yield): elastic precursor at the Hugoniot
//!   elastic limit, then the plastic wave, against the Rankine–Hugoniot solution of the same EOS
//!   with the deviator at yield (Udaykumar, Tran, Belk & Vanden 2003, J. Comput. Phys. 186, 136;
//!   the problem of ExactPack's `ep_piston`);
//! - homologous radial expansion in r–z: the hypoelastic stress of ε_rr = ε_θθ, which needs the
//!   hoop strain rate u_r/r;
//! - conservation to round-off with strength on, and bitwise identical results on 1 and 2
//!   threads.
//!
//! Conventions: σ = −p I + s, tension positive; s in Pa on the mesh axes (r–z: x = r, y = z,
//! zz = θθ). Yield stresses are in the equivalent convention, √(3 J2) ≤ Y.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::eos::Eos;
use didymos_physics::hydro::{
    BlockState, Boundaries, Boundary, HydroConfig, InflowState, Level, MaterialModel,
};
use didymos_physics::state::extra_fields;
use didymos_physics::strength::{
    shear_from_bulk, ShearModulus, StrengthModel, StrengthSpec, VonMises, VonMisesParams,
    YieldAveraging, YieldConvention,
};

/// Al-6061 Mie–Grüneisen reference density, kg/m³, and bulk sound speed, m/s (the library
/// entry `al6061-mg`, Stickle et al. 2020 Table 2).
const RHO0: f64 = 2703.0;
const C0: f64 = 5220.0;
/// Poisson ratio of Al-6061 (handbook value).
const NU: f64 = 0.33;
/// Yield stress of Al-6061-T6, Pa (equivalent convention; handbook 0.2 % proof stress).
const Y_AL: f64 = 275e6;
/// A yield stress no test state reaches: purely elastic.
const Y_ELASTIC: f64 = 1e15;

/// Bulk modulus at rest, K = ρ0 c0², Pa (the MG sound speed at (ρ0, e = 0) is c0).
fn k0() -> f64 {
    RHO0 * C0 * C0
}

/// Shear modulus from ν and K at rest, G = 3K(1 − 2ν)/(2(1 + ν)), Pa (28.24 GPa).
fn g0() -> f64 {
    shear_from_bulk(k0(), NU)
}

/// Al-6061 (Mie–Grüneisen) with von Mises strength (`shear`, yield `y` Pa), or a fluid.
fn al(shear: Option<ShearModulus>, y: f64) -> MaterialModel {
    let mut m = library("al6061-mg", 1.37, false);
    m.strength = shear.map(|s| {
        Box::new(VonMises::new(y, s, None).expect("valid von Mises parameters"))
            as Box<dyn StrengthModel>
    });
    m
}

fn al_eos() -> Box<dyn Eos> {
    didymos_physics::materials::lookup("al6061-mg")
        .expect("library entry")
        .eos
        .build()
        .expect("valid EOS")
}

/// A 1-D level on [x0, x1] with `n` cells (blocks of 32), strength fields allocated.
fn line_bc(mats: Vec<MaterialModel>, x0: f64, x1: f64, n: i64, bc: Boundaries<1>) -> Level<1> {
    let geom =
        Geometry::<1>::from_bounds(CoordSys::Cartesian, [x0], [x1], IntVect::new([n])).unwrap();
    let nx = extra_fields(1, false).len();
    Level::new(geom, [32], mats, bc, HydroConfig::default(), nx).unwrap()
}

/// A 2-D level (blocks of 16), strength fields allocated.
fn box2(
    coord: CoordSys,
    hi: [f64; 2],
    n: [i64; 2],
    mats: Vec<MaterialModel>,
    bc: Boundaries<2>,
) -> Level<2> {
    let geom = Geometry::<2>::from_bounds(coord, [0.0, 0.0], hi, IntVect::new(n)).unwrap();
    let nx = extra_fields(2, coord == CoordSys::Axisymmetric).len();
    Level::new(geom, [16, 16], mats, bc, HydroConfig::default(), nx).unwrap()
}

/// Cell deviator component `x` (storage order of `state::stress_components`), Pa: the
/// volume-fraction-weighted sum over the materials, Σ f_m s_m.
fn deviator<const D: usize>(lvl: &Level<D>, b: &BlockState<D>, i: usize, x: usize) -> f64 {
    let (n, nx) = (b.ncell(), lvl.nextra);
    let v: f64 = (0..lvl.nmat()).map(|m| b.vol[m * n + i]).sum();
    (0..lvl.nmat())
        .map(|m| b.vol[m * n + i] / v * b.extra[(m * nx + x) * n + i])
        .sum()
}

/// One cell of a 1-D level.
#[derive(Clone, Copy, Debug)]
struct Sample {
    /// Cell centre, m.
    x: f64,
    /// Velocity, m/s.
    u: f64,
    /// Longitudinal stress σ_xx = −p + s_xx, Pa (tension positive).
    sigma: f64,
    /// Equivalent plastic strain of material 0.
    eps_p: f64,
}

/// Every cell of a 1-D level, in order.
fn samples(lvl: &Level<1>) -> Vec<Sample> {
    let mut out = Vec::new();
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let i = b.index(c);
            let (_, u, p) = lvl.mixture(b, i);
            let eps = b.extra[3 * b.ncell() + i]; // plastic_strain follows s_xx, s_yy, s_zz
            out.push(Sample {
                x: lvl.geom.cell_center(0, c)[0],
                u: u[0],
                sigma: -p + deviator(lvl, b, i, 0),
                eps_p: eps,
            });
        }
    }
    out
}

/// Rightmost position where `f` of the samples falls through `level` (linear interpolation).
fn front(s: &[Sample], f: impl Fn(&Sample) -> f64, level: f64) -> f64 {
    let mut x = f64::NAN;
    for w in s.windows(2) {
        let (a, b) = (f(&w[0]), f(&w[1]));
        if a >= level && b < level {
            x = w[0].x + (a - level) / (a - b) * (w[1].x - w[0].x);
        }
    }
    x
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------------------------------------
// 1. Elastic pulse
// ---------------------------------------------------------------------------------------------

/// A Gaussian velocity pulse (1 m/s, width 1.5 mm) at rest density in Al on a 1-D line,
/// dx = 0.1 mm. It splits into two halves moving apart at the wave speed. Returns the speed of
/// the right half (the displacement of its u-weighted centroid over x > 0 between 2 µs and
/// 5 µs, once the halves have separated) and its impedance −∫σ_xx dx / ∫u dx at 5 µs.
fn pulse(shear: Option<ShearModulus>) -> (f64, f64) {
    let (n, half) = (1024i64, 0.0512);
    let dx = 2.0 * half / n as f64;
    let (u0, w) = (1.0, 1.5e-3);
    let mut lvl = line_bc(
        vec![al(shear, Y_ELASTIC)],
        -half,
        half,
        n,
        Boundaries::all(Boundary::Outflow),
    );
    lvl.paint(0, RHO0, 0.0, [0.0; 3], &|_, _| 1.0);
    for k in 0..n {
        let xl = -half + k as f64 * dx;
        let x = xl + 0.5 * dx;
        let u = u0 * (-0.5 * (x / w).powi(2)).exp();
        if u < 1e-12 {
            continue;
        }
        lvl.paint(0, RHO0, 0.0, [u, 0.0, 0.0], &move |lo, _| {
            if (lo[0] - xl).abs() < 0.25 * dx {
                1.0
            } else {
                0.0
            }
        });
    }
    let right = |lvl: &Level<1>| {
        let s = samples(lvl);
        let r = s.iter().filter(|c| c.x > 0.0);
        let (mut xu, mut su, mut ss) = (0.0, 0.0, 0.0);
        for c in r {
            xu += c.x * c.u;
            su += c.u;
            ss += c.sigma;
        }
        (xu / su, -ss / su)
    };
    let (t1, t2) = (2e-6, 5e-6);
    run_to(&mut lvl, t1);
    let (x1, _) = right(&lvl);
    run_to(&mut lvl, t2);
    let (x2, z) = right(&lvl);
    // Elastic throughout (or no strength at all): not a joule of plastic work.
    assert_eq!(
        lvl.budget.plastic_work, 0.0,
        "plastic work in an elastic pulse"
    );
    ((x2 - x1) / (t2 - t1), z)
}

// Elastic (Y = 1e15 Pa, G from ν = 0.33 and K = ρ0c0² = 73.65 GPa at rest: G = 28.24 GPa):
// the pulse travels at c_L = √((K + 4G/3)/ρ0) = 6417.2 m/s (linear elasticity, uniaxial
// strain; Landau & Lifshitz §22), within 1 % (the requirement of the strength issue), and its
// impedance −σ_xx/u = ρ0 c_L (characteristic relation of a simple wave) within 2 %. Without
// strength the same pulse travels at the bulk speed c0 = 5220 m/s (1 %) with impedance ρ0 c0
// (2 %); c_L/c0 = √(3(1 − ν)/(1 + ν)) = 1.229, so each check fails on the other's speed. The
// 1 m/s pulse strains the metal by 2e-4, so the change of K along it (dK/dp ≈ 4.5) moves the
// speed by < 0.1 %.
#[test]
fn elastic_pulse_travels_at_the_longitudinal_speed() {
    let (k, g) = (k0(), g0());
    let c_l = ((k + 4.0 * g / 3.0) / RHO0).sqrt();
    let (c_num, z_num) = pulse(Some(ShearModulus::PoissonRatio(NU)));
    println!(
        "elastic: speed {c_num:.1} m/s (c_L {c_l:.1}, {:+.3} %), impedance {:.4e} (ρ0 c_L {:.4e}, \
         {:+.3} %)",
        100.0 * (c_num / c_l - 1.0),
        z_num,
        RHO0 * c_l,
        100.0 * (z_num / (RHO0 * c_l) - 1.0)
    );
    let (c_f, z_f) = pulse(None);
    println!(
        "fluid: speed {c_f:.1} m/s (c0 {C0:.1}, {:+.3} %), impedance {:.4e} (ρ0 c0 {:.4e}, \
         {:+.3} %)",
        100.0 * (c_f / C0 - 1.0),
        z_f,
        RHO0 * C0,
        100.0 * (z_f / (RHO0 * C0) - 1.0)
    );
    assert!(
        rel(c_num, c_l) < 0.01,
        "elastic pulse speed {c_num} vs {c_l}"
    );
    assert!(rel(z_num, RHO0 * c_l) < 0.02, "elastic impedance {z_num}");
    assert!(rel(c_f, C0) < 0.01, "fluid pulse speed {c_f} vs {C0}");
    assert!(rel(z_f, RHO0 * C0) < 0.02, "fluid impedance {z_f}");
}

// ---------------------------------------------------------------------------------------------
// 2. Elastic–plastic piston
// ---------------------------------------------------------------------------------------------

/// The exact two-wave solution of a piston driven at `up` (m/s) into material at rest
/// (ρ0, e = 0, p = 0, s = 0), uniaxial strain, in the frame of the undisturbed material.
#[derive(Debug)]
struct Piston {
    /// Longitudinal stress −σ_xx behind the elastic precursor (the HEL), Pa.
    sigma_hel: f64,
    /// Particle velocity behind the precursor, m/s.
    u_e: f64,
    /// Precursor speed, m/s.
    us_e: f64,
    /// Longitudinal stress −σ_xx behind the plastic wave, Pa.
    sigma_f: f64,
    /// Plastic wave speed, m/s (relative to the undisturbed material).
    us_p: f64,
    /// Equivalent plastic strain behind the plastic wave.
    eps_p: f64,
}

/// Rankine–Hugoniot energy jump e_b = e_a + ½(P_a + P_b)(1/ρ_a − 1/ρ_b) with P = p − s_xx,
/// solved for e_b at density ρ_b and deviator `s_b` by fixed point (contraction factor
/// ½ρ0Γ0Δv ≈ 1e-2 here). Returns (e_b, P_b).
fn rh_energy(eos: &dyn Eos, ra: f64, ea: f64, pa: f64, rb: f64, s_b: f64) -> (f64, f64) {
    let dv = 1.0 / ra - 1.0 / rb;
    let mut e = ea;
    for _ in 0..100 {
        let pb = eos.pressure(rb, e) - s_b;
        e = ea + 0.5 * (pa + pb) * dv;
    }
    (e, eos.pressure(rb, e) - s_b)
}

/// Exact piston solution for the Mie–Grüneisen EOS `eos`, constant shear modulus `g` (Pa) and
/// yield stress `y` (Pa, equivalent convention).
///
/// Elastic precursor: in uniaxial strain the hypoelastic law gives ṡ_xx = (4/3)G D_xx with
/// D_xx = −ρ̇/ρ, so s_xx = −(4/3)G ln(ρ/ρ0) for any loading path; √(3J2) = (3/2)|s_xx| reaches
/// Y at ln(ρ_e/ρ0) = Y/(2G), s_xx = −2Y/3. The jump from rest to ρ_e obeys mass, momentum
/// (P = ρ0 U u) and energy (e = ½ P (1/ρ0 − 1/ρ)) conservation, so u_e = √(P_e(1/ρ0 − 1/ρ_e)),
/// U_e = u_e/(1 − ρ0/ρ_e). In the small-strain limit P_e → Y(1 − ν)/(1 − 2ν) and U_e → c_L.
///
/// Plastic wave: the deviator stays on the yield surface, s_xx = −2Y/3; the jump from the
/// precursor state to ρ_f has mass flux j with j² = (P_f − P_e)/(1/ρ_e − 1/ρ_f) and
/// u_f − u_e = j (1/ρ_e − 1/ρ_f); ρ_f is found by bisection for u_f = u_p, and
/// U_p = u_e + j/ρ_e. Behind it ε̄_p = (2/3) ln(ρ_f/ρ0) − Y/(3G) (uniaxial strain,
/// monotonic loading: the deviatoric strain (2/3)ε less the elastic part Y/(3G)).
fn piston_exact(eos: &dyn Eos, g: f64, y: f64, up: f64) -> Piston {
    let rho_e = RHO0 * (y / (2.0 * g)).exp();
    let s_y = -2.0 * y / 3.0;
    let (e_e, p_e) = rh_energy(eos, RHO0, 0.0, 0.0, rho_e, s_y);
    let u_e = (p_e * (1.0 / RHO0 - 1.0 / rho_e)).sqrt();
    let us_e = u_e / (1.0 - RHO0 / rho_e);
    let jump = |rf: f64| {
        let (_, pf) = rh_energy(eos, rho_e, e_e, p_e, rf, s_y);
        let dv = 1.0 / rho_e - 1.0 / rf;
        let j = ((pf - p_e) / dv).sqrt();
        (u_e + j * dv, pf, j)
    };
    let (mut lo, mut hi) = (rho_e * (1.0 + 1e-12), 1.5 * rho_e);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if jump(mid).0 < up {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let rho_f = 0.5 * (lo + hi);
    let (_, sigma_f, j) = jump(rho_f);
    Piston {
        sigma_hel: p_e,
        u_e,
        us_e,
        sigma_f,
        us_p: u_e + j / rho_e,
        eps_p: 2.0 / 3.0 * (rho_f / RHO0).ln() - y / (3.0 * g),
    }
}

// Al-6061 (Mie–Grüneisen, Stickle et al. 2020 Table 2), Y = 275 MPa, G = 28.24 GPa (from
// ν = 0.33 and K = ρ0c0², held constant so the yield strain is fixed), moving at 100 m/s onto a
// rigid reflecting wall: in the wall frame a piston at u_p = 100 m/s (Udaykumar et al. 2003,
// J. Comput. Phys. 186, 136; ExactPack `ep_piston`). Fresh material flows in at the far side.
//
// Exact (Rankine–Hugoniot of the same EOS with the deviator at yield, `piston_exact`, computed
// independently of the scheme): HEL 546.7 MPa (small-strain limit Y(1 − ν)/(1 − 2ν) =
// 541.9 MPa), u_e = 31.34 m/s, U_e = 6453 m/s; plateau 1548 MPa, U_p = 5401 m/s, ε̄_p = 8.58e-3.
// (The linear small-strain theory gives 1511 MPa and c0 = 5220 m/s for the plastic wave: 2.5 %
// and 3.5 % off, outside the tolerance, hence the nonlinear jump.)
//
// Tolerances: HEL and the small-strain HEL 2 % (the strength issue's requirement), plateau
// and plastic wave speed 2 % (same), precursor speed 1 % (as for the elastic pulse), particle
// velocity behind the precursor 2 %, plastic strain behind the plastic wave 2 %. Speeds are front
// displacements between 3 µs and 6 µs (the steady smeared profile and the start-up at the wall
// cancel); plateaus are averages over the middle half of each region at 6 µs.
#[test]
fn elastic_plastic_piston() {
    let (g, up) = (g0(), 100.0);
    let eos = al_eos();
    let ex = piston_exact(eos.as_ref(), g, Y_AL, up);
    let hel_linear = Y_AL * (1.0 - NU) / (1.0 - 2.0 * NU);
    println!("exact: {ex:?}; small-strain HEL {hel_linear:.4e}");
    assert!(ex.us_p < ex.us_e, "two-wave structure");

    let (n, len) = (1024i64, 0.0512);
    let inflow = Boundary::Inflow(InflowState {
        material: 0,
        density: RHO0,
        energy: 0.0,
        velocity: [-up, 0.0, 0.0],
    });
    let mut lvl = line_bc(
        vec![al(Some(ShearModulus::Constant(g)), Y_AL)],
        0.0,
        len,
        n,
        Boundaries {
            lo: [Boundary::Reflecting],
            hi: [inflow],
        },
    );
    lvl.paint(0, RHO0, 0.0, [-up, 0.0, 0.0], &|_, _| 1.0);
    let fronts = |s: &[Sample]| {
        (
            front(s, |c| -c.sigma, 0.5 * ex.sigma_hel),
            front(s, |c| -c.sigma, 0.5 * (ex.sigma_hel + ex.sigma_f)),
        )
    };
    let (t1, t2) = (3e-6, 6e-6);
    run_to(&mut lvl, t1);
    let (xe1, xp1) = fronts(&samples(&lvl));
    run_to(&mut lvl, t2);
    let s = samples(&lvl);
    // The plastic work the sweep counts against Σ Y ε̄_p V over the cells (constant Y: the
    // work density is Y ε̄_p; the plateau's density is constant, so the volumes at which the
    // work was done are the present ones, to the front's smearing): within 3 %. Measured:
    // 7.547e4 against 7.501e4 J/m² (0.6 %).
    let mut w_cells = 0.0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let i = b.index(c);
            w_cells += Y_AL * b.extra[3 * b.ncell() + i] * b.vol[i];
        }
    }
    let w = lvl.budget.plastic_work;
    println!("plastic work {w:.6e} J/m², Σ Y ε_p V {w_cells:.6e} J/m²");
    assert!(
        w > 0.0 && (w - w_cells).abs() < 0.03 * w,
        "{w} vs {w_cells}"
    );
    let (xe2, xp2) = fronts(&s);
    let us_e = (xe2 - xe1) / (t2 - t1) + up;
    let us_p = (xp2 - xp1) / (t2 - t1) + up;
    let mean = |a: f64, b: f64, f: &dyn Fn(&Sample) -> f64| {
        let v: Vec<f64> = s.iter().filter(|c| c.x > a && c.x < b).map(f).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (a, b) = (xp2 + 0.25 * (xe2 - xp2), xp2 + 0.75 * (xe2 - xp2));
    let hel = mean(a, b, &|c| -c.sigma);
    let u_e = mean(a, b, &|c| c.u) + up;
    let plateau = mean(0.25 * xp2, 0.75 * xp2, &|c| -c.sigma);
    let eps_p = mean(0.25 * xp2, 0.75 * xp2, &|c| c.eps_p);
    println!(
        "HEL {:.2} MPa ({:+.2} %; small-strain {:+.2} %), u_e {u_e:.2} m/s ({:+.2} %), \
         U_e {us_e:.1} m/s ({:+.2} %)",
        hel / 1e6,
        100.0 * (hel / ex.sigma_hel - 1.0),
        100.0 * (hel / hel_linear - 1.0),
        100.0 * (u_e / ex.u_e - 1.0),
        100.0 * (us_e / ex.us_e - 1.0)
    );
    println!(
        "plateau {:.2} MPa ({:+.2} %), U_p {us_p:.1} m/s ({:+.2} %), eps_p {eps_p:.4e} ({:+.2} %)",
        plateau / 1e6,
        100.0 * (plateau / ex.sigma_f - 1.0),
        100.0 * (us_p / ex.us_p - 1.0),
        100.0 * (eps_p / ex.eps_p - 1.0)
    );
    assert!(rel(hel, ex.sigma_hel) < 0.02, "HEL {hel}");
    assert!(rel(hel, hel_linear) < 0.02, "HEL vs small strain {hel}");
    assert!(rel(u_e, ex.u_e) < 0.02, "precursor velocity {u_e}");
    assert!(rel(us_e, ex.us_e) < 0.01, "precursor speed {us_e}");
    assert!(rel(plateau, ex.sigma_f) < 0.02, "plateau {plateau}");
    assert!(rel(us_p, ex.us_p) < 0.02, "plastic wave speed {us_p}");
    assert!(rel(eps_p, ex.eps_p) < 0.02, "plastic strain {eps_p}");
}

// ---------------------------------------------------------------------------------------------
// 3. Hoop strain in r–z
// ---------------------------------------------------------------------------------------------

/// r-weighted centroid of the radial interval [a, b], m.
fn centroid_r(a: f64, b: f64) -> f64 {
    2.0 / 3.0 * (a * a + a * b + b * b) / (a + b)
}

// Elastic Al (G = 28.24 GPa constant, Y = 1e15 Pa) in r–z with u_r = α r, u_z = 0, uniform in z
// (α = 400 s⁻¹, r ∈ [0, 0.1] m, 128 cells; z periodic; axis reflecting; outflow at r = 0.1).
// The stress stays uniform (σ_rr = σ_θθ), so ∂σ_rr/∂r + (σ_rr − σ_θθ)/r = 0: every parcel
// keeps its velocity, u_r = α r/(1 + αt), and D_rr = D_θθ = u_r/r = α/(1 + αt), D_zz = 0. The
// hypoelastic stress is then s = 2G dev(ε) with ε = diag(ε, 0, ε) in (r, z, θ), ε = ln(1 + αt):
// s_rr = s_θθ = (2/3)Gε, s_zz = −(4/3)Gε, s_rz = 0 (dev diag(ε, 0, ε) = ε diag(1/3, −2/3, 1/3)).
// At t = 5 µs (αt = 2e-3): s_rr = 37.6 MPa. The outer edge disturbs the field within
// c_L t = 32 mm of it; cells with r < 0.06 m (including the axis cells) are compared.
// Tolerances (the strength issue's 2 %): each deviator component within 2 % of the exact s_rr,
// and the cell velocity (the mass average, α r̄/(1 + αt) at the r-weighted centroid r̄) within
// 2 % of the exact one. Without the hoop rate the deviator would be s_rr = (4/3)Gε,
// s_θθ = −(2/3)Gε; a hoop rate taken at the r-weighted centroid instead of the cell's mid
// radius is 25 % low in the axis cell; a hoop force −σ_θθ ΔA taken at another time level than
// the face stresses leaves a net force ∝ (cΔt/r)² per step in a uniform stress field. Each of
// these fails the bounds.
#[test]
fn rz_hoop_strain_uniform_radial_expansion() {
    let (nr, r_max, alpha, t_end) = (128i64, 0.1, 400.0, 5e-6);
    let g = g0();
    let dr = r_max / nr as f64;
    let mut lvl = box2(
        CoordSys::Axisymmetric,
        [r_max, 16.0 * dr],
        [nr, 16],
        vec![al(Some(ShearModulus::Constant(g)), Y_ELASTIC)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Outflow, Boundary::Periodic],
        },
    );
    for k in 0..nr {
        let (a, b) = (k as f64 * dr, (k + 1) as f64 * dr);
        let u = alpha * centroid_r(a, b);
        lvl.paint(0, RHO0, 0.0, [u, 0.0, 0.0], &move |lo, _| {
            if (lo[0] - a).abs() < 0.25 * dr {
                1.0
            } else {
                0.0
            }
        });
    }
    run_to(&mut lvl, t_end);
    let eps = (1.0 + alpha * t_end).ln();
    let want = [
        2.0 / 3.0 * g * eps,
        -4.0 / 3.0 * g * eps,
        0.0,
        2.0 / 3.0 * g * eps,
    ];
    let scale = want[0];
    let names = ["s_rr", "s_zz", "s_rz", "s_tt"];
    let (mut worst, mut axis, mut du) = ([0.0f64; 4], [0.0f64; 4], 0.0f64);
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let r = lvl.geom.cell_center(0, c)[0];
            if r > 0.06 {
                continue;
            }
            let i = b.index(c);
            let (a, bb) = (c.0[0] as f64 * dr, (c.0[0] + 1) as f64 * dr);
            let u_exact = alpha * centroid_r(a, bb) / (1.0 + alpha * t_end);
            du = du.max((lvl.mixture(b, i).1[0] / u_exact - 1.0).abs());
            for x in 0..4 {
                let err = (deviator(&lvl, b, i, x) - want[x]).abs() / scale;
                worst[x] = worst[x].max(err);
                if c.0[0] == 0 {
                    axis[x] = axis[x].max(err);
                }
            }
        }
    }
    let show = |v: &[f64; 4]| {
        names
            .iter()
            .zip(v)
            .map(|(n, e)| format!("{n} {e:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "exact s_rr = s_tt = {:.4e} Pa, s_zz = {:.4e} Pa; max error / s_rr for r < 0.06 m: {}; \
         axis cells: {}; max velocity error {du:.3e}",
        want[0],
        want[1],
        show(&worst),
        show(&axis)
    );
    for x in 0..4 {
        assert!(
            worst[x] < 0.02,
            "{}: error {:.3e} of s_rr",
            names[x],
            worst[x]
        );
    }
    assert!(du < 0.02, "velocity error {du:.3e}");
}

// ---------------------------------------------------------------------------------------------
// 4. Conservation and determinism
// ---------------------------------------------------------------------------------------------

/// Relative changes (mass per material worst, momentum per axis relative to Σm · `v_scale`,
/// total energy) between two totals.
fn drift(
    t0: &didymos_physics::hydro::Totals,
    t1: &didymos_physics::hydro::Totals,
    v: f64,
) -> [f64; 3] {
    let dm = t0
        .mass
        .iter()
        .zip(&t1.mass)
        .filter(|(a, _)| **a > 0.0)
        .map(|(a, b)| (a - b).abs() / a)
        .fold(0.0f64, f64::max);
    let p_scale = t0.mass.iter().sum::<f64>() * v;
    let dp = t0
        .momentum
        .iter()
        .zip(&t1.momentum)
        .map(|(a, b)| (a - b).abs() / p_scale)
        .fold(0.0f64, f64::max);
    let de = (t1.energy() - t0.energy()).abs() / t0.energy().abs();
    [dm, dp, de]
}

/// 1-D periodic Al line (20 mm, 256 cells): the left half at +100 m/s, the right half at
/// −100 m/s: the halves collide at the centre (compression past yield, Y = 275 MPa) and pull
/// apart across the periodic seam (tension past yield).
fn collision_1d() -> Level<1> {
    let g = g0();
    let mut lvl = line_bc(
        vec![al(Some(ShearModulus::Constant(g)), Y_AL)],
        0.0,
        0.02,
        256,
        Boundaries::all(Boundary::Periodic),
    );
    lvl.paint(0, RHO0, 0.0, [100.0, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, 0.0, 0.01)
    });
    lvl.paint(0, RHO0, 0.0, [-100.0, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, 0.01, 0.02)
    });
    lvl
}

/// 2-D planar periodic box (20 mm, 32²): an Al matrix at rest and an Al disk (a second
/// material, so mixed cells carry two deviators) moving at (100, 50) m/s: shear at its rim,
/// plane-strain out-of-plane stress, yield.
fn shear_box_2d() -> Level<2> {
    let g = g0();
    let mut lvl = box2(
        CoordSys::Cartesian,
        [0.02, 0.02],
        [32, 32],
        vec![
            al(Some(ShearModulus::Constant(g)), Y_AL),
            al(Some(ShearModulus::PoissonRatio(NU)), Y_AL),
        ],
        Boundaries::all(Boundary::Periodic),
    );
    lvl.paint(0, RHO0, 0.0, [0.0; 3], &|_, _| 1.0);
    lvl.paint(1, RHO0, 0.0, [100.0, 50.0, 0.0], &disk([0.01, 0.01], 0.005));
    lvl
}

/// r–z box (20 mm × 20 mm, 32²): reflecting axis and outer wall, periodic in z; an Al
/// inclusion (second material) on the axis moving along it at 100 m/s through an Al matrix
/// at rest: r–z shear, hoop stress, yield.
fn inclusion_rz() -> Level<2> {
    let g = g0();
    let mut lvl = box2(
        CoordSys::Axisymmetric,
        [0.02, 0.02],
        [32, 32],
        vec![
            al(Some(ShearModulus::Constant(g)), Y_AL),
            al(Some(ShearModulus::PoissonRatio(NU)), Y_AL),
        ],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [Boundary::Reflecting, Boundary::Periodic],
        },
    );
    lvl.paint(0, RHO0, 0.0, [0.0; 3], &|_, _| 1.0);
    lvl.paint(1, RHO0, 0.0, [0.0, 100.0, 0.0], &disk([0.0, 0.01], 0.006));
    lvl
}

fn advance_cycles<const D: usize>(lvl: &mut Level<D>, cycles: usize) {
    lvl.fill_ghosts();
    for _ in 0..cycles {
        lvl.advance(f64::INFINITY).unwrap();
    }
}

/// Largest equivalent stress √(3 J2) over the cells of a 1-D level, Pa (uniaxial layout:
/// s_xx, s_yy, s_zz), to show the run went past yield.
fn peak_equivalent_1d(lvl: &Level<1>) -> f64 {
    let mut peak = 0.0f64;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let i = b.index(c);
            let s: Vec<f64> = (0..3).map(|x| deviator(lvl, b, i, x)).collect();
            let j2 = ((s[0] - s[1]).powi(2) + (s[1] - s[2]).powi(2) + (s[2] - s[0]).powi(2)) / 6.0;
            peak = peak.max((3.0 * j2).sqrt());
        }
    }
    peak
}

/// Largest equivalent plastic strain over the cells and materials of a level.
fn peak_plastic_strain<const D: usize>(lvl: &Level<D>, nstress: usize) -> f64 {
    let mut peak = 0.0f64;
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            for m in 0..lvl.nmat() {
                peak = peak.max(b.extra[(m * lvl.nextra + nstress) * n + i]);
            }
        }
    }
    peak
}

// Closed domains with strength on (periodic 1-D line; periodic planar box; r–z box with
// reflecting walls, periodic in z): per-material mass, momentum (every axis in the periodic
// cases; z in r–z, where r-momentum has the hoop source) and total energy conserved to 1e-12
// relative over several hundred cycles (the scheme updates each conserved quantity by
// antisymmetric face fluxes, with the stress in the momentum and energy fluxes; the bound
// leaves room for round-off accumulation only, as in hydro_2d.rs). Each run must also yield
// (ε̄_p > 0), so the plastic return is inside the budget.
#[test]
fn strength_keeps_conservation() {
    let mut l1 = collision_1d();
    advance_cycles(&mut l1, 0);
    let t0 = l1.totals();
    advance_cycles(&mut l1, 600);
    let d1 = drift(&t0, &l1.totals(), 100.0);
    let (eq1, ep1) = (peak_equivalent_1d(&l1), peak_plastic_strain(&l1, 3));
    println!(
        "1-D collision, t = {:.3e} s: mass {:.2e}, momentum {:.2e}, energy {:.2e}; \
         peak sqrt(3 J2) {:.1} MPa, peak eps_p {ep1:.3e}",
        l1.time,
        d1[0],
        d1[1],
        d1[2],
        eq1 / 1e6
    );

    let mut l2 = shear_box_2d();
    advance_cycles(&mut l2, 0);
    let t0 = l2.totals();
    advance_cycles(&mut l2, 300);
    let d2 = drift(&t0, &l2.totals(), 100.0);
    let ep2 = peak_plastic_strain(&l2, 4);
    println!(
        "2-D shear box, t = {:.3e} s: mass {:.2e}, momentum {:.2e}, energy {:.2e}; \
         peak eps_p {ep2:.3e}",
        l2.time, d2[0], d2[1], d2[2]
    );

    let mut l3 = inclusion_rz();
    advance_cycles(&mut l3, 0);
    let t0 = l3.totals();
    advance_cycles(&mut l3, 300);
    let t1 = l3.totals();
    let mut d3 = drift(&t0, &t1, 100.0);
    // Only the z momentum is conserved in r–z.
    d3[1] = (t1.momentum[1] - t0.momentum[1]).abs() / (t0.mass.iter().sum::<f64>() * 100.0);
    let ep3 = peak_plastic_strain(&l3, 4);
    println!(
        "r–z inclusion, t = {:.3e} s: mass {:.2e}, z momentum {:.2e}, energy {:.2e}; \
         peak eps_p {ep3:.3e}",
        l3.time, d3[0], d3[1], d3[2]
    );

    for (name, d, ep) in [("1-D", d1, ep1), ("2-D", d2, ep2), ("r–z", d3, ep3)] {
        assert!(d[0] < 1e-12, "{name} mass {:e}", d[0]);
        assert!(d[1] < 1e-12, "{name} momentum {:e}", d[1]);
        assert!(d[2] < 1e-12, "{name} energy {:e}", d[2]);
        assert!(ep > 0.0, "{name}: the run must go past yield");
    }
    assert!(eq1 > 0.99 * Y_AL, "1-D collision must reach yield: {eq1}");
}

// The r–z and planar set-ups above give bitwise identical state (every per-material field,
// the history fields included) and time on 1 and 2 threads (every reduction is in block order).
#[test]
fn strength_bitwise_identical_across_thread_counts() {
    fn bits<const D: usize>(lvl: &Level<D>) -> Vec<u64> {
        let mut v = vec![lvl.time.to_bits()];
        for b in &lvl.blocks {
            v.extend(
                b.mass
                    .iter()
                    .chain(&b.ie)
                    .chain(&b.vol)
                    .chain(&b.mom)
                    .chain(&b.extra)
                    .map(|x| x.to_bits()),
            );
        }
        v
    }
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut a = inclusion_rz();
            advance_cycles(&mut a, 60);
            let mut b = shear_box_2d();
            advance_cycles(&mut b, 60);
            (bits(&a), bits(&b))
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one.0 == two.0, "r–z: 1 and 2 threads differ");
    assert!(one.1 == two.1, "planar: 1 and 2 threads differ");
}

/// Velocity (m/s) of the cell of a 1-D level whose interval contains `x` (m), and the density
/// of material `m` there (kg/m³).
fn cell_at(lvl: &Level<1>, x: f64, m: usize) -> (f64, f64) {
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let ctr = lvl.geom.cell_center(0, c)[0];
            let h = lvl.geom.cell_size(0)[0];
            if (x - ctr).abs() <= 0.5 * h {
                let i = b.index(c);
                let (_, u, _) = lvl.mixture(b, i);
                let k = m * n + i;
                return (u[0], b.mass[k] / b.vol[k]);
            }
        }
    }
    panic!("no cell at {x}");
}

/// The reflected-pulse problem of the two tests below: Al-6061 with von Mises strength
/// (Y = 275 MPa, ν = 0.33, tensile strength `tensile` Pa, `None`: the model's default) on
/// [0, 1.0025] cm, its surface in the middle of a cell shared with the 100 µbar background
/// gas; a velocity of 20 m/s on [0.2, 0.4] cm splits into two elastic pulses of 10 m/s and
/// ρ0 c_L · 10 m/s = 0.17 GPa, the right one reflecting at the surface. Returns the surface
/// cell's peak velocity while the pulse reflects, its velocity after the pulse has gone back
/// (m/s) and the density of the solid in it then (kg/m³).
fn reflected_pulse(tensile: Option<f64>) -> (f64, f64, f64) {
    let (n, x1, surface, up) = (384i64, 2e-2, 1.0025e-2, 20.0);
    let gas = library("background-gas", 4.0 / 3.0, true);
    let mut solid = library("al6061-mg", 1.37, false);
    let spec = StrengthSpec::VonMises(VonMisesParams {
        yield_stress: Y_AL,
        poisson_ratio: Some(NU),
        shear_modulus: None,
        yield_convention: YieldConvention::Equivalent,
        melt: None,
        tensile_strength: tensile,
    });
    solid.strength = Some(spec.build().expect("valid von Mises parameters"));
    let mut lvl = line_bc(
        vec![solid, gas],
        0.0,
        x1,
        n,
        Boundaries::all(Boundary::Outflow),
    );
    let g_eos = &lvl.materials[1].eos;
    let (rho_g, e_g) = (g_eos.reference_density(), g_eos.reference_energy());
    lvl.paint(1, rho_g, e_g, [0.0; 3], &|_, _| 1.0);
    lvl.paint(0, RHO0, 0.0, [0.0; 3], &|lo, hi| {
        overlap(lo, hi, 0.0, surface)
    });
    lvl.paint(0, RHO0, 0.0, [up, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, 0.2e-2, 0.4e-2)
    });
    let c_l = ((k0() + 4.0 * g0() / 3.0) / RHO0).sqrt();
    // The right pulse's front reaches the surface at (surface − 0.4 cm)/c_L, its tail at
    // (surface − 0.2 cm)/c_L; sample the surface in between, then well after.
    let (t_front, t_tail) = ((surface - 0.4e-2) / c_l, (surface - 0.2e-2) / c_l);
    let mut peak = 0.0f64;
    let mut t = t_front;
    while t < t_tail {
        run_to(&mut lvl, t);
        peak = peak.max(cell_at(&lvl, surface, 0).0);
        t += 0.05 * (t_tail - t_front);
    }
    run_to(&mut lvl, t_tail + 0.3e-2 / c_l);
    let (u_after, rho_after) = cell_at(&lvl, surface, 0);
    println!(
        "tensile strength {tensile:?}: c_L {c_l:.1} m/s; surface peak {peak:.3} m/s, after \
         {u_after:.4} m/s, solid density {rho_after:.2} kg/m³"
    );
    (peak, u_after, rho_after)
}

// A free surface holds the tension of a reflected pulse (tensile strength of a strength-bearing
// solid in a cell shared with the fill, decision note 0019; by default von Mises holds Y).
// Exactly (linear elasticity), the surface moves at twice the pulse's velocity, 20 m/s, while
// the pulse reflects, and stops when the pulse has gone back as a tension of the same
// amplitude (0.17 GPa, below Y, so nothing fails). If the shared cell could not pull, the
// surface layer would leave at 20 m/s and the solid in it stretch without end. Bars (from the
// smearing of the pulse's edges over ~10 cells of 52 µm): peak within 5 % of 20 m/s; after the
// pulse, |u| ≤ 1 m/s and the solid in the surface cell within 0.1 % of ρ0.
#[test]
fn a_free_surface_holds_the_tension_of_a_reflected_pulse() {
    let up = 20.0;
    let (peak, u_after, rho_after) = reflected_pulse(None);
    assert!((peak - up).abs() <= 0.05 * up, "peak {peak}");
    assert!(u_after.abs() <= 1.0, "after {u_after}");
    assert!((rho_after - RHO0).abs() <= 1e-3 * RHO0, "{rho_after}");
}

// The same pulse with the deck's `tensile_strength = "0 Pa"`: the surface cell cannot pull,
// so it keeps the 20 m/s (twice the pulse's particle velocity) it has when the pulse has
// reflected, as a strengthless material's does: the key reaches the hydro. Bar: within 5 %
// of 20 m/s after the pulse (the bound of the peak above), where the default holds it at rest.
#[test]
fn a_free_surface_without_tensile_strength_separates() {
    let up = 20.0;
    let (_, u_after, _) = reflected_pulse(Some(0.0));
    assert!((u_after - up).abs() <= 0.05 * up, "after {u_after}");
}

// The mixed-cell yield switch (`hydro.mixed_cell_yield`, decision note 0021). A uniform
// mixture of Al-6061 with von Mises strength (Y = 275 MPa) and background gas, at rest, its
// aluminium deviator set to a uniaxial state of equivalent stress q0 (s_xx = −2q0/3,
// s_yy = s_zz = q0/3). With no strain the trial is the state itself; the return then gives,
// exactly: averaged over all materials, the aluminium back on its own yield surface (√(3J2) =
// Y); averaged over the strength-bearing material only, its limit is Y/max(φ, ½): in a
// half-aluminium cell 2Y, so a state at 1.5 Y stays; in a quarter-aluminium cell also 2Y (the
// bound; Y/φ would be 4Y), so a state at 3 Y returns to 2 Y. Bars 1e-12 relative (round-off of
// the return's scaling and of the traceless projection).
#[test]
fn mixed_cell_yield_averaging_switch() {
    for (phi, q0, averaging, want) in [
        (0.5, 1.5 * Y_AL, YieldAveraging::AllMaterials, Y_AL),
        (0.5, 1.5 * Y_AL, YieldAveraging::StrengthBearing, 1.5 * Y_AL),
        (0.25, 3.0 * Y_AL, YieldAveraging::AllMaterials, Y_AL),
        (
            0.25,
            3.0 * Y_AL,
            YieldAveraging::StrengthBearing,
            2.0 * Y_AL,
        ),
    ] {
        let gas = library("background-gas", 4.0 / 3.0, true);
        let mut lvl = line_bc(
            vec![al(Some(ShearModulus::PoissonRatio(NU)), Y_AL), gas],
            0.0,
            1e-2,
            32,
            Boundaries::all(Boundary::Outflow),
        );
        lvl.config.sweep.mixed_cell_yield = averaging;
        let g_eos = &lvl.materials[1].eos;
        let (rho_g, e_g) = (g_eos.reference_density(), g_eos.reference_energy());
        lvl.paint(1, rho_g, e_g, [0.0; 3], &|_, _| 1.0);
        lvl.paint(0, RHO0, 0.0, [0.0; 3], &move |_, _| phi);
        for b in lvl.blocks.iter_mut() {
            let nc = b.ncell();
            for c in b.interior.cells() {
                let i = b.index(c);
                for (q, v) in [-2.0 * q0 / 3.0, q0 / 3.0, q0 / 3.0].iter().enumerate() {
                    b.extra[q * nc + i] = *v;
                }
            }
        }
        lvl.fill_ghosts();
        lvl.step(1e-9).unwrap();
        let mut worst = 0.0f64;
        for b in &lvl.blocks {
            let nc = b.ncell();
            for c in b.interior.cells() {
                let i = b.index(c);
                let s: Vec<f64> = (0..3).map(|q| b.extra[q * nc + i]).collect();
                let q = (1.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2])).sqrt();
                worst = worst.max((q / want - 1.0).abs());
            }
        }
        println!("{averaging:?}, φ = {phi}: equivalent stress within {worst:.2e} of {want:.4e} Pa");
        assert!(worst < 1e-12, "{averaging:?}, φ = {phi}: {worst:e}");
    }
}

//! Tests of the inter-level transfer operators against exact identities, hand-computed values
//! and the round-off bounds proved in the `transfer` module documentation.
//!
//! Tolerances: `u = 2⁻⁵³` (unit round-off), `ε = 2u = f64::EPSILON`. Per coarse cell,
//! `S = max |ρ_f|` and `T = max |ρ_f − ρ_C|` over its children. The proved first-order bounds
//! are, for linear prolongation followed by volume-weighted restriction,
//! `(D+1)·u·S` (planar) and `3u·S + 5u·T` (r–z); they are asserted with a relative slack of
//! `8ε` for the second-order terms. Sums in the tests use Neumaier compensation so that the
//! test's own rounding is `2u` of the sum, which is added to the tolerance where it enters.

use didymos_amr::transfer::{
    coarse_cells_needed, prolong_constant, prolong_constant_extensive, prolong_linear,
    prolong_linear_extensive, prolong_source_box, restrict_average, restrict_sum, Field, FieldMut,
    Limiter, Prolongation, TransferError,
};
use didymos_amr::{CoordSys, Geometry, IndexBox, IntVect};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;
const U: f64 = f64::EPSILON / 2.0;
/// Relative slack for the second-order terms of first-order round-off bounds.
const SLACK: f64 = 1.0 + 8.0 * EPS;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// SplitMix64: a small deterministic generator, so each proptest case is one seed.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Random field values of one of several kinds, times `scale`:
/// 0 signed uniform in [−1, 1); 1 positive in [1, 2) (density-like); 2 positive over three
/// decades; 3 a few distinct values (steps, so limiters act); 4 constant plus 10⁻³ noise.
fn random_values(rng: &mut Rng, n: usize, kind: u8, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let x = rng.unit();
            scale
                * match kind {
                    0 => 2.0 * x - 1.0,
                    1 => 1.0 + x,
                    2 => 10f64.powf(3.0 * x),
                    3 => [0.5, 1.0, 4.0][(x * 3.0) as usize],
                    _ => 1.0 + 1e-3 * x,
                }
        })
        .collect()
}

fn at<const D: usize>(bx: &IndexBox<D>, data: &[f64], c: IntVect<D>) -> f64 {
    data[bx.linear_index(c).expect("cell inside the field's box")]
}

fn children<const D: usize>(c: IntVect<D>) -> impl Iterator<Item = IntVect<D>> {
    IndexBox::new(c * 2, c * 2 + 2).cells()
}

/// Neumaier-compensated sum.
fn neumaier(xs: impl IntoIterator<Item = f64>) -> f64 {
    let (mut s, mut c) = (0.0f64, 0.0f64);
    for x in xs {
        let t = s + x;
        c += if s.abs() >= x.abs() {
            (s - t) + x
        } else {
            (x - t) + s
        };
        s = t;
    }
    s + c
}

fn planar<const D: usize>(lo: [f64; D], dx: [f64; D]) -> Geometry<D> {
    Geometry::new(CoordSys::Cartesian, lo, dx, IntVect::splat(64)).expect("valid test geometry")
}

fn rz(r0: f64, z0: f64, dr: f64, dz: f64) -> Geometry<2> {
    Geometry::new(
        CoordSys::Axisymmetric,
        [r0, z0],
        [dr, dz],
        IntVect([64, 64]),
    )
    .expect("valid test geometry")
}

fn limiter(mc: bool) -> Limiter {
    if mc {
        Limiter::MonotonizedCentral
    } else {
        Limiter::Minmod
    }
}

/// A random test configuration: geometry, fine level, the coarse cells to prolong
/// (`interior`) and a random coarse field over `interior` grown by one.
struct Case<const D: usize> {
    geom: Geometry<D>,
    level: u32,
    interior: IndexBox<D>,
    coarse_box: IndexBox<D>,
    coarse: Vec<f64>,
}

impl<const D: usize> Case<D> {
    fn fine_region(&self) -> IndexBox<D> {
        self.interior.refine(2)
    }

    /// Linear prolongation of the coarse field over the whole fine region.
    fn prolong(&self, lim: Limiter) -> Vec<f64> {
        let fr = self.fine_region();
        let mut fine = vec![f64::NAN; fr.num_cells() as usize];
        let src = Field::new(self.coarse_box, &self.coarse).expect("length matches");
        let mut dst = FieldMut::new(fr, &mut fine).expect("length matches");
        prolong_linear(&self.geom, self.level, lim, src, &mut dst, &fr).expect("valid transfer");
        fine
    }

    /// Volume-weighted restriction of a fine field over the interior.
    fn restrict(&self, fine: &[f64]) -> Vec<f64> {
        let fr = self.fine_region();
        let mut out = vec![f64::NAN; self.interior.num_cells() as usize];
        let src = Field::new(fr, fine).expect("length matches");
        let mut dst = FieldMut::new(self.interior, &mut out).expect("length matches");
        restrict_average(&self.geom, self.level, src, &mut dst, &self.interior)
            .expect("valid transfer");
        out
    }
}

/// Seeds, boxes and value distributions for the random cases.
#[derive(Clone, Debug)]
struct Params {
    seed: u64,
    lo: [i64; 3],
    shape: [i64; 3],
    level: u32,
    kind: u8,
    scale_exp: f64,
    mc: bool,
}

fn arb_params() -> impl Strategy<Value = Params> {
    (
        any::<u64>(),
        proptest::array::uniform3(-4i64..5),
        proptest::array::uniform3(1i64..5),
        1u32..4,
        0u8..5,
        -3.0f64..3.0,
        any::<bool>(),
    )
        .prop_map(|(seed, lo, shape, level, kind, scale_exp, mc)| Params {
            seed,
            lo,
            shape,
            level,
            kind,
            scale_exp,
            mc,
        })
}

fn planar_case<const D: usize>(p: &Params) -> Case<D> {
    let mut rng = Rng(p.seed);
    let lo_phys: [f64; D] = std::array::from_fn(|_| 20.0 * rng.unit() - 10.0);
    let dx: [f64; D] = std::array::from_fn(|_| 10f64.powf(4.0 * rng.unit() - 3.0));
    let geom = planar(lo_phys, dx);
    let interior = IndexBox::with_shape(
        IntVect(std::array::from_fn(|d| p.lo[d])),
        IntVect(std::array::from_fn(|d| p.shape[d])),
    );
    let coarse_box = interior.grow(1);
    let coarse = random_values(
        &mut rng,
        coarse_box.num_cells() as usize,
        p.kind,
        10f64.powf(p.scale_exp),
    );
    Case {
        geom,
        level: p.level,
        interior,
        coarse_box,
        coarse,
    }
}

/// r–z cases: on the axis half of the time (interior starting at radial index 0, so the
/// coarse field includes the mirror ghost cell at negative r), otherwise at least two level-0
/// cells off the axis.
fn rz_case(p: &Params) -> Case<2> {
    let mut rng = Rng(p.seed);
    let dr = 10f64.powf(3.0 * rng.unit() - 2.0);
    let dz = 10f64.powf(3.0 * rng.unit() - 2.0);
    let on_axis = p.seed % 2 == 0;
    let r0 = if on_axis {
        0.0
    } else {
        dr * (2.0 + 200.0 * rng.unit())
    };
    let geom = rz(r0, 10.0 * rng.unit() - 5.0, dr, dz);
    let i0 = if on_axis { 0 } else { p.lo[0].abs() };
    let interior = IndexBox::with_shape(IntVect([i0, p.lo[1]]), IntVect([p.shape[0], p.shape[1]]));
    let coarse_box = interior.grow(1);
    let mut coarse = random_values(
        &mut rng,
        coarse_box.num_cells() as usize,
        p.kind,
        10f64.powf(p.scale_exp),
    );
    if on_axis && p.seed % 4 == 0 {
        // Even reflection across the axis, as a ghost fill would make it.
        for c in coarse_box.cells().filter(|c| c[0] < 0) {
            let v = at(&coarse_box, &coarse, IntVect([-1 - c[0], c[1]]));
            coarse[coarse_box.linear_index(c).expect("in box")] = v;
        }
    }
    Case {
        geom,
        level: p.level,
        interior,
        coarse_box,
        coarse,
    }
}

/// `S` and `T` of the children of `c`.
fn child_scales<const D: usize>(
    fr: &IndexBox<D>,
    fine: &[f64],
    c: IntVect<D>,
    rho: f64,
) -> (f64, f64) {
    children(c).fold((0.0f64, 0.0f64), |(s, t), f| {
        let v = at(fr, fine, f);
        (s.max(v.abs()), t.max((v - rho).abs()))
    })
}

// ---------------------------------------------------------------------------------------------
// Refine then coarsen
// ---------------------------------------------------------------------------------------------

/// Linear prolongation then restriction; returns the largest error over `u·S` and the largest
/// error over the proved bound (must be ≤ 1).
fn roundtrip_linear<const D: usize>(case: &Case<D>, lim: Limiter) -> (f64, f64) {
    let fine = case.prolong(lim);
    let back = case.restrict(&fine);
    let fr = case.fine_region();
    let rz = case.geom.coord() == CoordSys::Axisymmetric;
    let (mut worst_us, mut worst_ratio) = (0.0f64, 0.0f64);
    for c in case.interior.cells() {
        let rho = at(&case.coarse_box, &case.coarse, c);
        let got = at(&case.interior, &back, c);
        let (s, t) = child_scales(&fr, &fine, c, rho);
        // Proved bounds (module docs of `transfer`).
        let bound = if rz {
            3.0 * U * s + 5.0 * U * t
        } else {
            (D as f64 + 1.0) * U * s
        } * SLACK;
        let err = (got - rho).abs();
        if s > 0.0 {
            worst_us = worst_us.max(err / (U * s));
        }
        worst_ratio = worst_ratio.max(if bound > 0.0 {
            err / bound
        } else if err == 0.0 {
            0.0
        } else {
            f64::INFINITY
        });
    }
    (worst_us, worst_ratio)
}

/// Piecewise-constant prolongation then restriction must return the coarse field bit for bit.
fn roundtrip_constant<const D: usize>(case: &Case<D>) -> bool {
    let fr = case.fine_region();
    let mut fine = vec![f64::NAN; fr.num_cells() as usize];
    let src = Field::new(case.coarse_box, &case.coarse).expect("length matches");
    let mut dst = FieldMut::new(fr, &mut fine).expect("length matches");
    prolong_constant(&case.geom, case.level, src, &mut dst, &fr).expect("valid transfer");
    let back = case.restrict(&fine);
    case.interior.cells().all(|c| {
        at(&case.interior, &back, c).to_bits() == at(&case.coarse_box, &case.coarse, c).to_bits()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn constant_prolongation_then_restriction_is_bitwise_identity(p in arb_params()) {
        // Every child holds the parent's value v: planar 2⁻ᴰ·(pairwise sum of 2ᴰ copies of v)
        // = v exactly; r–z σ_small − σ_big = 0 so the mean is ½·2v = v exactly.
        prop_assert!(roundtrip_constant(&planar_case::<1>(&p)));
        prop_assert!(roundtrip_constant(&planar_case::<2>(&p)));
        prop_assert!(roundtrip_constant(&planar_case::<3>(&p)));
        prop_assert!(roundtrip_constant(&rz_case(&p)));
    }

    #[test]
    fn linear_prolongation_then_restriction_returns_coarse_planar(p in arb_params()) {
        // Proved bound (D+1)·u·S: 2u·S, 3u·S, 4u·S (= 2ε·S, "4 ulps") in 1-D, 2-D, 3-D.
        let lim = limiter(p.mc);
        let (_, r1) = roundtrip_linear(&planar_case::<1>(&p), lim);
        let (_, r2) = roundtrip_linear(&planar_case::<2>(&p), lim);
        let (_, r3) = roundtrip_linear(&planar_case::<3>(&p), lim);
        prop_assert!(r1 <= 1.0 && r2 <= 1.0 && r3 <= 1.0, "ratios {} {} {}", r1, r2, r3);
    }

    #[test]
    fn linear_prolongation_then_restriction_returns_coarse_rz(p in arb_params()) {
        // Proved bound 3u·S + 5u·T, including cells on the axis.
        let (_, r) = roundtrip_linear(&rz_case(&p), limiter(p.mc));
        prop_assert!(r <= 1.0, "ratio {}", r);
    }
}

#[test]
fn roundtrip_roundoff_figures() {
    // Deterministic sweep of the same property over 3000 cases per geometry, reporting the
    // largest error in units of u·S. Bounds: planar (D+1) u·S, r–z 3u·S + 5u·T (≤ 13 u·S).
    let mut worst = [0.0f64; 4];
    let mut worst_ratio = 0.0f64;
    for seed in 0..3000u64 {
        let mut rng = Rng(seed ^ 0x5EED);
        let p = Params {
            seed,
            lo: std::array::from_fn(|_| (rng.next_u64() % 9) as i64 - 4),
            shape: std::array::from_fn(|_| 1 + (rng.next_u64() % 4) as i64),
            level: 1 + (seed % 3) as u32,
            kind: (seed % 5) as u8,
            scale_exp: 6.0 * rng.unit() - 3.0,
            mc: seed % 3 != 0,
        };
        let lim = limiter(p.mc);
        let runs = [
            roundtrip_linear(&planar_case::<1>(&p), lim),
            roundtrip_linear(&planar_case::<2>(&p), lim),
            roundtrip_linear(&planar_case::<3>(&p), lim),
            roundtrip_linear(&rz_case(&p), lim),
        ];
        for (w, (us, ratio)) in worst.iter_mut().zip(runs) {
            *w = w.max(us);
            worst_ratio = worst_ratio.max(ratio);
        }
    }
    println!(
        "max |R(Pρ) − ρ| / (u·S): planar 1-D {:.2}, 2-D {:.2}, 3-D {:.2}, r–z {:.2}; \
         max error / proved bound {:.3}",
        worst[0], worst[1], worst[2], worst[3], worst_ratio
    );
    assert!(worst[0] <= 2.0 * SLACK);
    assert!(worst[1] <= 3.0 * SLACK);
    assert!(worst[2] <= 4.0 * SLACK);
    assert!(worst_ratio <= 1.0);
}

// ---------------------------------------------------------------------------------------------
// Conservation
// ---------------------------------------------------------------------------------------------

fn conservation<const D: usize>(case: &Case<D>, lim: Limiter) -> f64 {
    let fine = case.prolong(lim);
    let fr = case.fine_region();
    let (g, l) = (&case.geom, case.level);
    let rz = g.coord() == CoordSys::Axisymmetric;
    let mut worst = 0.0f64;
    for c in case.interior.cells() {
        let rho = at(&case.coarse_box, &case.coarse, c);
        let v_c = g.cell_volume(l - 1, c);
        let lhs = neumaier(children(c).map(|f| g.cell_volume(l, f) * at(&fr, &fine, f)));
        let rhs = v_c * rho;
        let v_sum = neumaier(children(c).map(|f| g.cell_volume(l, f)));
        let abs_sum = neumaier(children(c).map(|f| g.cell_volume(l, f) * at(&fr, &fine, f).abs()));
        let (s, t) = child_scales(&fr, &fine, c, rho);
        let tol = if rz {
            // Σ V_f ρ_f = ΣV·(ρ ± (u·S + 5u·T)) (module docs, with the 2u error of the
            // rounded weights), V_c differs from ΣV_f by the geometry's metric rounding
            // (measured here, asserted ≤ 6ε·V_c: r_c, r_c·Δr, ·Δz roundings on each side),
            // the test's products and sums add u·Σ|V ρ| + 2u|lhs| + u|rhs|.
            let dv = (v_sum - v_c).abs();
            assert!(
                dv <= 6.0 * EPS * v_c.abs(),
                "ΣV_f − V_c = {dv:e}, V_c = {v_c:e}"
            );
            v_sum.abs() * (U * s + 5.0 * U * t) + rho.abs() * dv + U * abs_sum
        } else {
            // Planar: V_c = 2ᴰ V_f exactly and the offsets cancel exactly in pairs, so only
            // the rounding of each child value, u·Σ V|ρ_f|, plus the test's own products.
            assert_eq!(v_sum, v_c);
            2.0 * U * abs_sum
        } + U * (2.0 * lhs.abs() + rhs.abs());
        let err = (lhs - rhs).abs();
        worst = worst.max(if err == 0.0 { 0.0 } else { err / (tol * SLACK) });
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn linear_prolongation_conserves(p in arb_params()) {
        let lim = limiter(p.mc);
        for r in [
            conservation(&planar_case::<1>(&p), lim),
            conservation(&planar_case::<2>(&p), lim),
            conservation(&planar_case::<3>(&p), lim),
            conservation(&rz_case(&p), lim),
        ] {
            prop_assert!(r <= 1.0, "error / tolerance = {}", r);
        }
    }
}

/// Extensive prolongation then summation must return the coarse amounts bit for bit; returns
/// the largest deviation of the planar child amounts from `2⁻ᴰ ×` the intensive prolongation
/// of the amounts, over its bound.
fn extensive_exact<const D: usize>(case: &Case<D>, lim: Limiter) -> f64 {
    let fr = case.fine_region();
    let (g, l) = (&case.geom, case.level);
    let src = Field::new(case.coarse_box, &case.coarse).expect("length matches");
    let mut back = vec![f64::NAN; case.interior.num_cells() as usize];
    let mut worst = 0.0f64;
    for linear in [true, false] {
        let mut fine = vec![f64::NAN; fr.num_cells() as usize];
        let mut dst = FieldMut::new(fr, &mut fine).expect("length matches");
        if linear {
            prolong_linear_extensive(g, l, lim, src, &mut dst, &fr).expect("valid transfer");
        } else {
            prolong_constant_extensive(g, l, src, &mut dst, &fr).expect("valid transfer");
        }
        let fsrc = Field::new(fr, &fine).expect("length matches");
        let mut cdst = FieldMut::new(case.interior, &mut back).expect("length matches");
        restrict_sum(g, l, fsrc, &mut cdst, &case.interior).expect("valid transfer");
        for c in case.interior.cells() {
            let m = at(&case.coarse_box, &case.coarse, c);
            assert_eq!(
                at(&case.interior, &back, c).to_bits(),
                m.to_bits(),
                "cell {c}: children sum to {} instead of {m}",
                at(&case.interior, &back, c)
            );
        }
        if linear && g.coord() == CoordSys::Cartesian && case.coarse.iter().all(|&m| m > 0.0) {
            // Positive amounts are never clamped, so the split only moves each child by the
            // rounding of the intended sums: the top split inherits |m − Σ intended| ≤
            // 2⁻ᴰ(D+1)u·S (the planar round-trip bound) and each of the D levels adds at most
            // the rounding of its own partial sum; (D+1)²·u·S·2⁻ᴰ bounds the total.
            let ref_fine = case.prolong(lim);
            let scale = 0.5f64.powi(D as i32);
            for c in case.interior.cells() {
                let rho = at(&case.coarse_box, &case.coarse, c);
                let (s, _) = child_scales(&fr, &ref_fine, c, rho);
                let tol = ((D + 1) * (D + 1)) as f64 * U * s * scale * SLACK;
                for f in children(c) {
                    let err = (at(&fr, &fine, f) - scale * at(&fr, &ref_fine, f)).abs();
                    worst = worst.max(if err == 0.0 { 0.0 } else { err / tol });
                }
            }
        }
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn extensive_prolongation_sums_exactly(p in arb_params()) {
        let lim = limiter(p.mc);
        prop_assert!(extensive_exact(&planar_case::<1>(&p), lim) <= 1.0);
        prop_assert!(extensive_exact(&planar_case::<2>(&p), lim) <= 1.0);
        prop_assert!(extensive_exact(&planar_case::<3>(&p), lim) <= 1.0);
        prop_assert!(extensive_exact(&rz_case(&p), lim) <= 1.0);
    }
}

#[test]
fn extensive_rz_follows_the_intensive_profile() {
    // Mass m = V_c·ρ_C per coarse cell with ρ = 1000 + 50 r + 20 z kg/m³ (positive, so no
    // clamping). The extensive prolongation must give child masses V_f ρ_f with ρ_f the
    // intensive prolongation of m/V_c; they differ only by the exact split's rounding
    // corrections, bounded by the conservation defect |Σ V_f ρ_f − m| (≤ 16ε·m here: 3u·S +
    // 5u·T with S, T ≤ 1.1·ρ_C, plus the volumes' 6ε) per split level, two levels in r–z.
    let g = rz(0.0, -1.0, 0.3, 0.7);
    let l = 3;
    let interior = IndexBox::new(IntVect([0, 0]), IntVect([10, 4]));
    let cb = interior.grow(1);
    let dens = |c: IntVect<2>| {
        let x = g.level(l - 1).centroid(c);
        1000.0 + 50.0 * x[0] + 20.0 * x[1]
    };
    let mass: Vec<f64> = cb
        .cells()
        .map(|c| g.cell_volume(l - 1, c) * dens(c))
        .collect();
    let rho: Vec<f64> = cb
        .cells()
        .map(|c| at(&cb, &mass, c) / g.cell_volume(l - 1, c))
        .collect();
    let fr = interior.refine(2);
    let mut fm = vec![0.0; fr.num_cells() as usize];
    let mut fr_rho = vec![0.0; fr.num_cells() as usize];
    let lim = Limiter::MonotonizedCentral;
    let mut dst = FieldMut::new(fr, &mut fm).expect("length matches");
    prolong_linear_extensive(&g, l, lim, Field::new(cb, &mass).unwrap(), &mut dst, &fr).unwrap();
    let mut dst = FieldMut::new(fr, &mut fr_rho).expect("length matches");
    prolong_linear(&g, l, lim, Field::new(cb, &rho).unwrap(), &mut dst, &fr).unwrap();
    let mut worst = 0.0f64;
    for c in interior.cells() {
        let m = at(&cb, &mass, c);
        for f in children(c) {
            let want = g.cell_volume(l, f) * at(&fr, &fr_rho, f);
            worst = worst.max((at(&fr, &fm, f) - want).abs() / m);
        }
    }
    println!(
        "r–z extensive vs V_f·ρ_f: max deviation {:.2} ε·m_C",
        worst / EPS
    );
    assert!(worst <= 2.0 * 16.0 * EPS, "deviation {worst:e} of m_C");
}

// ---------------------------------------------------------------------------------------------
// Exactness on linear data
// ---------------------------------------------------------------------------------------------

fn linear_planar_exact<const D: usize>(lim: Limiter) {
    // Dyadic origin, cell sizes and coefficients: every value and every operation in the
    // prolongation of ρ = a + Σ b_d x_d is exact, so the fine values must equal a + Σ b_d x_f
    // bit for bit (the joint limiter never acts on linear data: a corner child moves by at
    // most D/4 ≤ 3/4 of the largest neighbour difference).
    let lo: [f64; D] = std::array::from_fn(|d| [-1.0, 0.5, 2.0][d]);
    let dx: [f64; D] = std::array::from_fn(|d| [0.5, 0.25, 1.0][d]);
    let b: [f64; D] = std::array::from_fn(|d| [0.75, -1.5, 0.125][d]);
    let a = 3.0;
    let g = planar(lo, dx);
    let l = 2;
    let f = |lev: u32, c: IntVect<D>| {
        let x = g.cell_center(lev, c);
        (0..D).fold(a, |s, d| s + b[d] * x[d])
    };
    let interior = IndexBox::new(IntVect::splat(-3), IntVect::splat(3));
    let cb = interior.grow(1);
    let coarse: Vec<f64> = cb.cells().map(|c| f(l - 1, c)).collect();
    let fr = interior.refine(2);
    let mut fine = vec![f64::NAN; fr.num_cells() as usize];
    let mut dst = FieldMut::new(fr, &mut fine).expect("length matches");
    prolong_linear(&g, l, lim, Field::new(cb, &coarse).unwrap(), &mut dst, &fr).unwrap();
    for c in fr.cells() {
        assert_eq!(at(&fr, &fine, c), f(l, c), "{D}-D fine cell {c}");
    }
}

#[test]
fn linear_data_is_reproduced_exactly_planar() {
    for lim in [Limiter::MonotonizedCentral, Limiter::Minmod] {
        linear_planar_exact::<1>(lim);
        linear_planar_exact::<2>(lim);
        linear_planar_exact::<3>(lim);
    }
}

/// Largest |ρ_f − (a + b r̄_f + c z_f)| over Q = |a| + |b| r_max + |c| |z|_max for data linear
/// in r about the centroids; also returns the largest error of applying the same exact slope
/// with midpoint offsets instead, over 5|b|·Δr/36.
fn linear_rz(r0: f64, lim: Limiter) -> (f64, f64) {
    let g = rz(r0, -1.0, 0.3, 0.7);
    let l = 3;
    let (a, b, cz) = (2.5, -1.3, 0.4);
    let value = |lev: u32, c: IntVect<2>| {
        let x = g.level(lev).centroid(c);
        a + b * x[0] + cz * x[1]
    };
    let interior = IndexBox::new(IntVect([0, -3]), IntVect([12, 3]));
    let cb = interior.grow(1);
    let coarse: Vec<f64> = cb.cells().map(|c| value(l - 1, c)).collect();
    let fr = interior.refine(2);
    let mut fine = vec![f64::NAN; fr.num_cells() as usize];
    let mut dst = FieldMut::new(fr, &mut fine).expect("length matches");
    prolong_linear(&g, l, lim, Field::new(cb, &coarse).unwrap(), &mut dst, &fr).unwrap();
    let lf = g.level(l);
    let r_max = lf.face_coord(0, fr.hi()[0]);
    let z_max = lf
        .face_coord(1, fr.lo()[1])
        .abs()
        .max(lf.face_coord(1, fr.hi()[1]).abs());
    let q = a.abs() + b.abs() * r_max + cz.abs() * z_max;
    let dr_c = g.cell_size(l - 1)[0];
    let (mut worst, mut naive_worst) = (0.0f64, 0.0f64);
    for c in interior.cells() {
        let mid_c = g.cell_center(l - 1, c);
        for f in children(c) {
            let want = value(l, f);
            worst = worst.max((at(&fr, &fine, f) - want).abs() / q);
            let mid_f = g.cell_center(l, f);
            let naive =
                at(&cb, &coarse, c) + b * (mid_f[0] - mid_c[0]) + cz * (mid_f[1] - mid_c[1]);
            naive_worst = naive_worst.max((naive - want).abs() / (5.0 * b.abs() * dr_c / 36.0));
        }
    }
    (worst, naive_worst)
}

#[test]
fn linear_in_r_is_reproduced_at_fine_centroids() {
    // ρ = a + b r̄ + c z sampled at the coarse centroids (including the mirror ghost at
    // r̄ = −2Δr/3 below the axis) must come back as a + b r̄_f + c z_f at the fine centroids.
    // Tolerance 8ε·Q: the coarse data and the reference each carry ≤ 3u·Q (the centroid
    // formula's ≤ 2u relative error times |b| r, plus the sum's u), the differences in the
    // gradients turn the coarse data's 3u·Q into ≤ 2u·Q after multiplying by offsets of at
    // most a third of the centroid spacing, and the child value rounds once more (u·Q):
    // 3 + 3 + 2 + 1 = 9u·Q < 8ε·Q.
    for lim in [Limiter::MonotonizedCentral, Limiter::Minmod] {
        let (on_axis, naive) = linear_rz(0.0, lim);
        let (far, _) = linear_rz(60.0, lim);
        println!(
            "linear in r: max error {:.2} ε·Q on the axis, {:.2} ε·Q at r ≈ 60 m",
            on_axis / EPS,
            far / EPS
        );
        assert!(on_axis <= 8.0 * EPS, "on axis {on_axis:e}");
        assert!(far <= 8.0 * EPS, "off axis {far:e}");
        // The same exact slope applied with midpoint offsets misses the children of the axis
        // cell by |b|·Δr/12 (inner: centroid offset −Δr/3 vs midpoint offset −Δr/4) and
        // 5|b|·Δr/36 (outer: +Δr/9 vs +Δr/4), the largest error anywhere: the tolerance above
        // separates centroid from midpoint placement by a factor ~10¹³.
        assert!(
            (naive - 1.0).abs() < 1e-9,
            "midpoint error / (5|b|Δr/36) = {naive}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Monotonicity
// ---------------------------------------------------------------------------------------------

/// Every fine value lies in [min, max] of its parent and the parent's face neighbours
/// (exactly: the bound is proved without round-off slack).
fn no_new_extrema<const D: usize>(case: &Case<D>, lim: Limiter) -> bool {
    let fine = case.prolong(lim);
    let fr = case.fine_region();
    case.interior.cells().all(|c| {
        let mut lo = at(&case.coarse_box, &case.coarse, c);
        let mut hi = lo;
        for d in 0..D {
            for s in [-1, 1] {
                let v = at(&case.coarse_box, &case.coarse, c + IntVect::unit(d) * s);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        children(c).all(|f| {
            let v = at(&fr, &fine, f);
            lo <= v && v <= hi
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn prolongation_creates_no_new_extrema(p in arb_params()) {
        let lim = limiter(p.mc);
        prop_assert!(no_new_extrema(&planar_case::<1>(&p), lim));
        prop_assert!(no_new_extrema(&planar_case::<2>(&p), lim));
        prop_assert!(no_new_extrema(&planar_case::<3>(&p), lim));
        prop_assert!(no_new_extrema(&rz_case(&p), lim));
    }
}

// ---------------------------------------------------------------------------------------------
// Restriction of a constant
// ---------------------------------------------------------------------------------------------

fn restrict_constant<const D: usize>(geom: &Geometry<D>, v: f64, interior: IndexBox<D>) -> bool {
    let fr = interior.refine(2).grow(2);
    let fine = vec![v; fr.num_cells() as usize];
    let mut out = vec![f64::NAN; interior.num_cells() as usize];
    let mut dst = FieldMut::new(interior, &mut out).expect("length matches");
    restrict_average(geom, 2, Field::new(fr, &fine).unwrap(), &mut dst, &interior).unwrap();
    out.iter().all(|x| x.to_bits() == v.to_bits())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn restriction_of_a_constant_is_bitwise(
        p in arb_params(), v in prop_oneof![-1e6f64..1e6, Just(0.0), 1e-300f64..1e-290],
    ) {
        // Planar: 2⁻ᴰ·(pairwise sum of 2ᴰ copies of v) = v exactly (no overflow for |v| ≤ 1e6).
        // r–z: σ_small − σ_big = 0, so ½(2v + w·0) = v exactly — better than the 1 ulp one
        // would get from Σ V v / Σ V.
        let case3 = planar_case::<3>(&p);
        prop_assert!(restrict_constant(&planar_case::<1>(&p).geom, v, planar_case::<1>(&p).interior));
        prop_assert!(restrict_constant(&planar_case::<2>(&p).geom, v, planar_case::<2>(&p).interior));
        prop_assert!(restrict_constant(&case3.geom, v, case3.interior));
        let rc = rz_case(&p);
        // Include the mirror ghost row below the axis (negative volumes) when on the axis.
        prop_assert!(restrict_constant(&rc.geom, v, rc.interior.grow_lo(0, 1)));
    }
}

// ---------------------------------------------------------------------------------------------
// Hand-computed values
// ---------------------------------------------------------------------------------------------

#[test]
fn one_dimensional_limiters_by_hand() {
    // Coarse cells −1, 0, 1 hold 0, 1, 3: δ₋ = 1, δ₊ = 2, δ₀ = 1.5.
    // MC slope min(2, 4, 1.5) = 1.5 → children 1 ∓ 0.375; minmod slope 1 → 1 ∓ 0.25.
    let g = planar([0.0], [1.0]);
    let cb = IndexBox::new(IntVect([-1]), IntVect([2]));
    let coarse = [0.0, 1.0, 3.0];
    let fr = IndexBox::new(IntVect([0]), IntVect([2]));
    for (lim, want) in [
        (Limiter::MonotonizedCentral, [0.625, 1.375]),
        (Limiter::Minmod, [0.75, 1.25]),
    ] {
        let mut fine = [0.0; 2];
        let mut dst = FieldMut::new(fr, &mut fine).unwrap();
        prolong_linear(&g, 1, lim, Field::new(cb, &coarse).unwrap(), &mut dst, &fr).unwrap();
        assert_eq!(fine, want, "{lim:?}");
    }
    // A local maximum (0, 1, 0) gets a zero slope: both children 1.
    let coarse = [0.0, 1.0, 0.0];
    let mut fine = [0.0; 2];
    let mut dst = FieldMut::new(fr, &mut fine).unwrap();
    prolong_linear(
        &g,
        1,
        Limiter::MonotonizedCentral,
        Field::new(cb, &coarse).unwrap(),
        &mut dst,
        &fr,
    )
    .unwrap();
    assert_eq!(fine, [1.0, 1.0]);
}

#[test]
fn joint_limiter_caps_the_corner_child_in_3d() {
    // Centre 0 with face neighbours −3 (low) and +1 (high) on every axis: MC slope
    // min(6, 2, 2) = 2 per axis, offsets ±0.5, so child k would get 0.5·(2·popcount(k) − 3)
    // ∈ {−1.5, −0.5, 0.5, 1.5}. The +++ child would exceed the neighbourhood maximum 1, so all
    // offsets are scaled by φ = (1/1.5)(1 − 4ε): children 2/3 of the unlimited values, within
    // 8ε, and none above 1.
    let g = planar([0.0; 3], [1.0; 3]);
    let cb = IndexBox::new(IntVect::splat(-1), IntVect::splat(2));
    let mut coarse = vec![0.0; 27];
    for d in 0..3 {
        coarse[cb.linear_index(-IntVect::unit(d)).unwrap()] = -3.0;
        coarse[cb.linear_index(IntVect::unit(d)).unwrap()] = 1.0;
    }
    let fr = IndexBox::new(IntVect::ZERO, IntVect::splat(2));
    let mut fine = [0.0; 8];
    let mut dst = FieldMut::new(fr, &mut fine).unwrap();
    prolong_linear(
        &g,
        1,
        Limiter::MonotonizedCentral,
        Field::new(cb, &coarse).unwrap(),
        &mut dst,
        &fr,
    )
    .unwrap();
    for (k, v) in fine.iter().enumerate() {
        let unlimited = 0.5 * (2.0 * (k as u32).count_ones() as f64 - 3.0);
        assert!((v - unlimited / 1.5).abs() <= 8.0 * EPS, "child {k}: {v}");
        assert!(*v <= 1.0);
    }
    // Conservation survives the limiting: the children still average to 0 (offsets of
    // mirror children are exact negatives).
    let back = neumaier(fine.iter().copied());
    assert_eq!(back, 0.0);
}

#[test]
fn rz_axis_cell_offsets_by_hand() {
    // Axis cell [0, 1] m × [0, 1] m (level 0, Δr = 1), data ρ = r̄ on the radial neighbours:
    // coarse centroids: mirror ghost −2/3, axis cell 2/3, next cell 14/9. Gradient 1, and the
    // children's centroids are 1/3 (inner, [0, ½]) and 7/9 (outer, [½, 1]); z is uniform.
    // Their volumes per radian are ⅛ and ⅜ times Δz/2 = ½, so the mean is (⅛·⅓ + ⅜·7/9)/½ =
    // 2/3. Tolerance 4ε (a few roundings of numbers ≤ 1).
    let g = rz(0.0, 0.0, 1.0, 1.0);
    let cb = IndexBox::new(IntVect([-1, -1]), IntVect([2, 2]));
    let coarse: Vec<f64> = cb.cells().map(|c| g.centroid_radius(0, c)).collect();
    let fr = IndexBox::new(IntVect([0, 0]), IntVect([2, 2]));
    let mut fine = [0.0; 4];
    let mut dst = FieldMut::new(fr, &mut fine).unwrap();
    prolong_linear(
        &g,
        1,
        Limiter::MonotonizedCentral,
        Field::new(cb, &coarse).unwrap(),
        &mut dst,
        &fr,
    )
    .unwrap();
    for (k, want) in [
        (0, 1.0 / 3.0),
        (1, 7.0 / 9.0),
        (2, 1.0 / 3.0),
        (3, 7.0 / 9.0),
    ] {
        assert!(
            (fine[k] - want).abs() <= 4.0 * EPS,
            "child {k}: {} vs {want}",
            fine[k]
        );
    }
    let mut back = [0.0];
    let one = IndexBox::new(IntVect([0, 0]), IntVect([1, 1]));
    let mut dst = FieldMut::new(one, &mut back).unwrap();
    restrict_average(&g, 1, Field::new(fr, &fine).unwrap(), &mut dst, &one).unwrap();
    assert!((back[0] - 2.0 / 3.0).abs() <= 4.0 * EPS, "{}", back[0]);
}

// ---------------------------------------------------------------------------------------------
// Regions, stencils and errors
// ---------------------------------------------------------------------------------------------

#[test]
fn partial_regions_match_the_full_prolongation() {
    // A fine ghost slab of width 3 (not aligned to coarse cells) must get exactly the values
    // the full prolongation gives those cells, and nothing else may be written.
    let p = Params {
        seed: 7,
        lo: [-2, 1, 0],
        shape: [4, 4, 4],
        level: 2,
        kind: 0,
        scale_exp: 0.0,
        mc: true,
    };
    let case = planar_case::<3>(&p);
    let full = case.prolong(Limiter::MonotonizedCentral);
    let fr = case.fine_region();
    let slab = IndexBox::new(fr.lo(), IntVect([fr.lo()[0] + 3, fr.hi()[1], fr.hi()[2]]));
    let slab = slab.shift(IntVect([1, 0, 0]));
    let mut part = vec![-7.0; fr.num_cells() as usize];
    let mut dst = FieldMut::new(fr, &mut part).unwrap();
    let src = Field::new(case.coarse_box, &case.coarse).unwrap();
    prolong_linear(
        &case.geom,
        case.level,
        Limiter::MonotonizedCentral,
        src,
        &mut dst,
        &slab,
    )
    .unwrap();
    for c in fr.cells() {
        let v = at(&fr, &part, c);
        if slab.contains(c) {
            assert_eq!(v, at(&fr, &full, c), "cell {c}");
        } else {
            assert_eq!(v, -7.0, "cell {c} outside the region was written");
        }
    }
    // The coarse cells that slab reads: x fine [lo+1, lo+4) → coarse [lo/2, lo/2 + 2) grown.
    let need = prolong_source_box(&slab, Prolongation::Linear(Limiter::Minmod));
    assert!(case.coarse_box.contains_box(&need));
    assert_eq!(need.lo()[0], case.interior.lo()[0] - 1);
    assert_eq!(need.hi()[0], case.interior.lo()[0] + 3);
}

#[test]
fn stencil_boxes_by_hand() {
    // Fine x ∈ [−3, 9) → parents ⌊−3/2⌋ = −2 … ⌊8/2⌋ = 4, i.e. [−2, 5); y ∈ [4, 5) → [2, 3).
    let fine = IndexBox::new(IntVect([-3, 4]), IntVect([9, 5]));
    let lin = Prolongation::Linear(Limiter::MonotonizedCentral);
    assert_eq!(
        prolong_source_box(&fine, Prolongation::Constant),
        IndexBox::new(IntVect([-2, 2]), IntVect([5, 3]))
    );
    assert_eq!(
        prolong_source_box(&fine, lin),
        IndexBox::new(IntVect([-3, 1]), IntVect([6, 4]))
    );
    let block = IndexBox::new(IntVect([0, 0]), IntVect([8, 8]));
    assert_eq!(
        coarse_cells_needed(&fine, &block, lin),
        Some(IndexBox::new(IntVect([0, 1]), IntVect([6, 4])))
    );
    let far = IndexBox::new(IntVect([20, 20]), IntVect([28, 28]));
    assert_eq!(coarse_cells_needed(&fine, &far, lin), None);
    let empty = IndexBox::new(IntVect([3, 3]), IntVect([3, 9]));
    assert!(prolong_source_box(&empty, lin).is_empty());
}

#[test]
fn bad_inputs_are_typed_errors() {
    let g = planar([0.0; 2], [1.0; 2]);
    let cb = IndexBox::new(IntVect([0, 0]), IntVect([4, 4]));
    let coarse = vec![1.0; 16];
    assert_eq!(
        Field::new(cb, &coarse[..15]).err(),
        Some(TransferError::LengthMismatch { cells: 16, len: 15 })
    );
    let src = Field::new(cb, &coarse).unwrap();
    // Fine cells whose parents are cb's edge cells: linear needs a ring cb lacks.
    let fr = IndexBox::new(IntVect([0, 0]), IntVect([8, 8]));
    let mut fine = vec![0.0; 64];
    let mut dst = FieldMut::new(fr, &mut fine).unwrap();
    let lim = Limiter::Minmod;
    assert!(matches!(
        prolong_linear(&g, 1, lim, src, &mut dst, &fr),
        Err(TransferError::NotCovered {
            operand: "coarse",
            ..
        })
    ));
    assert_eq!(prolong_constant(&g, 1, src, &mut dst, &fr), Ok(()));
    assert_eq!(dst.data()[0], 1.0);
    assert_eq!(
        prolong_constant(&g, 0, src, &mut dst, &fr),
        Err(TransferError::NoCoarserLevel { fine_level: 0 })
    );
    let outside = fr.grow(1);
    assert!(matches!(
        prolong_constant(&g, 1, src, &mut dst, &outside),
        Err(TransferError::NotCovered {
            operand: "fine",
            ..
        })
    ));
    // Restriction of cb's cells needs fine cells [0, 8)², which a smaller fine field lacks.
    let small = IndexBox::new(IntVect([0, 0]), IntVect([4, 4]));
    let few = vec![0.0; 16];
    let mut cdata = vec![0.0; 16];
    let mut cdst = FieldMut::new(cb, &mut cdata).unwrap();
    assert!(matches!(
        restrict_average(&g, 1, Field::new(small, &few).unwrap(), &mut cdst, &cb),
        Err(TransferError::NotCovered {
            operand: "fine",
            ..
        })
    ));
    // An empty region is a no-op even with a field that could not serve it.
    let empty = IndexBox::new(IntVect([0, 0]), IntVect([0, 5]));
    assert_eq!(prolong_linear(&g, 1, lim, src, &mut dst, &empty), Ok(()));
    let g4 =
        Geometry::<4>::new(CoordSys::Cartesian, [0.0; 4], [1.0; 4], IntVect::splat(2)).unwrap();
    let b4 = IndexBox::new(IntVect::ZERO, IntVect::splat(1));
    let mut out = [0.0];
    let mut d4 = FieldMut::new(b4, &mut out).unwrap();
    assert_eq!(
        restrict_sum(
            &g4,
            1,
            Field::new(b4.refine(2), &[0.0; 16]).unwrap(),
            &mut d4,
            &b4
        ),
        Err(TransferError::UnsupportedDimension { dim: 4 })
    );
}

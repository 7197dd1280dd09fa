//! Refinement criteria of `didymos_amr::tagging`, checked against values worked out by hand
//! from the documented discrete formulas, exact properties (linear fields, set counts) and
//! independent geometric computations.

use didymos_amr::geometry::LevelGeometry;
use didymos_amr::tagging::{
    decide_block, delay_derefine, dilate_tags, lohner_estimate, max_level_for_block,
    normalized_gradient, tag_lohner, tag_material_interfaces, tag_material_present,
    tag_mixed_cells, tag_normalized_gradient, tag_regions, BlockAction, BlockLayout,
    GradientParams, LohnerForm, LohnerParams, Region, RegionKind, Shape, Tag, TagError, Thresholds,
};
use didymos_amr::{CoordSys, Geometry, IndexBox, IntVect};

/// ε of the FLASH default filter, used throughout.
const EPS: f64 = 0.01;

/// A block of `n` cells per axis from the origin with `g` ghost layers.
fn layout<const D: usize>(n: [i64; D], g: i64) -> BlockLayout<D> {
    let interior = IndexBox::new(IntVect::ZERO, IntVect(n));
    BlockLayout::new(interior.grow(g), interior).expect("interior inside ghosted box")
}

/// A field over the ghosted box of `l`, `f(cell)` in storage order.
fn fill<const D: usize>(l: &BlockLayout<D>, f: impl Fn(IntVect<D>) -> f64) -> Vec<f64> {
    l.ghosted().cells().map(f).collect()
}

/// The Löhner estimator over the evaluated box of `l`.
fn lohner<const D: usize>(u: &[f64], l: &BlockLayout<D>, form: LohnerForm) -> Vec<f64> {
    let mut e = vec![f64::NAN; l.cells().num_cells() as usize];
    lohner_estimate(u, l, form, EPS, &mut e).expect("consistent sizes");
    e
}

fn unit_geometry<const D: usize>(dx: [f64; D], n: [i64; D]) -> LevelGeometry<D> {
    Geometry::new(CoordSys::Cartesian, [0.0; D], dx, IntVect(n))
        .expect("valid geometry")
        .level(0)
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn count(tags: &[Tag], t: Tag) -> usize {
    tags.iter().filter(|&&x| x == t).count()
}

// ---------------------------------------------------------------------------------------------
// Löhner estimator
// ---------------------------------------------------------------------------------------------

fn linear_is_zero<const D: usize>(coef: [f64; D], dx: [f64; D]) {
    let l = layout([6; D], 1);
    let g = unit_geometry(dx, [6; D]);
    // A background of 10 keeps the rounding of u relative to |u| (see the round-off floor).
    let u = fill(&l, |c| {
        let x = g.cell_center(c);
        10.0 + (0..D).map(|d| coef[d] * x[d]).sum::<f64>()
    });
    for form in [LohnerForm::Diagonal, LohnerForm::Full] {
        let e = lohner(&u, &l, form);
        // Exact: every second difference of a linear field is zero (the round-off floor maps
        // the rounding residue of the data to exactly 0).
        assert!(e.iter().all(|&v| v == 0.0), "{D}-D {form:?}: {e:?}");
    }
}

#[test]
fn lohner_is_exactly_zero_on_linear_fields() {
    linear_is_zero([0.37], [0.1]);
    linear_is_zero([-1.3], [0.07]);
    linear_is_zero([0.37, -0.61], [0.1, 0.03]);
    linear_is_zero([0.0, 2.9], [0.013, 0.2]);
    linear_is_zero([0.37, -0.61, 1.7], [0.1, 0.03, 0.051]);
    linear_is_zero([-0.9, 0.0, 0.3], [0.2, 0.2, 0.2]);
}

#[test]
fn lohner_ideal_step_by_hand() {
    // 1-D step u = 0 for i < 4, 1 for i ≥ 4 (interface at face 4). From the documented formula
    // with ε = 0.01:
    //   cell 4 (high side): N = 0 − 2 + 1 = −1 (u_{−}=0), D = 0 + 1 + ε(1 + 2 + 0) = 1.03
    //     → E = 1/1.03 = 0.970874;
    //   cell 3 (low side):  N = 1, D = 1 + 0 + ε(1 + 0 + 0) = 1.01 → E = 1/1.01 = 0.990099;
    //   every other cell: N = 0 → E = 0.
    let l = layout([8], 1);
    let u = fill(&l, |c| if c[0] >= 4 { 1.0 } else { 0.0 });
    let e = lohner(&u, &l, LohnerForm::Diagonal);
    let expect: Vec<f64> = (0..8)
        .map(|i| match i {
            3 => 1.0 / 1.01,
            4 => 1.0 / 1.03,
            _ => 0.0,
        })
        .collect();
    for (a, b) in e.iter().zip(&expect) {
        // Tolerance: a few ulp of the hand formula.
        assert!((a - b).abs() < 1e-15, "{e:?}");
    }
    // Step from 1 to 2: high side D = 1 + ε(2 + 4 + 1) = 1.07, low side D = 1 + ε(2 + 2 + 1) = 1.05.
    let u = fill(&l, |c| if c[0] >= 4 { 2.0 } else { 1.0 });
    let e = lohner(&u, &l, LohnerForm::Full);
    assert!((e[4] - 1.0 / 1.07).abs() < 1e-15 && (e[3] - 1.0 / 1.05).abs() < 1e-15);

    // 2-D step normal to x at face 4, u = 0 | 1. High-side cell (4, j):
    //   Diagonal: D_00 = 1.03, D_11 = ε·4·1 = 0.04, N_00 = −1 → E = 1/√(1.03² + 0.04²)
    //     = 1/√1.0625 = 0.970143.
    //   Full adds D_01 = |g⁺| + |g⁻| + ε·¼(1+1+0+0) = ½ + ½ + 0.005 = 1.005 and
    //     D_10 = 0 + 0 + ε·¼(1+0+1+0) = 0.005, both with N = 0:
    //     E = 1/√(1.0609 + 0.0016 + 1.010025 + 0.000025) = 1/√2.07255 = 0.694616.
    // Low-side cell (3, j): Diagonal D_00 = 1.01, D_11 = 0 → E = 1/1.01;
    //   Full: D_01 = 1.005, D_10 = 0.005 → E = 1/√(1.0201 + 1.010025 + 0.000025) = 0.701834.
    let l = layout([8, 6], 1);
    let u = fill(&l, |c| if c[0] >= 4 { 1.0 } else { 0.0 });
    let at = |e: &[f64], i: usize, j: usize| e[i + 8 * j];
    let ed = lohner(&u, &l, LohnerForm::Diagonal);
    let ef = lohner(&u, &l, LohnerForm::Full);
    for j in 0..6 {
        assert!((at(&ed, 4, j) - 1.0 / 1.0625f64.sqrt()).abs() < 1e-15);
        assert!((at(&ed, 3, j) - 1.0 / 1.01).abs() < 1e-15);
        assert!((at(&ef, 4, j) - 1.0 / 2.07255f64.sqrt()).abs() < 1e-15);
        assert!((at(&ef, 3, j) - 1.0 / 2.03015f64.sqrt()).abs() < 1e-15);
    }
    // With FLASH's 0.8 cut-off the axis-aligned step is tagged by the diagonal form only.
    let mut tags = vec![Tag::Clear; 48];
    tag_lohner(&u, &l, &LohnerParams::default(), &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 12);
    let full = LohnerParams::new(
        LohnerForm::Full,
        EPS,
        Thresholds::new(0.8, 0.2).expect("ok"),
    )
    .expect("ok");
    let mut tags = vec![Tag::Clear; 48];
    tag_lohner(&u, &l, &full, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 0);
    assert_eq!(count(&tags, Tag::Keep), 12);

    // 2-D step along the diagonal, u = 1 where i + j ≥ 8. A cell with i + j = 8 has both
    // minus-neighbours at 0 and both plus-neighbours at 1: N_00 = N_11 = −1, D_00 = D_11 = 1.03
    // → Diagonal E = 1/1.03; a cell with i + j = 7 has E = 1/1.01; every other cell 0.
    let u = fill(&l, |c| if c[0] + c[1] >= 8 { 1.0 } else { 0.0 });
    let ed = lohner(&u, &l, LohnerForm::Diagonal);
    for j in 0..6 {
        for i in 0..8 {
            let expect = match i + j {
                8 => 1.0 / 1.03,
                7 => 1.0 / 1.01,
                _ => 0.0,
            };
            assert!((at(&ed, i, j) - expect).abs() < 1e-15);
        }
    }

    // 3-D step normal to x, high side. Diagonal: 1/√(1.03² + 2·0.04²) = 1/√1.0641 = 0.969408.
    // Full adds D_01 = D_02 = 1.005, D_10 = D_20 = 0.005 and, in the uniform y–z plane,
    // D_12 = D_21 = ε·¼·4 = 0.01: 1/√(1.0641 + 2·1.010025 + 2·0.000025 + 2·0.0001)
    // = 1/√3.0844 = 0.569397.
    let l = layout([6, 4, 4], 1);
    let u = fill(&l, |c| if c[0] >= 3 { 1.0 } else { 0.0 });
    let ed = lohner(&u, &l, LohnerForm::Diagonal);
    let ef = lohner(&u, &l, LohnerForm::Full);
    for k in 0..16 {
        assert!((ed[3 + 6 * k] - 1.0 / 1.0641f64.sqrt()).abs() < 1e-15);
        assert!((ef[3 + 6 * k] - 1.0 / 3.0844f64.sqrt()).abs() < 1e-15);
    }
}

/// Largest Löhner estimate of u = 1 + exp(−|x − x₀|²/(2σ²)) on a block of `cells` cells of
/// size σ/`res`, centred on a cell centre.
fn gaussian_max<const D: usize>(res: f64, form: LohnerForm) -> f64 {
    let sigma = 1.0;
    let h = sigma / res;
    let n = (12.0 * res) as i64 + 1; // ±6σ, odd so a cell centre sits on x₀
    let l = layout([n; D], 1);
    let g = unit_geometry([h; D], [n; D]);
    let x0 = g.center_coord(0, n / 2);
    let u = fill(&l, |c| {
        let x = g.cell_center(c);
        let r2: f64 = (0..D).map(|d| (x[d] - x0).powi(2)).sum();
        1.0 + (-r2 / (2.0 * sigma * sigma)).exp()
    });
    max(&lohner(&u, &l, form))
}

#[test]
fn lohner_smooth_gaussian_falls_with_resolution() {
    // Leading order at the peak (u = 2, u' = 0, u'' = −1/σ²): N ≈ −(h/σ)², D ≈ (h/σ)² + 4ε·2,
    // so E_peak ≈ (h/σ)²/((h/σ)² + 0.08): 0.01206 at σ/h = 32 and 0.003043 at σ/h = 64; the
    // maximum over the block sits at the peak, where the ε|u| filter dominates, so it falls
    // by ≈ 4 per doubling (second order).
    for form in [LohnerForm::Diagonal, LohnerForm::Full] {
        let e1: Vec<f64> = [8.0, 16.0, 32.0, 64.0]
            .iter()
            .map(|&r| gaussian_max::<1>(r, form))
            .collect();
        let e2: Vec<f64> = [8.0, 16.0, 32.0]
            .iter()
            .map(|&r| gaussian_max::<2>(r, form))
            .collect();
        println!("{form:?}: 1-D max E {e1:?}; 2-D max E {e2:?}");
        for e in [&e1, &e2] {
            // Below 0.1 from σ/h = 16 on (FLASH's derefine cut-off is 0.2).
            assert!(e[1] < 0.1 && e[2] < 0.1, "{e:?}");
            // Observed ratios per doubling 3.51, 3.86, 3.96 (tending to 4, second order);
            // require > 3.4.
            for w in e.windows(2) {
                assert!(w[0] / w[1] > 3.4, "{e:?}");
            }
        }
        // Leading-order peak value, 1 % tolerance for the O((h/σ)²) corrections (observed
        // 0.04 % and 0.01 %).
        let peak = |r: f64| (1.0 / (r * r)) / (1.0 / (r * r) + 0.08);
        assert!((e1[2] / peak(32.0) - 1.0).abs() < 0.01, "{e1:?}");
        assert!((e1[3] / peak(64.0) - 1.0).abs() < 0.01, "{e1:?}");
    }
}

#[test]
fn lohner_stays_in_unit_interval_on_rough_fields() {
    // |N_kl| ≤ D_kl term by term, so 0 ≤ E ≤ 1 for any data. With ε > 0 also
    // |N_kl| ≤ Σ|coefficient·u| (the filter's sum), which gives the sharper E ≤ 1/(1 + ε)
    // (attained on the low side of an ideal step) that the final clamp to 1 cannot mask.
    // Checked on pseudo-random signed fields with magnitudes over 12 decades.
    let l = layout([7, 6, 5], 1);
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut rand = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let u: Vec<f64> = (0..l.ghosted().num_cells())
        .map(|_| (rand() - 0.3) * 10f64.powf(12.0 * rand() - 6.0))
        .collect();
    let mut e = vec![0.0; l.cells().num_cells() as usize];
    for form in [LohnerForm::Diagonal, LohnerForm::Full] {
        for filter in [0.0, EPS] {
            lohner_estimate(&u, &l, form, filter, &mut e).expect("sizes");
            // Bound plus 2 ulp of rounding.
            let bound = 1.0 / (1.0 + filter) + 4e-16;
            assert!(e.iter().all(|&v| (0.0..=bound).contains(&v)), "{e:?}");
            // Such a field is rough almost everywhere: the mean is far above smooth-field
            // values (observed 0.86–0.96).
            let mean = e.iter().sum::<f64>() / e.len() as f64;
            assert!(mean > 0.5, "{form:?}, ε = {filter}: mean E {mean}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Normalised gradient
// ---------------------------------------------------------------------------------------------

#[test]
fn normalized_gradient_of_linear_field_is_analytic() {
    // u = 2 + 3x − 5y on cells Δx = 0.01 m, Δy = 0.004 m. Central differences are exact on a
    // linear field: |u_{+x} − u_{−x}| = 2·3·Δx = 0.06, |u_{+y} − u_{−y}| = 2·5·Δy = 0.04, so
    // G = max(0.03, 0.02)/u_i = 0.03/u_i (u_i > floor).
    let l = layout([10, 12], 1);
    let g = unit_geometry([0.01, 0.004], [10, 12]);
    let u = fill(&l, |c| {
        let x = g.cell_center(c);
        2.0 + 3.0 * x[0] - 5.0 * x[1]
    });
    let mut out = vec![0.0; 120];
    normalized_gradient(&u, &l, 1e-3, &mut out).expect("sizes");
    for (k, c) in l.cells().cells().enumerate() {
        let x = g.cell_center(c);
        let exact = 0.03 / (2.0 + 3.0 * x[0] - 5.0 * x[1]);
        // 1e-14: rounding of u (≈ 1e-16 relative) amplified by 1/(2·Δu) ≈ 25.
        assert!((out[k] - exact).abs() < 1e-14, "{k}: {} vs {exact}", out[k]);
    }
    // Where |u| < floor the floor normalises: u_i = 1e-4·(1 + i).
    let l1 = layout([4], 1);
    let u = fill(&l1, |c| 1e-4 + 1e-4 * c[0] as f64);
    let mut out = vec![0.0; 4];
    normalized_gradient(&u, &l1, 1e-3, &mut out).expect("sizes");
    // u_{i+1} − u_{i−1} = 2e-4, |u_i| ≤ 4e-4 < floor = 1e-3 → G = 2e-4/2e-3 = 0.1.
    assert!(out.iter().all(|&v| (v - 0.1).abs() < 1e-14), "{out:?}");
}

#[test]
fn hysteresis_band_neither_refines_nor_derefines() {
    // u = exp(a·i) has u_{i+1} − u_{i−1} = 2 sinh(a) u_i, so G = sinh(a) in every cell;
    // a = asinh(0.2) gives G = 0.2 (to rounding, ≈ 1e-15).
    let a = 0.2f64.asinh();
    let l = layout([8, 8], 1);
    let u = fill(&l, |c| (a * c[0] as f64).exp());
    let interior = l.cells();
    let decide = |refine: f64, derefine: f64| {
        let p =
            GradientParams::new(1e-12, Thresholds::new(refine, derefine).expect("ok")).expect("ok");
        let mut tags = vec![Tag::Clear; 64];
        tag_normalized_gradient(&u, &l, &p, &mut tags).expect("sizes");
        (
            decide_block(&tags, &interior, &interior, 2, 5).expect("sizes"),
            tags,
        )
    };
    // Just inside a band of ±1e-9 around 0.2, and inside a wide band (0.1, 0.3]: keep.
    for (r, d) in [(0.2 + 1e-9, 0.2 - 1e-9), (0.3, 0.1)] {
        let (action, tags) = decide(r, d);
        assert_eq!(count(&tags, Tag::Keep), 64);
        assert_eq!(action, BlockAction::Keep);
    }
    // The same field against a single threshold just below / just above 0.2 flips the block.
    assert_eq!(decide(0.2 - 1e-9, 0.2 - 1e-9).0, BlockAction::Refine);
    assert_eq!(decide(0.2 + 1e-9, 0.2 + 1e-9).0, BlockAction::Derefine);

    // Block decision rules with hand-made tags on a 4×4 interior.
    let b = IndexBox::new(IntVect([0, 0]), IntVect([4, 4]));
    let mut tags = vec![Tag::Clear; 16];
    assert_eq!(decide_block(&tags, &b, &b, 3, 5), Ok(BlockAction::Derefine));
    tags[5] = Tag::Keep;
    assert_eq!(decide_block(&tags, &b, &b, 3, 5), Ok(BlockAction::Keep));
    tags[9] = Tag::Refine;
    assert_eq!(decide_block(&tags, &b, &b, 3, 5), Ok(BlockAction::Refine));
    // At the maximum level a refine tag only keeps; above it the block must coarsen.
    assert_eq!(decide_block(&tags, &b, &b, 5, 5), Ok(BlockAction::Keep));
    assert_eq!(
        decide_block(&tags, &b, &b, 6, 5),
        Ok(BlockAction::MustDerefine)
    );
    // Only the interior counts when the tags cover a grown box: cell (−1, 0) is outside.
    let grown = b.grow(1);
    let mut tags = vec![Tag::Clear; 36];
    tags[6] = Tag::Refine; // cell (−1, 0) of [−1, 5)²
    assert_eq!(
        decide_block(&tags, &grown, &b, 0, 5),
        Ok(BlockAction::Derefine)
    );
    tags[7] = Tag::Refine; // cell (0, 0)
    assert_eq!(
        decide_block(&tags, &grown, &b, 0, 5),
        Ok(BlockAction::Refine)
    );

    // Derefinement delayed until 3 consecutive requests; anything else resets the count.
    let mut streak = 0;
    let seq = [
        BlockAction::Derefine,
        BlockAction::Derefine,
        BlockAction::Keep,
        BlockAction::Derefine,
        BlockAction::Derefine,
        BlockAction::Derefine,
        BlockAction::MustDerefine,
    ];
    let got: Vec<_> = seq
        .iter()
        .map(|&a| delay_derefine(a, &mut streak, 3))
        .collect();
    use BlockAction::{Derefine as D, Keep as K, MustDerefine as M};
    assert_eq!(got, vec![K, K, K, K, K, D, M]);
}

// ---------------------------------------------------------------------------------------------
// Material masks
// ---------------------------------------------------------------------------------------------

#[test]
fn interface_mask_tags_one_layer_each_side() {
    // 2-D, 16×12 interior: material A for i < 7, B for i ≥ 7 (sharp interface at face 7):
    // exactly columns 6 and 7 are tagged, 2 × 12 = 24 cells.
    let l = layout([16, 12], 1);
    let a = fill(&l, |c| if c[0] < 7 { 1.0 } else { 0.0 });
    let b: Vec<f64> = a.iter().map(|f| 1.0 - f).collect();
    let mut tags = vec![Tag::Clear; 192];
    tag_material_interfaces(&[&a, &b], &l, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 24);
    for (k, c) in l.cells().cells().enumerate() {
        assert_eq!(tags[k] == Tag::Refine, c[0] == 6 || c[0] == 7, "{c}");
    }
    // A mixed column i = 7 with f_A = 0.6 is still A-dominated: the change is across face 8,
    // so columns 7 and 8 are tagged (24 cells).
    let a = fill(&l, |c| match c[0] {
        i if i < 7 => 1.0,
        7 => 0.6,
        _ => 0.0,
    });
    let b: Vec<f64> = a.iter().map(|f| 1.0 - f).collect();
    let mut tags = vec![Tag::Clear; 192];
    tag_material_interfaces(&[&a, &b], &l, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 24);
    assert!(l
        .cells()
        .cells()
        .enumerate()
        .all(|(k, c)| (tags[k] == Tag::Refine) == (c[0] == 7 || c[0] == 8)));
    // Interface on the block edge (between ghost j = −1 and cell j = 0): one interior layer,
    // 16 cells.
    let a = fill(&l, |c| if c[1] < 0 { 1.0 } else { 0.0 });
    let b: Vec<f64> = a.iter().map(|f| 1.0 - f).collect();
    let mut tags = vec![Tag::Clear; 192];
    tag_material_interfaces(&[&a, &b], &l, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 16);

    // 3-D, 6×5×8 interior, three materials with the interface between A and C normal to z at
    // face 3 (B is a trace everywhere, never dominant): layers k = 2 and 3, 2 × 30 = 60 cells.
    let l = layout([6, 5, 8], 1);
    let a = fill(&l, |c| if c[2] < 3 { 0.99 } else { 0.0 });
    let bm = fill(&l, |_| 0.01);
    let cm = fill(&l, |c| if c[2] < 3 { 0.0 } else { 0.99 });
    let mut tags = vec![Tag::Clear; 240];
    tag_material_interfaces(&[&a, &bm, &cm], &l, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 60);
}

#[test]
fn mixed_mask_matches_circle_cut_cells() {
    // Disk of radius R = 0.3 m centred off the lattice at (0.531, 0.469) m on 32×32 cells of
    // h = 1/32 m. Volume fraction by 64×64 sub-samples per cell; material 2 is the
    // complement. A cell is cut by the circle iff the nearest point of the cell is inside
    // (d_min < R) and the farthest corner outside (d_max > R): that geometric set, computed
    // independently of the fractions, must be exactly the set the mixed mask tags. For this
    // centre the smallest piece of a cut cell on either side is 1.7 % of the cell (exact
    // circle–rectangle areas, computed independently), far above the sampling error, so the
    // sampled fractions of every cut cell lie strictly inside (0, 1).
    let n = 32;
    let h = 1.0 / n as f64;
    let (cx, cy, r) = (0.531, 0.469, 0.3);
    let l = layout([n, n], 1);
    let samples = 64;
    let disk = fill(&l, |c| {
        let mut inside = 0u32;
        for sj in 0..samples {
            for si in 0..samples {
                let x = (c[0] as f64 + (si as f64 + 0.5) / samples as f64) * h;
                let y = (c[1] as f64 + (sj as f64 + 0.5) / samples as f64) * h;
                if (x - cx).powi(2) + (y - cy).powi(2) <= r * r {
                    inside += 1;
                }
            }
        }
        f64::from(inside) / f64::from(samples * samples)
    });
    let outside: Vec<f64> = disk.iter().map(|f| 1.0 - f).collect();
    let mut tags = vec![Tag::Clear; (n * n) as usize];
    tag_mixed_cells(&[&disk, &outside], &l, 1e-6, &mut tags).expect("sizes");

    let mut cut = 0;
    for (k, c) in l.cells().cells().enumerate() {
        let (x0, x1) = (c[0] as f64 * h, (c[0] + 1) as f64 * h);
        let (y0, y1) = (c[1] as f64 * h, (c[1] + 1) as f64 * h);
        let dmin2 = (cx - cx.clamp(x0, x1)).powi(2) + (cy - cy.clamp(y0, y1)).powi(2);
        let dmax2 = (cx - x0).abs().max((cx - x1).abs()).powi(2)
            + (cy - y0).abs().max((cy - y1).abs()).powi(2);
        let is_cut = dmin2 < r * r && dmax2 > r * r;
        cut += usize::from(is_cut);
        assert_eq!(tags[k] == Tag::Refine, is_cut, "cell {c}");
    }
    // A circle of radius R/h = 9.6 cells crosses about 8R/h ≈ 77 cells; the geometric
    // count is 76 (also computed independently).
    println!("cut cells: {cut}");
    assert_eq!(count(&tags, Tag::Refine), cut);
    assert_eq!(cut, 76);

    // Only fractions above the threshold count: with min_fraction 0.5 no cell has two.
    let mut tags = vec![Tag::Clear; (n * n) as usize];
    tag_mixed_cells(&[&disk, &outside], &l, 0.5, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 0);
}

#[test]
fn material_present_uses_both_thresholds() {
    // f = 10^(−i) in cell i of 1-D: refine above 1e-6, keep in (1e-9, 1e-6]:
    // cells 0..=5 refine (f ≥ 1e-5), cells 6..=8 keep (1e-6 ≥ f ≥ 1e-8), 9..=11 clear.
    let l = layout([12], 0);
    let f = fill(&l, |c| 10f64.powi(-(c[0] as i32)));
    let th = Thresholds::new(1e-6, 1e-9).expect("ok");
    let mut tags = vec![Tag::Clear; 12];
    tag_material_present(&f, &l, &th, &mut tags).expect("sizes");
    assert_eq!(
        (
            count(&tags, Tag::Refine),
            count(&tags, Tag::Keep),
            count(&tags, Tag::Clear)
        ),
        (6, 3, 3)
    );
}

// ---------------------------------------------------------------------------------------------
// Buffer
// ---------------------------------------------------------------------------------------------

fn dilated_count<const D: usize>(n: [i64; D], seed: [i64; D], width: usize) -> (usize, bool) {
    let b = IndexBox::new(IntVect::ZERO, IntVect(n));
    let mut tags = vec![Tag::Clear; b.num_cells() as usize];
    let k = b.linear_index(IntVect(seed)).expect("seed inside");
    tags[k] = Tag::Refine;
    dilate_tags(&mut tags, &b, width).expect("sizes");
    // Every tagged cell lies within Chebyshev distance `width` of the seed, and vice versa.
    let exact = b.cells().enumerate().all(|(k, c)| {
        let dist = (0..D).map(|d| (c[d] - seed[d]).abs()).max().unwrap_or(0);
        (tags[k] == Tag::Refine) == (dist <= width as i64)
    });
    (count(&tags, Tag::Refine), exact)
}

#[test]
fn buffer_dilates_to_a_clipped_cube() {
    // 2-D, width 2: a 5×5 square; at corner (0, 0) clipped to 3×3; at (1, 15) of 16×16,
    // x ∈ [0, 3] (4) × y ∈ [13, 15] (3) = 12.
    assert_eq!(dilated_count([16, 16], [8, 8], 2), (25, true));
    assert_eq!(dilated_count([16, 16], [0, 0], 2), (9, true));
    assert_eq!(dilated_count([16, 16], [1, 15], 2), (12, true));
    // 3-D: 5×5×5 = 125; at (0, 7, 3) of 8³: 3 × 3 × 5 = 45.
    assert_eq!(dilated_count([8, 8, 8], [4, 4, 4], 2), (125, true));
    assert_eq!(dilated_count([8, 8, 8], [0, 7, 3], 2), (45, true));
    // 1-D, width larger than the block: all 6 cells.
    assert_eq!(dilated_count([6], [2], 9), (6, true));

    // Refine overrides keep where the buffers overlap: keep seed at x = 5, refine seed at
    // x = 8 (row y = 8): keep square x ∈ [3, 7], refine x ∈ [6, 10], so keep survives on
    // x ∈ {3, 4, 5} × 5 rows = 15 cells and refine covers 25.
    let b = IndexBox::new(IntVect([0, 0]), IntVect([16, 16]));
    let mut tags = vec![Tag::Clear; 256];
    tags[5 + 16 * 8] = Tag::Keep;
    tags[8 + 16 * 8] = Tag::Refine;
    dilate_tags(&mut tags, &b, 2).expect("sizes");
    assert_eq!(
        (count(&tags, Tag::Refine), count(&tags, Tag::Keep)),
        (25, 15)
    );
}

// ---------------------------------------------------------------------------------------------
// Geometric regions
// ---------------------------------------------------------------------------------------------

#[test]
fn region_max_levels_by_hand() {
    // Domain [0, 1]² m with 8×8 level-0 cells; level 1 has h = 1/16 m. Limit regions:
    // box [0, 0.25] × [0, 1] at level 2, ball at (0.75, 0.75) radius 0.08 at level 3;
    // a refine region (which never limits) at level 1; default 5.
    let geom = Geometry::<2>::new(CoordSys::Cartesian, [0.0; 2], [0.125; 2], IntVect([8, 8]))
        .expect("valid geometry");
    let g1 = geom.level(1);
    let regions = [
        Region::new(
            Shape::Box {
                lo: [0.0, 0.0],
                hi: [0.25, 1.0],
            },
            RegionKind::Limit,
            2,
        )
        .expect("valid"),
        Region::new(
            Shape::Ball {
                center: [0.75, 0.75],
                radius: 0.08,
            },
            RegionKind::Limit,
            3,
        )
        .expect("valid"),
        Region::new(
            Shape::Box {
                lo: [0.0, 0.0],
                hi: [1.0, 1.0],
            },
            RegionKind::Refine,
            1,
        )
        .expect("valid"),
    ];
    let blk = |lo: [i64; 2], hi: [i64; 2]| {
        max_level_for_block(&regions, &g1, &IndexBox::new(IntVect(lo), IntVect(hi)), 5)
    };
    // Cells [0, 4)² = [0, 0.25]² m: inside the box region → 2.
    assert_eq!(blk([0, 0], [4, 4]), 2);
    // [0.25, 0.5] × [0, 0.25]: only touches the box region at x = 0.25; ball far → 5.
    assert_eq!(blk([4, 0], [8, 4]), 5);
    // [0.5, 0.75]²: its corner (0.75, 0.75) is the ball centre → 3.
    assert_eq!(blk([8, 8], [12, 12]), 3);
    // [0.75, 1]²: contains the ball centre → 3.
    assert_eq!(blk([12, 12], [16, 16]), 3);
    // [0.5, 0.6875]²: overlaps the ball's bounding square [0.67, 0.83]² but its nearest
    // corner is √2·0.0625 = 0.0884 m > 0.08 m from the centre → 5.
    assert_eq!(blk([8, 8], [11, 11]), 5);
    // [0.5, 0.75] × [0.6875, 0.8125]: nearest point (0.75, 0.75) at distance 0 → 3.
    assert_eq!(blk([8, 11], [12, 13]), 3);
    // A block spanning the whole domain meets both limits: min(5, 2, 3) = 2.
    assert_eq!(blk([0, 0], [16, 16]), 2);

    // Refine-region tagging: box [0.25, 0.5) × [0, 0.25) at level 3 over the whole level-1
    // domain. Centres (i + ½)/16 lie in [0.25, 0.5) for i = 4..=7 and in [0, 0.25) for
    // j = 0..=3: 16 cells. At level 3 (the region's level) the same cells are kept, none
    // refined; at level 4 nothing is tagged.
    let refine = [Region::new(
        Shape::Box {
            lo: [0.25, 0.0],
            hi: [0.5, 0.25],
        },
        RegionKind::Refine,
        3,
    )
    .expect("valid")];
    let dom = geom.domain(1);
    let mut tags = vec![Tag::Clear; 256];
    tag_regions(&refine, &g1, &dom, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 16);
    let dom3 = geom.domain(3);
    let mut tags = vec![Tag::Clear; dom3.num_cells() as usize];
    tag_regions(&refine, &geom.level(3), &dom3, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 0);
    // Level 3 has 64 cells per unit length: centres in [0.25, 0.5) × [0, 0.25) are 16 × 16.
    assert_eq!(count(&tags, Tag::Keep), 256);
    let dom4 = geom.domain(4);
    let mut tags = vec![Tag::Clear; dom4.num_cells() as usize];
    tag_regions(&refine, &geom.level(4), &dom4, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Clear), tags.len());
    // A ball region: centres within 0.1 m of (0.5, 0.5) on level 1 are (i + ½)/16 with
    // (i − 7.5)² + (j − 7.5)² ≤ 1.6², i.e. offsets (±½, ±½), (±1½, ±½), (±½, ±1½): 12 cells.
    let ball = [Region::new(
        Shape::Ball {
            center: [0.5, 0.5],
            radius: 0.1,
        },
        RegionKind::Refine,
        4,
    )
    .expect("valid")];
    let mut tags = vec![Tag::Clear; 256];
    tag_regions(&ball, &g1, &dom, &mut tags).expect("sizes");
    assert_eq!(count(&tags, Tag::Refine), 12);
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

#[test]
fn bad_input_is_reported() {
    let l = layout([4, 4], 1);
    let u = vec![1.0; 36];
    let mut e = vec![0.0; 16];
    assert_eq!(
        lohner_estimate(&u[..35], &l, LohnerForm::Diagonal, EPS, &mut e),
        Err(TagError::LengthMismatch {
            what: "field",
            expected: 36,
            got: 35
        })
    );
    assert!(matches!(
        lohner_estimate(&u, &l, LohnerForm::Diagonal, EPS, &mut e[..15]),
        Err(TagError::LengthMismatch { expected: 16, .. })
    ));
    let no_ghost = layout([4, 4], 0);
    assert_eq!(
        lohner_estimate(&u[..16], &no_ghost, LohnerForm::Full, EPS, &mut e),
        Err(TagError::GhostTooNarrow {
            needed: 1,
            available: 0
        })
    );
    assert!(matches!(
        normalized_gradient(&u, &l, 0.0, &mut e),
        Err(TagError::InvalidParameter { .. })
    ));
    assert_eq!(
        Thresholds::new(0.2, 0.8),
        Err(TagError::InvertedThresholds {
            refine: 0.2,
            derefine: 0.8
        })
    );
    assert!(LohnerParams::new(
        LohnerForm::Full,
        -0.1,
        Thresholds::new(0.8, 0.2).expect("ok")
    )
    .is_err());
    let b = IndexBox::new(IntVect([0, 0]), IntVect([4, 4]));
    assert!(matches!(
        BlockLayout::new(b, b.grow(1)),
        Err(TagError::NotContained { .. })
    ));
    assert!(Region::new(
        Shape::Ball {
            center: [0.0, 0.0],
            radius: 0.0
        },
        RegionKind::Limit,
        1
    )
    .is_err());
    assert!(Region::new(
        Shape::Box {
            lo: [0.0, 1.0],
            hi: [1.0, 1.0]
        },
        RegionKind::Limit,
        1
    )
    .is_err());
    let mut tags = vec![Tag::Clear; 15];
    assert!(dilate_tags(&mut tags, &b, 1).is_err());
    // Non-finite data classify as keep, never refine or clear.
    let mut u = vec![1.0; 36];
    u[14] = f64::NAN; // ghosted cell (1, 1) = interior (1, 1)
    let mut tags = vec![Tag::Clear; 16];
    tag_lohner(&u, &l, &LohnerParams::default(), &mut tags).expect("sizes");
    // The NaN cell and its 4 face neighbours (diagonal form) see it.
    assert_eq!(count(&tags, Tag::Keep), 5);
}

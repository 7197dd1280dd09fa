//! Case 1a′ of Stickle et al. (2020) at 5 cells per projectile radius: an Al-6061 sphere into
//! an Al-6061 half-space at 5 km/s, von Mises Y = 275 MPa, r–z. The benchmark's finding for this
//! case (Stickle et al. 2020, §4 and its Case 1a′ figures): strength stops the crater, and β(t)
//! first rises to a maximum, while the uplifted rim moves upward, then falls as strength halts
//! the rim and the crater. The run goes to 60 µs through `didymos run`'s driver and the checks
//! read its history.
//!
//! Bars (resolution-independent statements of the finding, sized for 5 cppr):
//! - the crater stops: the robust depth and diameter change by less than 5 % between 24 and
//!   60 µs, after growing from zero to within 10 % of their final values in the first 15 µs;
//! - β by the boundary flux peaks before 30 µs and has fallen by at least 2 % of the peak by
//!   60 µs; it stays between 1 and 3 (a strong-target β is well below the strengthless ~4 at
//!   100 µs of the same impact);
//! - the three β definitions agree on the direction: each is ≥ 1, and the plane-crossing β,
//!   which never takes momentum off, does not fall;
//! - mass and energy close with the boundary budget (the run helper's bars).
//!
//! Measured (2 threads, about 25 s): robust depth 1.181 cm at 15 µs, 1.141 at 24 µs, 1.185 at
//! 60 µs; diameter 2.109 / 2.188 / 2.149 cm; β (boundary flux) peaks at 1.549 at 7.2 µs and is
//! 1.204 at 60 µs; plane-crossing β 1.326, CTH variant 1.139 at 60 µs.

use std::path::Path;

/// One history column by its header name.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("history has no column {name}: {header:?}"));
    lines
        .map(|l| l.split(',').nth(k).expect("field").parse().expect("number"))
        .collect()
}

/// The value of `v` at the first sample at or after `t` s.
fn at(time: &[f64], v: &[f64], t: f64) -> f64 {
    let k = time
        .iter()
        .position(|&x| x >= t * (1.0 - 1e-9))
        .expect("time");
    v[k]
}

#[test]
fn strength_stops_the_crater_and_beta_peaks_then_falls() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("decks/impact-al-rz-strength.toml");
    let d = didymos_io::deck::load_deck(&deck, &[]).unwrap_or_else(|e| panic!("{e}"));
    let out = tempfile::tempdir().unwrap();
    let s = didymos::run::run_deck(&d, Some(out.path())).unwrap_or_else(|e| panic!("{e}"));
    assert!((s.time - 6e-5).abs() < 1e-12, "reached {:e} s", s.time);
    assert!(s.mass_error < 1e-12, "mass closure {:e}", s.mass_error);
    assert!(
        s.energy_error < 1e-11,
        "energy closure {:e}",
        s.energy_error
    );
    let csv = std::fs::read_to_string(out.path().join("history.csv")).unwrap();
    let t = column(&csv, "time[s]");
    let depth = column(&csv, "crater_depth_robust[m]");
    let diam = column(&csv, "crater_diameter_robust[m]");
    let beta = column(&csv, "beta_boundary_flux[-]");
    let beta_plane = column(&csv, "beta_plane_crossing[-]");
    let beta_cth = column(&csv, "beta_cth_v90[-]");
    for (name, v) in [("depth", &depth), ("diameter", &diam), ("beta", &beta)] {
        assert!(
            v.iter().all(|x| x.is_finite()),
            "{name} has a non-finite value"
        );
    }
    let (d_end, w_end) = (*depth.last().unwrap(), *diam.last().unwrap());
    println!(
        "depth {:.4} / {:.4} / {:.4} cm at 15 / 24 / 60 us; diameter {:.4} / {:.4} / {:.4} cm",
        100.0 * at(&t, &depth, 15e-6),
        100.0 * at(&t, &depth, 24e-6),
        100.0 * d_end,
        100.0 * at(&t, &diam, 15e-6),
        100.0 * at(&t, &diam, 24e-6),
        100.0 * w_end
    );
    for (name, v, end) in [("depth", &depth, d_end), ("diameter", &diam, w_end)] {
        let late = (end - at(&t, v, 24e-6)).abs() / end;
        assert!(late < 0.05, "{name} still changes by {late:.3} after 24 us");
        let early = (end - at(&t, v, 15e-6)).abs() / end;
        assert!(
            early < 0.10,
            "{name} at 15 us is {early:.3} off its final value"
        );
    }
    let (k_max, b_max) = beta
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::MIN), |a, (k, b)| if b > a.1 { (k, b) } else { a });
    let b_end = *beta.last().unwrap();
    println!(
        "beta (boundary flux) max {b_max:.4} at {:.1} us, {b_end:.4} at 60 us; plane {:.4}, \
         cth {:.4}",
        t[k_max] * 1e6,
        beta_plane.last().unwrap(),
        beta_cth.last().unwrap()
    );
    assert!(t[k_max] < 30e-6, "β peaks at {:e} s", t[k_max]);
    assert!(b_end < 0.98 * b_max, "β falls only to {b_end} from {b_max}");
    assert!(b_max > 1.0 && b_max < 3.0, "β peak {b_max}");
    for v in [&beta, &beta_plane, &beta_cth] {
        assert!(v.iter().all(|&b| b >= 1.0 - 1e-12), "a β below 1");
    }
    assert!(
        beta_plane.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "the plane-crossing β fell"
    );
}

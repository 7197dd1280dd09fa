//! The benchmark tooling: the published bands of Stickle et al. (2020) Table 6 as the
//! acceptance figures quote them, the Richardson extrapolation on a sequence with a known
//! order, the interpolation of a run's history at the comparison times, the resolution
//! choices of `--cppr`, and `didymos compare` on a constructed run directory.

use didymos::benchmark::{compare, published_band, richardson, tables, History, Measures, TABLE6};
use didymos::catalog::{
    cppr_overrides, find, surface_offset, BASE_CELL, BASE_CPPR, BLOCK_CELLS, CASES,
    HALF_SPACE_DOMAIN, SMALL_DOMAIN,
};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn published_bands_are_the_table_6_ranges_widened_by_5_percent() {
    // The issue's figures, rounded to the table's 0.01: 100 µs depth 2.90–3.36 cm, diameter
    // 5.10–5.82 cm, β 3.82–6.77; 400 µs depth 4.63–5.46, diameter 7.98–9.65, β 8.25–10.73.
    let cases = [
        (100e-6, 0, (2.90, 3.36)),
        (100e-6, 1, (5.10, 5.82)),
        (100e-6, 2, (3.82, 6.77)),
        (400e-6, 0, (4.63, 5.46)),
        (400e-6, 1, (7.98, 9.65)),
        (400e-6, 2, (8.25, 10.73)),
    ];
    for (t, q, (lo, hi)) in cases {
        let (l, h) = match q {
            0 => published_band(t, |r| r.depth),
            1 => published_band(t, |r| r.diameter),
            _ => published_band(t, |r| Some(r.beta)),
        }
        .unwrap();
        let s = if q < 2 { 100.0 } else { 1.0 };
        assert!(
            close(l * s, lo, 0.006) && close(h * s, hi, 0.006),
            "{t} {q}: {l} {h}"
        );
    }
    assert_eq!(TABLE6.len(), 9);
}

#[test]
fn richardson_recovers_a_known_order_and_limit() {
    // f(h) = 3 + 0.5 h^1.5 at h = 4, 2, 1: order 1.5, limit 3 (to round-off).
    let f: Vec<f64> = [4.0f64, 2.0, 1.0]
        .iter()
        .map(|h| 3.0 + 0.5 * h.powf(1.5))
        .collect();
    let (p, lim) = richardson(&f).unwrap();
    assert!(close(p, 1.5, 1e-12) && close(lim, 3.0, 1e-12), "{p} {lim}");
    // Oscillating differences: no asymptotic range, no order.
    assert!(richardson(&[1.0, 2.0, 1.5]).is_none());
    assert!(richardson(&[1.0, 2.0]).is_none());
}

#[test]
fn cppr_choices() {
    let (a, prime) = (find("case1a").unwrap(), find("case1a-prime").unwrap());
    assert_eq!(
        cppr_overrides(20, a).unwrap(),
        vec![
            "amr.max_level=4".to_string(),
            "amr.shock_level=3".to_string(),
            // The surface half a level-3 block (4 × 0.3175 mm) above the block boundary below it.
            "mesh.lo=[\"0 cm\", \"-245110 um\"]".to_string(),
            "mesh.hi=[\"203200 um\", \"39370 um\"]".to_string(),
        ]
    );
    // 5 cppr: half a level-1 block (4 × 1.27 mm).
    assert_eq!(
        cppr_overrides(5, a).unwrap()[2],
        "mesh.lo=[\"0 cm\", \"-248920 um\"]"
    );
    assert_eq!(cppr_overrides(5, a).unwrap()[0], "amr.max_level=2");
    // Without the offset (the strength case) the surface stays on a block boundary, and its
    // domain is the smaller one.
    assert_eq!(
        cppr_overrides(5, prime).unwrap()[2..],
        [
            "mesh.lo=[\"0 cm\", \"-121920 um\"]".to_string(),
            "mesh.hi=[\"101600 um\", \"40640 um\"]".to_string(),
        ]
    );
    assert_eq!(cppr_overrides(80, a).unwrap()[0], "amr.max_level=6");
    for bad in [0, 1, 3, 7, 15, 30, 160] {
        let e = cppr_overrides(bad, a).unwrap_err();
        assert!(e.contains("expected one of 5, 10, 20, 40, 80"), "{e}");
    }
    assert!(find("case1a").unwrap().runnable && !find("case2").unwrap().runnable);
}

/// The catalog's domains, which `--cppr` writes into the decks, are those of the embedded
/// decks as written (at their own max_level, 20 cppr): base cells of 2.54 mm (1.25 per
/// 3.175 mm projectile radius), blocks of 8, the axial extent moved down by the surface offset
/// of the deck's level where the case uses it; the strengthless cases on twice the target of
/// Case 1a′ in r and depth (80 × 112 cells against 40 × 64). Exact to 1e-12 m.
#[test]
fn catalog_domain_matches_the_decks() {
    for c in CASES.iter().filter(|c| c.runnable) {
        let d = didymos_io::deck::parse_deck(c.name, c.deck.unwrap(), &[]).unwrap();
        let mesh = d.mesh.as_ref().unwrap();
        let level = d.amr.max_level;
        assert!(
            close(BASE_CPPR * f64::from(1u32 << level), 20.0, 1e-12),
            "{}",
            c.name
        );
        let s = if c.offset_grid {
            surface_offset(level)
        } else {
            0.0
        };
        let dom = c.domain;
        assert!(close(mesh.lo[0], 0.0, 1e-12) && close(mesh.hi[0], dom.r, 1e-12));
        assert!(
            close(mesh.lo[1], dom.z[0] - s, 1e-12),
            "{}: {:?}",
            c.name,
            mesh.lo
        );
        assert!(
            close(mesh.hi[1], dom.z[1] - s, 1e-12),
            "{}: {:?}",
            c.name,
            mesh.hi
        );
        for a in 0..2 {
            let cell = (mesh.hi[a] - mesh.lo[a]) / mesh.cells[a] as f64;
            assert!(close(cell, BASE_CELL, 1e-12), "{}: cell {cell}", c.name);
            assert_eq!(mesh.block[a], i64::from(BLOCK_CELLS), "{}", c.name);
        }
    }
    for (name, dom, cells) in [
        ("case1a", HALF_SPACE_DOMAIN, [80, 112]),
        ("case1b", HALF_SPACE_DOMAIN, [80, 112]),
        ("case1a-prime", SMALL_DOMAIN, [40, 64]),
    ] {
        let c = find(name).unwrap();
        assert_eq!(c.domain, dom, "{name}");
        let d = didymos_io::deck::parse_deck(name, c.deck.unwrap(), &[]).unwrap();
        assert_eq!(d.mesh.unwrap().cells, cells, "{name}");
    }
    // Half a level-3 block of 0.3175 mm cells at 20 cppr.
    assert!(close(surface_offset(4), 1.27e-3, 1e-15));
}

/// A run directory with a summary and a history whose measures are linear in time: compare
/// must read them back, interpolate at 100 µs and say which bands they fall in.
#[test]
fn compare_reads_a_run_and_places_it_in_the_bands() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("summary.json"),
        r#"{"name": "case1a-20cppr", "time": 2e-4}"#,
    )
    .unwrap();
    let mut h = String::from(
        "time[s],cycle[-],crater_depth_simple[m],crater_diameter_simple[m],crater_depth_robust[m],\
         crater_diameter_robust[m],beta_boundary_flux[-],beta_cth_v90[-],beta_plane_crossing[-]\n",
    );
    for k in 0..=20 {
        let t = k as f64 * 1e-5;
        // At 100 µs: depth 3.1 cm, diameter 5.0 cm (below the band), β 5 / 4 / 3.
        let w = t / 1e-4;
        h.push_str(&format!(
            "{t:e},{k},{},{},{},{},{},{},{}\n",
            0.031 * w,
            0.05 * w,
            0.031 * w,
            0.05 * w,
            1.0 + 4.0 * w,
            1.0 + 3.0 * w,
            1.0 + 2.0 * w
        ));
    }
    std::fs::write(dir.path().join("history.csv"), h).unwrap();
    let hist = History::read(dir.path()).unwrap();
    let m = hist.at(1e-4).unwrap();
    assert!(close(m.depth, 0.031, 1e-15) && close(m.beta_boundary_flux, 5.0, 1e-12));
    let mid: Measures = hist.at(1.05e-4).unwrap();
    assert!(close(mid.diameter, 0.0525, 1e-15), "{}", mid.diameter);
    assert!(hist.at(3e-4).is_none());
    let text = compare(dir.path()).unwrap();
    println!("{text}");
    assert!(
        text.contains("depth inside, diameter OUTSIDE, β inside"),
        "{text}"
    );
    // Every β definition is placed in the band: CTH's (4) inside, the plane's (3) below it.
    assert!(text.contains("β inside; simple finder"), "{text}");
    assert!(text.contains("β OUTSIDE; β by the plane"), "{text}");
    assert!(text.contains("the run ends before 400 µs"), "{text}");
    // The convergence table of three copies at "5, 10, 20 cppr": no order (equal values).
    let (csv, md) = tables(
        find("case1a").unwrap(),
        &[5, 10, 20],
        &[hist.clone(), hist.clone(), hist],
        &didymos::benchmark::COMPARISON_TIMES,
    );
    assert!(csv.lines().count() == 1 + 5, "{csv}");
    assert!(
        md.contains("| depth (robust) [cm] | 3.100 | 3.100 | 3.100 | - | - | 2.90-3.36 |"),
        "{md}"
    );
}

#[test]
fn compare_on_a_directory_without_a_run_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let e = compare(dir.path()).unwrap_err();
    assert!(e.to_string().contains("summary.json"), "{e}");
}

/// `didymos converge` end to end on a short run: Case 1a at 5 and 10 cppr to 3 µs, one run at
/// a time and then both at once; tables at 1, 2 and 3 µs. Each table value must equal the
/// run's own history interpolated at that time, the files must exist, and the two schedules
/// must give the same tables byte for byte (results do not depend on the thread count).
#[test]
fn converge_tabulates_its_runs() {
    let case = find("case1a").unwrap();
    let set = vec!["run.end_time=3 us".to_string()];
    let times = [1e-6, 2e-6, 3e-6];
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let ra = didymos::benchmark::converge(case, &[10, 5], &set, &times, Some(a.path()), 1)
        .unwrap_or_else(|e| panic!("{e}"));
    didymos::benchmark::converge(case, &[5, 10], &set, &times, Some(b.path()), 2)
        .unwrap_or_else(|e| panic!("{e}"));
    println!("{}", ra.markdown);
    for f in ["convergence.csv", "convergence.md", "convergence.png"] {
        assert!(a.path().join(f).exists(), "{f} missing");
    }
    let csv_a = std::fs::read(a.path().join("convergence.csv")).unwrap();
    let csv_b = std::fs::read(b.path().join("convergence.csv")).unwrap();
    assert!(csv_a == csv_b, "the tables depend on the schedule");
    let h10 = History::read(&a.path().join("case1a-10cppr")).unwrap();
    let text = String::from_utf8(csv_a).unwrap();
    // Row "2e-6,depth (robust),cm,<5 cppr>,<10 cppr>,..."
    let row = text
        .lines()
        .find(|l| l.starts_with("2e-6,depth (robust)"))
        .unwrap_or_else(|| panic!("{text}"));
    let v10: f64 = row.split(',').nth(4).unwrap().parse().unwrap();
    let expect = h10.at(2e-6).unwrap().depth * 100.0;
    assert!(
        (v10 - expect).abs() <= 1e-6 * expect.abs().max(1e-3),
        "{v10} vs {expect}"
    );
    assert_eq!(text.lines().count(), 1 + 3 * 5);
    // Run again into the same directory: both runs are reused (their histories untouched), the
    // tables are the same; a longer end time runs them again.
    let hist_file = a.path().join("case1a-10cppr/history.csv");
    let stamp = std::fs::metadata(&hist_file).unwrap().modified().unwrap();
    didymos::benchmark::converge(case, &[5, 10], &set, &times, Some(a.path()), 1)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        std::fs::metadata(&hist_file).unwrap().modified().unwrap(),
        stamp
    );
    assert!(std::fs::read(a.path().join("convergence.csv")).unwrap() == text.as_bytes());
    let longer = vec!["run.end_time=3.5 us".to_string()];
    didymos::benchmark::converge(case, &[5], &longer, &times, Some(a.path()), 1)
        .unwrap_or_else(|e| panic!("{e}"));
    let h5 = History::read(&a.path().join("case1a-5cppr")).unwrap();
    assert!((h5.end - 3.5e-6).abs() < 1e-12, "{}", h5.end);
}

//! `didymos restart` continues a run bit for bit: the three-level adaptive impact deck (AMR
//! regridding every 4 cycles, the impact diagnostics on) to 6 µs with a checkpoint every 2.5 µs;
//! restarted from its periodic checkpoint (the one at 5 µs, after the one at 2.5 µs was
//! replaced) into another directory, it must write the same history (every row, every digit),
//! the same stations table and the same final plotfile, byte for byte, as the uninterrupted run.
//! A checkpoint of the wrong kind of file is refused with an input error.

use std::path::Path;

#[test]
fn restarted_run_writes_the_uninterrupted_run_bitwise() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("decks/impact-al-rz-amr.toml");
    let set = vec![
        "run.end_time=6 us".to_string(),
        "output.checkpoint_interval=2.5 us".to_string(),
    ];
    let d = didymos_io::deck::load_deck(&deck, &set).unwrap_or_else(|e| panic!("{e}"));
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let full = didymos::run::run_deck(&d, Some(a.path())).unwrap_or_else(|e| panic!("{e}"));
    let ck = a.path().join(didymos::run::CHECKPOINT_FILE);
    assert!(ck.exists() && a.path().join(didymos::run::FINAL_CHECKPOINT_FILE).exists());
    let resumed =
        didymos::run::restart(&ck, None, Some(b.path())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(full.cycles, resumed.cycles);
    assert_eq!(full.time.to_bits(), resumed.time.to_bits());
    assert_eq!(full.cells_per_level, resumed.cells_per_level);
    let last_plot = format!("plt{:05}.vtkhdf", full.plotfiles - 1);
    for f in ["history.csv", "stations.csv", last_plot.as_str()] {
        let x = std::fs::read(a.path().join(f)).unwrap();
        let y = std::fs::read(b.path().join(f)).unwrap();
        assert!(x == y, "{f} differs after the restart");
    }
    println!(
        "{} cycles, {} plotfiles, history {} bytes: identical after the restart",
        full.cycles,
        full.plotfiles,
        std::fs::metadata(a.path().join("history.csv"))
            .unwrap()
            .len()
    );
    // Not a checkpoint: a clear input error, nothing run.
    let e = didymos::run::restart(&a.path().join("history.csv"), None, Some(b.path()))
        .expect_err("a CSV file is not a checkpoint");
    assert!(e.to_string().contains("not a didymos checkpoint"), "{e}");
}

/// Output cadence in cycles (`output.*_cycles`): a history row every 25 cycles besides the
/// rows in time, a plotfile every 100 cycles and a checkpoint every 150 cycles only; the
/// restart from the cycle checkpoint continues bit for bit.
#[test]
fn output_cadence_in_cycles() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("decks/impact-al-rz-amr.toml");
    let set = vec![
        "run.end_time=3 us".to_string(),
        "output.history_interval=1 us".to_string(),
        "output.history_cycles=25".to_string(),
        "output.plot_cycles=100".to_string(),
        "output.checkpoint_cycles=150".to_string(),
    ];
    let d = didymos_io::deck::load_deck(&deck, &set).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.output.plot_interval, None);
    assert_eq!(d.output.checkpoint_interval, None);
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let full = didymos::run::run_deck(&d, Some(a.path())).unwrap_or_else(|e| panic!("{e}"));
    let n = full.cycles;
    assert!(n > 300, "{n} cycles: too few to test the cadence");
    // Plotfiles: the start, every 100 cycles, and the end unless it fell on a multiple.
    let expected_plots = 1 + n / 100 + u64::from(n % 100 != 0);
    assert_eq!(u64::from(full.plotfiles), expected_plots);
    // History: the start row, every 25th cycle, the rows at 1, 2 µs when not on a multiple
    // of 25, and the last row; read the cycle column back.
    let history = std::fs::read_to_string(a.path().join("history.csv")).unwrap();
    let mut lines = history.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let ci = header.iter().position(|h| h.starts_with("cycle")).unwrap();
    let ti = header.iter().position(|h| h.starts_with("time")).unwrap();
    let rows: Vec<(u64, f64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[ci].parse().unwrap(), f[ti].parse().unwrap())
        })
        .collect();
    let by_cycle = rows.iter().filter(|r| r.0 > 0 && r.0 % 25 == 0).count() as u64;
    assert_eq!(by_cycle, n / 25);
    for t in [1e-6, 2e-6] {
        let first_after = rows.iter().find(|r| r.1 >= t * (1.0 - 1e-12)).unwrap();
        assert!(
            first_after.1 < t * 1.2,
            "no row near {t} s: {first_after:?}"
        );
    }
    assert_eq!(rows.last().unwrap().0, n);
    // The checkpoint of cycle 150·⌊(n−1)/150⌋ is the periodic one; restart from it.
    let ck = a.path().join(didymos::run::CHECKPOINT_FILE);
    let info = didymos_io::checkpoint::read_info(&ck).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(info.cycle, 150 * ((n - 1) / 150));
    let resumed =
        didymos::run::restart(&ck, None, Some(b.path())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(resumed.cycles, n);
    for f in ["history.csv", "stations.csv"] {
        let x = std::fs::read(a.path().join(f)).unwrap();
        let y = std::fs::read(b.path().join(f)).unwrap();
        assert!(x == y, "{f} differs after the restart");
    }
    println!(
        "{n} cycles: {} plotfiles, {} history rows ({by_cycle} by cycle), checkpoint at cycle {}",
        full.plotfiles,
        rows.len(),
        info.cycle
    );
}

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

//! Plotfiles read back with the HDF5 library and compared with the state in memory.
//!
//! The expected values are computed here from the blocks' raw per-material storage, by the
//! definitions in the plotfile schema (docs/user-guide/plotfiles.md), not by the writer's code.
//! Arrays that are plain quotients of stored numbers (volume fractions, densities, velocity)
//! are compared bitwise; the weighted averages (pressure, temperature, stress invariant,
//! plastic strain) to 1e-15 relative, the round-off of summing the same terms in another order
//! (the count of bitwise-equal values is printed). Point coordinates are compared bitwise with
//! the geometry's face coordinates.

use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_io::plotfile::{
    cell_arrays, plotfile_path, write_plotfile, PlotMeta, PlotfileError, PLOTFILE_FORMAT,
};
use didymos_physics::eos::{EosSpec, IdealGasParams, StiffenedGasParams};
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, Level, MaterialModel, RegionShape,
    RegionSpec,
};
use hdf5::types::{FixedAscii, TypeDescriptor, VarLenAscii};
use std::path::Path;

/// With `DIDYMOS_KEEP_PLOTFILES=<dir>` set, the tests copy their plotfiles there (for
/// docs/examples/check_plotfile.py).
fn keep(path: &Path, name: &str) {
    if let Some(dir) = std::env::var_os("DIDYMOS_KEEP_PLOTFILES") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        std::fs::copy(path, dir.join(name)).unwrap();
    }
}

/// Relative tolerance of the weighted averages: the same terms summed in another order differ
/// by a few ulp at most (1 ulp = 1.1e-16).
const REL: f64 = 1e-15;

fn stiffened(name: &str, gamma: f64, p_inf: f64, cv: f64, rho0: f64) -> MaterialModel {
    let spec = EosSpec::StiffenedGas(StiffenedGasParams {
        gamma,
        p_inf,
        cv,
        rho0,
        t0: 300.0,
    });
    MaterialModel {
        name: name.into(),
        eos: spec.build().unwrap(),
        shock_slope: 0.5 * (gamma + 1.0),
        p_min: -1e30,
        background: false,
        strength: None,
    }
}

fn background_gas(name: &str) -> MaterialModel {
    let spec = EosSpec::IdealGas(IdealGasParams {
        gamma: 5.0 / 3.0,
        cv: Some(3116.0),
        molar_mass: None,
        rho0: 1e-3,
        t0: 293.15,
    });
    MaterialModel {
        name: name.into(),
        eos: spec.build().unwrap(),
        shock_slope: 4.0 / 3.0,
        p_min: 0.0,
        background: true,
        strength: None,
    }
}

/// Three materials: a target, a projectile (named with a space, which the array keys replace by
/// `_`) and the background gas.
fn materials() -> Vec<MaterialModel> {
    vec![
        stiffened("target", 4.4, 6e8, 4186.0, 1000.0),
        stiffened("al projectile", 3.0, 2.0e10, 900.0, 2700.0),
        background_gas("gas"),
    ]
}

fn refine_box(lo: [f64; 2], hi: [f64; 2], level: u32) -> RegionSpec {
    RegionSpec {
        shape: RegionShape::Box {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        },
        refine: true,
        level,
    }
}

/// An r–z mesh r ∈ [0, 1.6], z ∈ [−0.8, 0.8] m of 8 × 8-cell blocks, level-0 cells of 0.1 m,
/// refined by two boxes to three levels; `nextra` advected fields per material.
fn rz_level(nextra: usize) -> (Level<2>, Vec<u64>) {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, -0.8],
        [1.6, 0.8],
        IntVect::new([16, 16]),
    )
    .unwrap();
    let mut lvl = Level::new(
        geom,
        [8, 8],
        materials(),
        Boundaries::all(Boundary::Reflecting),
        HydroConfig::default(),
        nextra,
    )
    .unwrap();
    let cfg = AmrConfig {
        max_level: 2,
        interfaces: false,
        lohner: None,
        fields: Vec::new(),
        buffer: 0,
        regions: vec![
            refine_box([0.0, -0.5], [0.7, 0.5], 1),
            refine_box([0.0, -0.2], [0.3, 0.3], 2),
        ],
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg).unwrap();
    // One level per regrid; a region tags only below its own level, so stop after two.
    for _ in 0..2 {
        ad.adapt(&mut lvl).unwrap();
    }
    let per_level = ad.cells_per_level();
    assert_eq!(per_level.len(), 3, "three levels: {per_level:?}");
    assert!(per_level.iter().all(|&n| n > 0), "{per_level:?}");
    (lvl, per_level)
}

/// Length of [a, b] ∩ [lo, hi].
fn overlap(a: f64, b: f64, lo: f64, hi: f64) -> f64 {
    (b.min(hi) - a.max(lo)).max(0.0)
}

/// Paints gas everywhere, the target below z = −0.013 m and the projectile (on top) in
/// r < 0.33, −0.03 < z < 0.27 m (r-weighted fractions in r–z, exact for these boxes); the
/// interfaces cut cells on every level, and the projectile's side cuts the target surface, so
/// there are mixed cells of two and of three materials.
fn paint_impact(lvl: &mut Level<2>) {
    lvl.paint(2, 1e-3, 3.0e5, [0.0; 3], &|_, _| 1.0);
    lvl.paint(0, 1000.0, 1.856e6, [0.0, 0.0, 0.0], &|lo, hi| {
        overlap(-1e9, -0.013, lo[1], hi[1]) / (hi[1] - lo[1])
    });
    lvl.paint(1, 2700.0, 2.0e5, [10.0, -5000.0, 0.0], &|lo, hi| {
        let (r0, r1) = (lo[0], hi[0].min(0.33));
        let fr = if r1 > r0 {
            (r1 * r1 - r0 * r0) / (hi[0] * hi[0] - lo[0] * lo[0])
        } else {
            0.0
        };
        fr * overlap(-0.03, 0.27, lo[1], hi[1]) / (hi[1] - lo[1])
    });
}

/// Sets every material's advected fields in every interior cell to values that vary with the
/// material, the field and the cell: deviatoric components in Pa, plastic strain (index 4 in
/// r–z) dimensionless; the gas gets a plastic strain too, which the weighting must ignore
/// where other materials are present.
fn paint_extra(lvl: &mut Level<2>) {
    let nx = lvl.nextra;
    let nm = lvl.nmat();
    let geom = lvl.geom;
    for b in &mut lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let x = geom.cell_center(b.level, c);
            for m in 0..nm {
                for k in 0..nx {
                    let v = ((m + 1) as f64) * 1e6 * ((k as f64 + 1.0) * x[0] - 0.7 * x[1]).sin();
                    b.extra[(m * nx + k) * n + i] = if k == 4 {
                        0.01 * (m + 1) as f64 + x[0].abs()
                    } else {
                        v
                    };
                }
            }
        }
    }
}

/// The expected arrays of one cell, by the schema's definitions.
struct Expect {
    vf: Vec<f64>,
    rho_m: Vec<f64>,
    rho: f64,
    p: f64,
    t: f64,
    vel: [f64; 3],
    svm: f64,
    eps: f64,
}

fn expected<const D: usize>(
    lvl: &Level<D>,
    b: &didymos_physics::hydro::BlockState<D>,
    i: usize,
    shear: &[bool],
    eps_index: usize,
) -> Expect {
    let n = b.ncell();
    let nm = lvl.nmat();
    let v: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
    let mass: f64 = (0..nm).map(|m| b.mass[m * n + i]).sum();
    let vf: Vec<f64> = (0..nm).map(|m| b.vol[m * n + i] / v).collect();
    let rho_m = (0..nm)
        .map(|m| {
            let (vm, mm) = (b.vol[m * n + i], b.mass[m * n + i]);
            if vm > 0.0 && mm > 0.0 {
                mm / vm
            } else {
                0.0
            }
        })
        .collect();
    let present = |m: usize| b.vol[m * n + i] > 1e-6 * v && b.mass[m * n + i] > 0.0;
    // Pressure: volume-weighted over the present materials.
    let (mut pv, mut vv) = (0.0, 0.0);
    for m in (0..nm).filter(|&m| present(m)) {
        let j = m * n + i;
        pv += lvl.materials[m]
            .eos
            .pressure(b.mass[j] / b.vol[j], b.ie[j] / b.mass[j])
            * b.vol[j];
        vv += b.vol[j];
    }
    // Temperature and plastic strain: mass-weighted over the present non-background
    // materials, else over the present background ones.
    let solid: Vec<usize> = (0..nm)
        .filter(|&m| present(m) && !lvl.materials[m].background)
        .collect();
    let set = if solid.is_empty() {
        (0..nm).filter(|&m| present(m)).collect()
    } else {
        solid
    };
    let (mut tw, mut ew, mut w) = (0.0, 0.0, 0.0);
    for &m in &set {
        let j = m * n + i;
        let t = lvl.materials[m]
            .eos
            .temperature(b.mass[j] / b.vol[j], b.ie[j] / b.mass[j]);
        let e = if lvl.nextra > 0 {
            b.extra[(m * lvl.nextra + eps_index) * n + i]
        } else {
            0.0
        };
        tw += b.mass[j] * t;
        ew += b.mass[j] * e;
        w += b.mass[j];
    }
    // √(3 J2) of the volume-fraction-weighted deviator.
    let mut q = 0.0;
    if lvl.nextra > 0 {
        for (k, &is_shear) in shear.iter().enumerate() {
            let s: f64 = (0..nm)
                .map(|m| vf[m] * b.extra[(m * lvl.nextra + k) * n + i])
                .sum();
            q += if is_shear { 2.0 * s * s } else { s * s };
        }
    }
    let mut vel = [0.0; 3];
    for d in 0..D {
        vel[d] = b.mom[d * n + i] / mass;
    }
    Expect {
        vf,
        rho_m,
        rho: mass / v,
        p: if vv > 0.0 { pv / vv } else { 0.0 },
        t: if w > 0.0 { tw / w } else { 0.0 },
        vel,
        svm: (1.5 * q).sqrt(),
        eps: if w > 0.0 { ew / w } else { 0.0 },
    }
}

fn read_f64(g: &hdf5::Group, name: &str) -> Vec<f64> {
    g.dataset(name).unwrap().read_raw::<f64>().unwrap()
}

fn read_strings(g: &hdf5::Group, name: &str) -> Vec<String> {
    g.dataset(name)
        .unwrap()
        .read_raw::<VarLenAscii>()
        .unwrap()
        .iter()
        .map(|s| s.as_str().to_string())
        .collect()
}

fn string_attr(loc: &hdf5::Location, name: &str) -> (TypeDescriptor, String) {
    let a = loc.attr(name).unwrap();
    let td = a.dtype().unwrap().to_descriptor().unwrap();
    let v: FixedAscii<1024> = a.read_scalar().unwrap();
    (td, v.as_str().to_string())
}

/// |a − b| ≤ REL·max(|a|, |b|); counts the bitwise-equal pairs.
struct Close {
    bitwise: usize,
    total: usize,
}

impl Close {
    fn check(&mut self, what: &str, cell: usize, got: f64, want: f64) {
        self.total += 1;
        if got.to_bits() == want.to_bits() {
            self.bitwise += 1;
            return;
        }
        assert!(
            (got - want).abs() <= REL * got.abs().max(want.abs()),
            "{what}, cell {cell}: file {got:e}, expected {want:e}"
        );
    }
}

fn bitwise(what: &str, cell: usize, got: f64, want: f64) {
    assert_eq!(
        got.to_bits(),
        want.to_bits(),
        "{what}, cell {cell}: file {got:e}, expected {want:e}"
    );
}

#[test]
fn rz_amr_plotfile_reads_back_every_array() {
    let (mut lvl, per_level) = rz_level(7);
    paint_impact(&mut lvl);
    paint_extra(&mut lvl);
    lvl.time = 1.25e-6;
    lvl.cycle = 42;
    let dir = tempfile::tempdir().unwrap();
    let path = plotfile_path(dir.path(), 3);
    assert_eq!(path.file_name().unwrap(), "plt00003.vtkhdf");
    let meta = PlotMeta {
        run_name: "plot-test".into(),
        compress: false,
    };
    let stats = write_plotfile(&path, &lvl, &meta).unwrap();
    keep(&path, "test-rz-amr.vtkhdf");
    let leaf_cells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    println!(
        "r–z, 3 levels, {} blocks: {} cells ({per_level:?} per level), {} points, {} arrays, \
         {} bytes, {:.4} s",
        lvl.blocks.len(),
        stats.cells,
        stats.points,
        stats.arrays,
        stats.bytes,
        stats.seconds
    );
    assert_eq!(stats.cells, leaf_cells);
    assert_eq!(per_level.iter().sum::<u64>(), leaf_cells);

    let f = hdf5::File::open(&path).unwrap();
    let root = f.group("VTKHDF").unwrap();
    // Header: Version i64 [1, 0]; Type fixed-length ASCII sized to the text.
    let version: Vec<i64> = root.attr("Version").unwrap().read_raw().unwrap();
    assert_eq!(version, vec![1, 0]);
    let (td, ty) = string_attr(&root, "Type");
    assert_eq!(ty, "UnstructuredGrid");
    assert_eq!(td, TypeDescriptor::FixedAscii(16));

    // Mesh: one partition; the pieces (blocks) add up to the leaf cells.
    let count = |name: &str| -> Vec<i64> { root.dataset(name).unwrap().read_raw().unwrap() };
    assert_eq!(count("NumberOfCells"), vec![leaf_cells as i64]);
    let points_per_block: u64 = lvl
        .blocks
        .iter()
        .map(|b| {
            let s = b.interior.shape();
            ((s.0[0] + 1) * (s.0[1] + 1)) as u64
        })
        .sum();
    assert_eq!(count("NumberOfPoints"), vec![points_per_block as i64]);
    assert_eq!(
        count("NumberOfConnectivityIds"),
        vec![4 * leaf_cells as i64]
    );
    let types: Vec<u8> = root.dataset("Types").unwrap().read_raw().unwrap();
    assert!(types.len() == leaf_cells as usize && types.iter().all(|&t| t == 9));
    let offsets = count("Offsets");
    assert!(offsets.iter().enumerate().all(|(k, &o)| o == 4 * k as i64));
    let conn = count("Connectivity");
    let pts_ds = root.dataset("Points").unwrap();
    assert_eq!(pts_ds.shape(), vec![points_per_block as usize, 3]);
    let pts: Vec<f64> = pts_ds.read_raw().unwrap();

    let cd = root.group("CellData").unwrap();
    let specs = cell_arrays(&lvl).unwrap();
    let mut names = cd.member_names().unwrap();
    names.sort();
    let mut want_names: Vec<String> = specs.iter().map(|a| a.name.clone()).collect();
    want_names.sort();
    assert_eq!(names, want_names, "every cell array, and no other");
    assert_eq!(specs.len(), 2 * 3 + 8);
    for a in &specs {
        let (_, unit) = string_attr(&cd.dataset(&a.name).unwrap(), "units");
        assert_eq!(unit, a.unit, "{}", a.name);
    }
    let keys = ["target", "al_projectile", "gas"];
    let vf: Vec<Vec<f64>> = keys
        .iter()
        .map(|k| read_f64(&cd, &format!("volume_fraction_{k}")))
        .collect();
    let rho_m: Vec<Vec<f64>> = keys
        .iter()
        .map(|k| read_f64(&cd, &format!("density_{k}")))
        .collect();
    let rho = read_f64(&cd, "density");
    let p = read_f64(&cd, "pressure");
    let t = read_f64(&cd, "temperature");
    let vel_ds = cd.dataset("velocity").unwrap();
    assert_eq!(vel_ds.shape(), vec![leaf_cells as usize, 3]);
    let vel: Vec<f64> = vel_ds.read_raw().unwrap();
    let svm = read_f64(&cd, "von_mises_stress");
    let eps = read_f64(&cd, "plastic_strain");
    let level: Vec<i32> = cd.dataset("level").unwrap().read_raw().unwrap();
    let block: Vec<i32> = cd.dataset("block").unwrap().read_raw().unwrap();

    // r–z stress layout [s_rr, s_zz, s_rz, s_tt], plastic strain at 4.
    let shear = [false, false, true, false];
    let mut close = Close {
        bitwise: 0,
        total: 0,
    };
    let (mut mixed3, mut mixed2, mut svm_max) = (0, 0, 0.0f64);
    let mut cell = 0usize;
    for (bi, b) in lvl.blocks.iter().enumerate() {
        let lg = lvl.geom.level(b.level);
        for c in b.interior.cells() {
            let i = b.index(c);
            let e = expected(&lvl, b, i, &shear, 4);
            let present = e.vf.iter().filter(|&&f| f > 1e-6).count();
            mixed3 += usize::from(present == 3);
            mixed2 += usize::from(present == 2);
            for m in 0..3 {
                bitwise("volume fraction", cell, vf[m][cell], e.vf[m]);
                bitwise("material density", cell, rho_m[m][cell], e.rho_m[m]);
            }
            bitwise("density", cell, rho[cell], e.rho);
            for d in 0..3 {
                bitwise("velocity", cell, vel[3 * cell + d], e.vel[d]);
            }
            close.check("pressure", cell, p[cell], e.p);
            close.check("temperature", cell, t[cell], e.t);
            close.check("von Mises stress", cell, svm[cell], e.svm);
            close.check("plastic strain", cell, eps[cell], e.eps);
            svm_max = svm_max.max(e.svm);
            assert_eq!(level[cell], b.level as i32);
            assert_eq!(block[cell], bi as i32);
            // The cell's corners: (r_lo, z_lo), (r_hi, z_lo), (r_hi, z_hi), (r_lo, z_hi).
            let corner = |k: usize| -> [f64; 3] {
                let q = conn[4 * cell + k] as usize;
                [pts[3 * q], pts[3 * q + 1], pts[3 * q + 2]]
            };
            let (r0, r1) = (lg.face_coord(0, c.0[0]), lg.face_coord(0, c.0[0] + 1));
            let (z0, z1) = (lg.face_coord(1, c.0[1]), lg.face_coord(1, c.0[1] + 1));
            for (k, want) in [[r0, z0], [r1, z0], [r1, z1], [r0, z1]].iter().enumerate() {
                let got = corner(k);
                assert!(
                    got[0].to_bits() == want[0].to_bits()
                        && got[1].to_bits() == want[1].to_bits()
                        && got[2] == 0.0,
                    "cell {cell} corner {k}: {got:?}, expected {want:?}"
                );
            }
            cell += 1;
        }
    }
    assert_eq!(cell as u64, leaf_cells);
    println!(
        "{} weighted values, {} bitwise equal; {mixed2} two-material and {mixed3} \
         three-material cells; largest von Mises stress {svm_max:.4e} Pa",
        close.total, close.bitwise
    );
    assert!(mixed2 > 0 && mixed3 > 0, "the test needs mixed cells");
    // One hand-checked cell: pure target, stiffened gas T = (e − p∞/ρ)/c_v =
    // (1.856e6 − 6e8/1000)/4186 = 300.05 K, p = (γ − 1)ρe − γp∞ = 3.6704 GPa.
    let k = (0..cell)
        .find(|&k| vf[0][k] == 1.0 && level[k] == 2)
        .unwrap();
    let t_target = (1.856e6 - 6e8 / 1000.0) / 4186.0;
    let p_target = 3.4 * 1000.0 * 1.856e6 - 4.4 * 6e8;
    assert!(
        (t[k] - t_target).abs() <= 1e-12 * t_target.abs(),
        "{}",
        t[k]
    );
    assert!(
        (p[k] - p_target).abs() <= 1e-12 * p_target.abs(),
        "{}",
        p[k]
    );
    assert_eq!(rho[k], 1000.0);

    // Field data.
    let fd = root.group("FieldData").unwrap();
    assert_eq!(read_f64(&fd, "time"), vec![1.25e-6]);
    let (_, unit) = string_attr(&fd.dataset("time").unwrap(), "units");
    assert_eq!(unit, "s");
    let ints = |name: &str| -> Vec<i64> { fd.dataset(name).unwrap().read_raw().unwrap() };
    assert_eq!(ints("cycle"), vec![42]);
    assert_eq!(ints("dimension"), vec![2]);
    assert_eq!(ints("plotfile_format"), vec![PLOTFILE_FORMAT]);
    let cpl: Vec<u64> = ints("cells_per_level").iter().map(|&n| n as u64).collect();
    assert_eq!(cpl, per_level);
    let bg: Vec<i32> = fd
        .dataset("material_background")
        .unwrap()
        .read_raw()
        .unwrap();
    assert_eq!(bg, vec![0, 0, 1]);
    assert_eq!(read_strings(&fd, "run_name"), vec!["plot-test"]);
    assert_eq!(
        read_strings(&fd, "material_names"),
        vec!["target", "al projectile", "gas"]
    );
    assert_eq!(read_strings(&fd, "material_keys"), keys.to_vec());
    assert_eq!(read_strings(&fd, "coordinate_system"), vec!["axisymmetric"]);
    assert_eq!(read_strings(&fd, "axis_names"), vec!["r", "z"]);

    // No temporary file is left beside the plotfile.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("plt00003.vtkhdf")]);
}

#[test]
fn compressed_plotfile_holds_the_same_values() {
    let (mut lvl, _) = rz_level(7);
    paint_impact(&mut lvl);
    paint_extra(&mut lvl);
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.vtkhdf"), dir.path().join("b.vtkhdf"));
    write_plotfile(&a, &lvl, &PlotMeta::default()).unwrap();
    let meta = PlotMeta {
        compress: true,
        ..PlotMeta::default()
    };
    let sb = write_plotfile(&b, &lvl, &meta).unwrap();
    let (fa, fb) = (hdf5::File::open(&a).unwrap(), hdf5::File::open(&b).unwrap());
    let (ca, cb) = (
        fa.group("VTKHDF/CellData").unwrap(),
        fb.group("VTKHDF/CellData").unwrap(),
    );
    let ds = cb.dataset("density").unwrap();
    assert!(ds.is_chunked(), "compressed datasets are chunked");
    for spec in cell_arrays(&lvl).unwrap() {
        if spec.name == "level" || spec.name == "block" {
            let x: Vec<i32> = ca.dataset(&spec.name).unwrap().read_raw().unwrap();
            let y: Vec<i32> = cb.dataset(&spec.name).unwrap().read_raw().unwrap();
            assert_eq!(x, y, "{}", spec.name);
        } else {
            let (x, y) = (read_f64(&ca, &spec.name), read_f64(&cb, &spec.name));
            assert!(
                x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()),
                "{}",
                spec.name
            );
        }
    }
    println!("compressed: {} bytes", sb.bytes);
}

#[test]
fn strengthless_level_writes_zero_stress_and_strain() {
    let (mut lvl, _) = rz_level(0);
    paint_impact(&mut lvl);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.vtkhdf");
    write_plotfile(&path, &lvl, &PlotMeta::default()).unwrap();
    let f = hdf5::File::open(&path).unwrap();
    let cd = f.group("VTKHDF/CellData").unwrap();
    for name in ["von_mises_stress", "plastic_strain"] {
        let v = read_f64(&cd, name);
        assert_eq!(
            v.len() as u64,
            lvl.blocks.iter().map(|b| b.interior.num_cells()).sum()
        );
        assert!(v.iter().all(|&x| x == 0.0), "{name}");
    }
    // The temperature still follows the weighting rule (no advected fields needed).
    let t = read_f64(&cd, "temperature");
    let mut cell = 0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let e = expected(&lvl, b, b.index(c), &[], 0);
            assert!((t[cell] - e.t).abs() <= REL * e.t.abs(), "cell {cell}");
            cell += 1;
        }
    }
}

/// A uniform planar level of `cells` with blocks of `block`, filled with one stiffened-gas
/// material at 1000 kg/m³ and velocity (100, 200, 300) m/s (the components the mesh has).
fn planar<const D: usize>(cells: [i64; D], block: [i64; D]) -> Level<D> {
    let hi: [f64; D] = std::array::from_fn(|d| 0.5 * cells[d] as f64);
    let geom =
        Geometry::<D>::from_bounds(CoordSys::Cartesian, [0.0; D], hi, IntVect::new(cells)).unwrap();
    let mut lvl = Level::new(
        geom,
        block,
        vec![stiffened("water", 4.4, 6e8, 4186.0, 1000.0)],
        Boundaries::all(Boundary::Outflow),
        HydroConfig::default(),
        0,
    )
    .unwrap();
    lvl.paint(0, 1000.0, 7e5, [100.0, 200.0, 300.0], &|_, _| 1.0);
    lvl
}

/// Checks cell types, point counts, corner positions and the density of a planar plotfile.
fn check_planar<const D: usize>(lvl: &Level<D>, vtk_type: u8) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.vtkhdf");
    let stats = write_plotfile(&path, lvl, &PlotMeta::default()).unwrap();
    keep(&path, &format!("test-planar-{D}d.vtkhdf"));
    let f = hdf5::File::open(&path).unwrap();
    let root = f.group("VTKHDF").unwrap();
    let types: Vec<u8> = root.dataset("Types").unwrap().read_raw().unwrap();
    let ncells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    assert_eq!(types.len() as u64, ncells);
    assert!(types.iter().all(|&t| t == vtk_type));
    let npts: u64 = lvl
        .blocks
        .iter()
        .map(|b| {
            (0..D)
                .map(|d| b.interior.shape().0[d] as u64 + 1)
                .product::<u64>()
        })
        .sum();
    assert_eq!(stats.points, npts);
    let pts: Vec<f64> = root.dataset("Points").unwrap().read_raw().unwrap();
    let conn: Vec<i64> = root.dataset("Connectivity").unwrap().read_raw().unwrap();
    let rho = read_f64(&root.group("CellData").unwrap(), "density");
    let vel = read_f64(&root.group("CellData").unwrap(), "velocity");
    let nc = 1usize << D;
    let mut cell = 0;
    for b in &lvl.blocks {
        let lg = lvl.geom.level(b.level);
        for c in b.interior.cells() {
            // Corner 0 is the low corner, corner nc−2 (the last of the bottom face in 3-D,
            // the opposite corner in 2-D, the high end in 1-D) is high along x.
            let q0 = conn[nc * cell] as usize;
            let q_hi = conn[nc * cell + if D == 3 { 6 } else { nc / 2 }] as usize;
            for d in 0..3 {
                let lo = if d < D { lg.face_coord(d, c.0[d]) } else { 0.0 };
                let hi = if d < D {
                    lg.face_coord(d, c.0[d] + 1)
                } else {
                    0.0
                };
                assert_eq!(pts[3 * q0 + d].to_bits(), lo.to_bits(), "cell {cell} lo");
                assert_eq!(pts[3 * q_hi + d].to_bits(), hi.to_bits(), "cell {cell} hi");
            }
            let (r, u, _) = lvl.mixture(b, b.index(c));
            assert_eq!(rho[cell].to_bits(), r.to_bits());
            for d in 0..3 {
                let want = if d < D { u[d] } else { 0.0 };
                assert_eq!(vel[3 * cell + d].to_bits(), want.to_bits());
            }
            cell += 1;
        }
    }
    // m / V of a full cell painted at 1000 kg/m³.
    assert!(rho.iter().all(|&r| r == 1000.0));
}

#[test]
fn planar_1d_and_3d_plotfiles() {
    // VTK_LINE = 3, VTK_QUAD = 9, VTK_HEXAHEDRON = 12.
    check_planar(&planar([16], [8]), 3);
    check_planar(&planar([8, 12], [4, 4]), 9);
    check_planar(&planar([8, 4, 4], [4, 4, 4]), 12);
}

#[test]
fn failed_write_keeps_the_previous_plotfile() {
    let (mut lvl, _) = rz_level(0);
    paint_impact(&mut lvl);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plt00001.vtkhdf");
    lvl.time = 1.0;
    write_plotfile(&path, &lvl, &PlotMeta::default()).unwrap();
    let before = std::fs::read(&path).unwrap();

    // A write that fails inside the HDF5 library: the temporary name is taken by a directory.
    let tmp = didymos_io::atomic::temporary_path(&path);
    std::fs::create_dir(&tmp).unwrap();
    lvl.time = 2.0;
    let r = write_plotfile(&path, &lvl, &PlotMeta::default());
    assert!(matches!(r, Err(PlotfileError::Hdf5 { .. })), "{r:?}");
    assert_eq!(
        std::fs::read(&path).unwrap(),
        before,
        "previous file intact"
    );
    std::fs::remove_dir(&tmp).unwrap();

    // A write that fails on the disk: the temporary name leads to a full device.
    #[cfg(unix)]
    if Path::new("/dev/full").exists() {
        std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
        let r = write_plotfile(&path, &lvl, &PlotMeta::default());
        assert!(r.is_err(), "writing to a full device must fail");
        assert_eq!(
            std::fs::read(&path).unwrap(),
            before,
            "previous file intact"
        );
        assert!(
            std::fs::symlink_metadata(&tmp).is_err(),
            "the temporary file is removed"
        );
    }

    // A path whose directory cannot be made (its parent is a file): nothing is written.
    let blocker = dir.path().join("not-a-dir");
    std::fs::write(&blocker, b"x").unwrap();
    let r = write_plotfile(&blocker.join("p.vtkhdf"), &lvl, &PlotMeta::default());
    assert!(matches!(r, Err(PlotfileError::Io(_))), "{r:?}");

    // The previous file still reads, with its own time; a good write then replaces it.
    let f = hdf5::File::open(&path).unwrap();
    assert_eq!(
        read_f64(&f.group("VTKHDF/FieldData").unwrap(), "time"),
        vec![1.0]
    );
    drop(f);
    write_plotfile(&path, &lvl, &PlotMeta::default()).unwrap();
    let f = hdf5::File::open(&path).unwrap();
    assert_eq!(
        read_f64(&f.group("VTKHDF/FieldData").unwrap(), "time"),
        vec![2.0]
    );
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, vec!["not-a-dir", "plt00001.vtkhdf"]);
}

#[test]
fn unusable_levels_are_errors_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.vtkhdf");
    // Names that give the same array key.
    let geom =
        Geometry::<1>::from_bounds(CoordSys::Cartesian, [0.0], [1.0], IntVect::new([8])).unwrap();
    let lvl = Level::new(
        geom,
        [8],
        vec![
            stiffened("a b", 4.4, 6e8, 4186.0, 1000.0),
            stiffened("a/b", 4.4, 6e8, 4186.0, 1000.0),
        ],
        Boundaries::all(Boundary::Outflow),
        HydroConfig::default(),
        0,
    )
    .unwrap();
    let r = write_plotfile(&path, &lvl, &PlotMeta::default());
    assert!(matches!(r, Err(PlotfileError::MaterialNames(_))), "{r:?}");
    // Advected fields that stop before the plastic strain (r–z needs 5).
    let (lvl, _) = rz_level(3);
    let r = write_plotfile(&path, &lvl, &PlotMeta::default());
    assert!(
        matches!(
            r,
            Err(PlotfileError::ExtraFields {
                nextra: 3,
                needed: 5,
                ..
            })
        ),
        "{r:?}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn write_time_for_1e5_cells() {
    // 320 × 320 r–z cells in 32 × 32-cell blocks, the three materials of the impact set-up.
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, -0.8],
        [1.6, 0.8],
        IntVect::new([320, 320]),
    )
    .unwrap();
    let mut lvl = Level::new(
        geom,
        [32, 32],
        materials(),
        Boundaries::all(Boundary::Reflecting),
        HydroConfig::default(),
        7,
    )
    .unwrap();
    paint_impact(&mut lvl);
    paint_extra(&mut lvl);
    let dir = tempfile::tempdir().unwrap();
    for compress in [false, true] {
        let meta = PlotMeta {
            run_name: "timing".into(),
            compress,
        };
        let path = dir.path().join(format!("t{}.vtkhdf", u8::from(compress)));
        // The first write warms the page cache and the library; the second is reported.
        write_plotfile(&path, &lvl, &meta).unwrap();
        let s = write_plotfile(&path, &lvl, &meta).unwrap();
        println!(
            "{} cells, {} arrays, compress {compress}: {:.3} s, {:.1} MB ({:.0} MB/s)",
            s.cells,
            s.arrays,
            s.seconds,
            s.bytes as f64 / 1e6,
            s.bytes as f64 / 1e6 / s.seconds
        );
        assert_eq!(s.cells, 102_400);
        let f = hdf5::File::open(&path).unwrap();
        assert_eq!(
            read_f64(&f.group("VTKHDF/CellData").unwrap(), "density").len(),
            102_400
        );
    }
}

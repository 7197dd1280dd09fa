//! Plotfiles: the state of every leaf block in one HDF5 file in the VTKHDF layout (`.vtkhdf`),
//! which `pyvista.read(path)` (VTK's `vtkHDFReader`) opens directly.
//!
//! # Layout
//! The file holds one VTKHDF `UnstructuredGrid` with a single partition: every interior cell of
//! every leaf block becomes one VTK cell (a line in 1-D, a quadrilateral in 2-D, a hexahedron
//! in 3-D) with the corner points of its block's lattice. The leaves of the mesh do not overlap,
//! so nothing is covered and no cell needs hiding; ghost cells are not written. Cells are stored
//! block by block in the level's block order and, within a block, with axis 0 fastest (the
//! block's own storage order). The schema (array names, units, weighting rules) is documented
//! in the user guide (`docs/user-guide/plotfiles.md`) and listed by [`cell_arrays`].
//!
//! Why an unstructured grid rather than a composite of image blocks: a VTKHDF
//! `MultiBlockDataSet` needs its assembly groups to track link creation order, and VTK's reader
//! rejects the file otherwise ("no creation order index to query"), which the HDF5 binding used
//! here cannot set; `OverlappingAMR` files are not opened by `pyvista.read`. The unstructured
//! grid is read by VTK 9.2 on (9.2.6, 9.3.1 and 9.7.2 were tried), is one dataset for the user
//! (no per-block loop) and keeps the refinement level and block as cell arrays.
//!
//! Strings VTK reads (`Type`) are fixed-length ASCII sized to the text, which every VTK version
//! accepts (variable-length string attributes are rejected before VTK 9.5). Field-data strings
//! are variable-length ASCII datasets (VTK reads them as string arrays).
//!
//! Files are written under a temporary name and renamed once complete and flushed to disk
//! ([`crate::atomic`]).
//!
//! Format reference: Kitware, "VTKHDF file format specification" (VTK documentation;
//! `UnstructuredGrid`, cell and field data, as in version 1.0).

use crate::atomic::{write_via_temporary, AtomicError, WriteError};
use didymos_amr::{CoordSys, IndexBox, IntVect};
use didymos_physics::hydro::Level;
use didymos_physics::state;
use hdf5::types::{FixedAscii, TypeDescriptor, VarLenAscii};
use hdf5::{Group, H5Type, Location};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Version of this plotfile schema, written as field data `plotfile_format`. Raised when an
/// array changes meaning or name.
pub const PLOTFILE_FORMAT: i64 = 1;

/// VTKHDF version written in `/VTKHDF/Version`: 1.0 has everything used here (unstructured
/// grids, cell and field data, the `Type` attribute), and VTK 9.2, the first to read `Type`,
/// warns about any later version.
pub const VTKHDF_VERSION: [i64; 2] = [1, 0];

/// Threshold on a material's share of a cell's volume (dimensionless) above which it counts in
/// the cell's temperature and plastic strain, the rule of the mixture pressure
/// ([`Level::mixture`]).
pub const PRESENT_FRACTION: f64 = 1e-6;

/// Rows per chunk of a compressed dataset.
const CHUNK_ROWS: usize = 1 << 16;

/// VTK cell types: `VTK_LINE`, `VTK_QUAD`, `VTK_HEXAHEDRON`.
const VTK_CELL_TYPE: [u8; 3] = [3, 9, 12];

/// Corners of a cell as offsets from its low corner, in VTK's order for the hexahedron; the
/// quadrilateral takes the first four (counter-clockwise), the line the first two.
const CORNERS: [[i64; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [1, 1, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [1, 1, 1],
    [0, 1, 1],
];

/// What the run adds to the state it writes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlotMeta {
    /// Run name (deck `run.name`), written as field data `run_name`.
    pub run_name: String,
    /// Compress the datasets (chunks of 65 536 rows, shuffle + deflate level 1). Deflate runs
    /// in one thread; it pays where fields are sparse (background gas, zero stress), see the
    /// user guide's measured sizes and times. Off by default.
    pub compress: bool,
}

/// What a write produced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotStats {
    /// Cells written (the interior cells of all leaf blocks).
    pub cells: u64,
    /// Points written (each block's lattice of cell corners).
    pub points: u64,
    /// Cell arrays written.
    pub arrays: usize,
    /// Size of the file, bytes.
    pub bytes: u64,
    /// Wall time of the write (arrays, file, flush to disk and rename), s.
    pub seconds: f64,
}

/// Element type of a cell array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArrayKind {
    /// 64-bit float.
    F64,
    /// 32-bit signed integer.
    I32,
}

/// One cell array of the plotfile.
#[derive(Clone, Debug, PartialEq)]
pub struct CellArray {
    /// Dataset name under `/VTKHDF/CellData`.
    pub name: String,
    /// Components per cell (3 for vectors).
    pub components: usize,
    /// Unit (SI symbol; `1` for dimensionless), the dataset's `units` attribute.
    pub unit: &'static str,
    /// One-line definition, the dataset's `description` attribute.
    pub description: String,
    /// Element type.
    pub kind: ArrayKind,
}

/// Error writing a plotfile.
#[derive(Debug, thiserror::Error)]
pub enum PlotfileError {
    /// HDF5 library error.
    #[error("HDF5 error writing {path}: {source}")]
    Hdf5 {
        /// File being written.
        path: PathBuf,
        /// Library error.
        #[source]
        source: hdf5::Error,
    },
    /// File system error (creating the directory, flushing, renaming).
    #[error(transparent)]
    Io(#[from] WriteError),
    /// Two materials' names give the same array name, or a name gives none.
    #[error("material names {0}")]
    MaterialNames(String),
    /// The level's advected fields do not hold the deviatoric stress and plastic strain.
    #[error(
        "the level carries {nextra} advected fields per material; the plotfile needs 0 or at \
         least {needed} ({fields})"
    )]
    ExtraFields {
        /// Fields per material in the level.
        nextra: usize,
        /// Fields the stress invariant and plastic strain need.
        needed: usize,
        /// Their names.
        fields: String,
    },
    /// The mesh cannot be written: more than 3 dimensions, or more blocks than the 32-bit
    /// `block` array numbers.
    #[error("unsupported mesh for a plotfile: {0}")]
    Unsupported(String),
}

/// The plotfile name of output number `n` in `dir`: `plt00042.vtkhdf` (the `.vtkhdf` extension
/// selects VTK's HDF reader in pyvista and ParaView; `.h5` would not).
pub fn plotfile_path(dir: &Path, n: u32) -> PathBuf {
    dir.join(format!("plt{n:05}.vtkhdf"))
}

/// Keys of the materials in array names: the deck name with every character outside
/// `A–Z a–z 0–9 _ -` replaced by `_` (VTK array names must not contain `/` or `.`).
///
/// # Errors
/// [`PlotfileError::MaterialNames`] if a name is empty or two names give the same key.
pub fn material_keys(names: &[&str]) -> Result<Vec<String>, PlotfileError> {
    let keys: Vec<String> = names
        .iter()
        .map(|n| {
            n.chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect()
        })
        .collect();
    for (i, k) in keys.iter().enumerate() {
        if k.is_empty() {
            return Err(PlotfileError::MaterialNames(format!(
                "must not be empty (material {i})"
            )));
        }
        if let Some(j) = keys[..i].iter().position(|o| o == k) {
            return Err(PlotfileError::MaterialNames(format!(
                "`{}` and `{}` both give the array key `{k}`; rename one",
                names[j], names[i]
            )));
        }
    }
    Ok(keys)
}

/// The cell arrays a plotfile of `lvl` holds, in the order written.
///
/// # Errors
/// [`PlotfileError::MaterialNames`] as [`material_keys`].
pub fn cell_arrays<const D: usize>(lvl: &Level<D>) -> Result<Vec<CellArray>, PlotfileError> {
    let names: Vec<&str> = lvl.materials.iter().map(|m| m.name.as_str()).collect();
    let keys = material_keys(&names)?;
    let f64a = |name: String, components, unit, description: String| CellArray {
        name,
        components,
        unit,
        description,
        kind: ArrayKind::F64,
    };
    let mut v = Vec::with_capacity(2 * keys.len() + 9);
    for (k, name) in keys.iter().zip(&names) {
        v.push(f64a(
            format!("volume_fraction_{k}"),
            1,
            "1",
            format!("volume of material `{name}` / cell volume"),
        ));
    }
    for (k, name) in keys.iter().zip(&names) {
        v.push(f64a(
            format!("density_{k}"),
            1,
            "kg/m^3",
            format!("density of material `{name}` (0 where it holds no volume or mass)"),
        ));
    }
    v.push(f64a(
        "density".into(),
        1,
        "kg/m^3",
        "mixture density: cell mass / cell volume".into(),
    ));
    v.push(f64a(
        "pressure".into(),
        1,
        "Pa",
        "mixture pressure: volume-weighted over materials above 1e-6 of the cell volume".into(),
    ));
    v.push(f64a(
        "temperature".into(),
        1,
        "K",
        "mass-weighted over non-background materials above 1e-6 of the cell volume \
         (background materials if only they are present; 0 in an empty cell)"
            .into(),
    ));
    v.push(f64a(
        "velocity".into(),
        3,
        "m/s",
        "mixture velocity: momentum / mass; r-z: (u_r, u_z, 0)".into(),
    ));
    v.push(f64a(
        "von_mises_stress".into(),
        1,
        "Pa",
        "sqrt(3 J2) of the volume-fraction-weighted deviatoric stress (0 without strength)".into(),
    ));
    v.push(f64a(
        "plastic_strain".into(),
        1,
        "1",
        "equivalent plastic strain, weighted as the temperature (0 without strength)".into(),
    ));
    v.push(CellArray {
        name: "level".into(),
        components: 1,
        unit: "1",
        description: "refinement level of the cell's block (0 coarsest)".into(),
        kind: ArrayKind::I32,
    });
    v.push(CellArray {
        name: "block".into(),
        components: 1,
        unit: "1",
        description: "index of the cell's block in the mesh's block order".into(),
        kind: ArrayKind::I32,
    });
    Ok(v)
}

/// The plotfile's arrays, computed from the level.
struct Fields {
    /// `nmat × ncells`, material-major.
    vf: Vec<f64>,
    /// `nmat × ncells`, material-major.
    rho_m: Vec<f64>,
    rho: Vec<f64>,
    p: Vec<f64>,
    t: Vec<f64>,
    /// `3 × ncells`, interleaved per cell.
    vel: Vec<f64>,
    svm: Vec<f64>,
    eps: Vec<f64>,
    level: Vec<i32>,
    block: Vec<i32>,
}

/// The mesh as VTK cells.
struct Mesh {
    /// `3 × npoints`, interleaved.
    points: Vec<f64>,
    connectivity: Vec<i64>,
    offsets: Vec<i64>,
    types: Vec<u8>,
}

/// Stress layout of the advected fields: which components are normal (weight ½ in J2) and
/// which shear (weight 1), and where the plastic strain lies.
struct StressLayout {
    nextra: usize,
    /// `true` for a shear component `s_ab`, a ≠ b.
    shear: Vec<bool>,
    eps: usize,
}

fn stress_layout<const D: usize>(lvl: &Level<D>) -> Result<Option<StressLayout>, PlotfileError> {
    if lvl.nextra == 0 {
        return Ok(None);
    }
    let axisym = lvl.geom.coord() == CoordSys::Axisymmetric;
    let comps = state::stress_components(D, axisym);
    let all = state::extra_fields(D, axisym);
    let eps = all
        .iter()
        .position(|&f| f == "plastic_strain")
        .unwrap_or(all.len());
    if lvl.nextra <= eps {
        return Err(PlotfileError::ExtraFields {
            nextra: lvl.nextra,
            needed: eps + 1,
            fields: all[..(eps + 1).min(all.len())].join(", "),
        });
    }
    // Names are `s_ab`: a shear component has two different axis letters.
    let shear = comps
        .iter()
        .map(|c| {
            let b = c.as_bytes();
            b.len() == 4 && b[2] != b[3]
        })
        .collect();
    Ok(Some(StressLayout {
        nextra: lvl.nextra,
        shear,
        eps,
    }))
}

fn compute_fields<const D: usize>(
    lvl: &Level<D>,
    layout: Option<&StressLayout>,
    ncells: usize,
) -> Fields {
    let nm = lvl.nmat();
    let mut f = Fields {
        vf: vec![0.0; nm * ncells],
        rho_m: vec![0.0; nm * ncells],
        rho: Vec::with_capacity(ncells),
        p: Vec::with_capacity(ncells),
        t: Vec::with_capacity(ncells),
        vel: Vec::with_capacity(3 * ncells),
        svm: Vec::with_capacity(ncells),
        eps: Vec::with_capacity(ncells),
        level: Vec::with_capacity(ncells),
        block: Vec::with_capacity(ncells),
    };
    let ncomp = layout.map_or(0, |l| l.shear.len());
    let mut s_mean = [0.0f64; 8];
    let mut out = 0usize;
    for (bi, b) in lvl.blocks.iter().enumerate() {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let (rho, u, p) = lvl.mixture(b, i);
            let mut vsum = 0.0;
            for m in 0..nm {
                vsum += b.vol[m * n + i];
            }
            // Temperature and plastic strain: mass-weighted over the present materials, the
            // non-background ones where there are any.
            let (mut tw, mut ew, mut w) = (0.0, 0.0, 0.0);
            let (mut tw_bg, mut ew_bg, mut w_bg) = (0.0, 0.0, 0.0);
            s_mean[..ncomp].fill(0.0);
            for m in 0..nm {
                let j = m * n + i;
                let (vm, mm) = (b.vol[j], b.mass[j]);
                if vsum > 0.0 {
                    f.vf[m * ncells + out] = vm / vsum;
                }
                if vm > 0.0 && mm > 0.0 {
                    let rho_m = mm / vm;
                    f.rho_m[m * ncells + out] = rho_m;
                    if vm > PRESENT_FRACTION * vsum {
                        let t = lvl.materials[m].eos.temperature(rho_m, b.ie[j] / mm);
                        let e = layout.map_or(0.0, |l| b.extra[(m * l.nextra + l.eps) * n + i]);
                        if lvl.materials[m].background {
                            tw_bg += mm * t;
                            ew_bg += mm * e;
                            w_bg += mm;
                        } else {
                            tw += mm * t;
                            ew += mm * e;
                            w += mm;
                        }
                    }
                }
                if let Some(l) = layout {
                    if vsum > 0.0 {
                        let frac = vm / vsum;
                        for (k, s) in s_mean[..ncomp].iter_mut().enumerate() {
                            *s += frac * b.extra[(m * l.nextra + k) * n + i];
                        }
                    }
                }
            }
            let (t, e) = if w > 0.0 {
                (tw / w, ew / w)
            } else if w_bg > 0.0 {
                (tw_bg / w_bg, ew_bg / w_bg)
            } else {
                (0.0, 0.0)
            };
            // sqrt(3 J2), J2 = ½ s:s with each shear component counted twice.
            let svm = match layout {
                Some(l) => {
                    let mut q = 0.0;
                    for (k, &s) in s_mean[..ncomp].iter().enumerate() {
                        q += if l.shear[k] { 2.0 * s * s } else { s * s };
                    }
                    (1.5 * q).sqrt()
                }
                None => 0.0,
            };
            f.rho.push(rho);
            f.p.push(p);
            f.t.push(t);
            for d in 0..3 {
                f.vel.push(if d < D { u[d] } else { 0.0 });
            }
            f.svm.push(svm);
            f.eps.push(e);
            f.level.push(b.level as i32);
            f.block.push(bi as i32);
            out += 1;
        }
    }
    f
}

/// The box of corner points of a box of cells.
fn point_box<const D: usize>(cells: &IndexBox<D>) -> IndexBox<D> {
    IndexBox::new(cells.lo(), cells.hi() + IntVect::new([1; D]))
}

fn compute_mesh<const D: usize>(lvl: &Level<D>, ncells: usize, npoints: usize) -> Mesh {
    let nc = 1usize << D;
    let mut m = Mesh {
        points: Vec::with_capacity(3 * npoints),
        connectivity: Vec::with_capacity(nc * ncells),
        offsets: Vec::with_capacity(ncells + 1),
        types: vec![VTK_CELL_TYPE[D - 1]; ncells],
    };
    m.offsets.push(0);
    let mut base = 0i64;
    for b in &lvl.blocks {
        let lg = lvl.geom.level(b.level);
        let pb = point_box(&b.interior);
        for q in pb.cells() {
            for d in 0..3 {
                m.points
                    .push(if d < D { lg.face_coord(d, q.0[d]) } else { 0.0 });
            }
        }
        let lo = b.interior.lo();
        let ps = pb.shape();
        let mut stride = [0i64; 3];
        let mut s = 1i64;
        for d in 0..D {
            stride[d] = s;
            s *= ps.0[d];
        }
        for c in b.interior.cells() {
            for corner in &CORNERS[..nc] {
                let mut k = base;
                for d in 0..D {
                    k += (c.0[d] - lo.0[d] + corner[d]) * stride[d];
                }
                m.connectivity.push(k);
            }
            m.offsets.push(m.connectivity.len() as i64);
        }
        base += pb.num_cells() as i64;
    }
    m
}

/// Writes the plotfile of `lvl` to `path` (atomically: temporary name, flush to disk, rename).
///
/// The previous file at `path`, if any, is replaced only by a complete file; on error it is
/// left as it was and no temporary file remains.
///
/// # Errors
/// [`PlotfileError::MaterialNames`] for material names that do not give distinct array keys,
/// [`PlotfileError::ExtraFields`] for a level whose advected fields lack the stress layout of
/// [`didymos_physics::state::extra_fields`], [`PlotfileError::Io`] and
/// [`PlotfileError::Hdf5`] for failures of the file system or the HDF5 library.
pub fn write_plotfile<const D: usize>(
    path: &Path,
    lvl: &Level<D>,
    meta: &PlotMeta,
) -> Result<PlotStats, PlotfileError> {
    let started = Instant::now();
    if !(1..=3).contains(&D) {
        return Err(PlotfileError::Unsupported(format!("{D} dimensions")));
    }
    let arrays = cell_arrays(lvl)?;
    let names: Vec<&str> = lvl.materials.iter().map(|m| m.name.as_str()).collect();
    let keys = material_keys(&names)?;
    let layout = stress_layout(lvl)?;
    let ncells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    let npoints: u64 = lvl
        .blocks
        .iter()
        .map(|b| point_box(&b.interior).num_cells())
        .sum();
    if lvl.blocks.len() > i32::MAX as usize {
        return Err(PlotfileError::Unsupported(format!(
            "{} blocks",
            lvl.blocks.len()
        )));
    }
    let (ncells, npoints) = (ncells as usize, npoints as usize);
    let fields = compute_fields(lvl, layout.as_ref(), ncells);
    let mesh = compute_mesh(lvl, ncells, npoints);
    let strings = FieldStrings::new(lvl, meta, &names, &keys);

    let write = |tmp: &Path| -> Result<(), Inner> {
        let file = hdf5::File::create(tmp)?;
        {
            let root = file.create_group("VTKHDF")?;
            root.new_attr_builder()
                .with_data(&VTKHDF_VERSION[..])
                .create("Version")?;
            str_attr(&root, "Type", "UnstructuredGrid")?;
            let z = meta.compress;
            put(&root, "NumberOfPoints", &[npoints as i64], 1, false)?;
            put(&root, "NumberOfCells", &[ncells as i64], 1, false)?;
            let nconn = mesh.connectivity.len() as i64;
            put(&root, "NumberOfConnectivityIds", &[nconn], 1, false)?;
            put(&root, "Points", &mesh.points, 3, z)?;
            put(&root, "Connectivity", &mesh.connectivity, 1, z)?;
            put(&root, "Offsets", &mesh.offsets, 1, z)?;
            put(&root, "Types", &mesh.types, 1, z)?;

            let cd = root.create_group("CellData")?;
            str_attr(&cd, "Scalars", "density")?;
            str_attr(&cd, "Vectors", "velocity")?;
            let nm = lvl.nmat();
            for (k, a) in arrays.iter().enumerate() {
                let ds = match a.name.as_str() {
                    _ if k < nm => put(&cd, &a.name, &fields.vf[k * ncells..][..ncells], 1, z)?,
                    _ if k < 2 * nm => {
                        let m = k - nm;
                        put(&cd, &a.name, &fields.rho_m[m * ncells..][..ncells], 1, z)?
                    }
                    "density" => put(&cd, &a.name, &fields.rho, 1, z)?,
                    "pressure" => put(&cd, &a.name, &fields.p, 1, z)?,
                    "temperature" => put(&cd, &a.name, &fields.t, 1, z)?,
                    "velocity" => put(&cd, &a.name, &fields.vel, 3, z)?,
                    "von_mises_stress" => put(&cd, &a.name, &fields.svm, 1, z)?,
                    "plastic_strain" => put(&cd, &a.name, &fields.eps, 1, z)?,
                    "level" => put(&cd, &a.name, &fields.level, 1, z)?,
                    "block" => put(&cd, &a.name, &fields.block, 1, z)?,
                    other => return Err(Inner::H5(format!("no data for array {other}").into())),
                };
                str_attr(&ds, "units", a.unit)?;
                str_attr(&ds, "description", &a.description)?;
            }

            let fd = root.create_group("FieldData")?;
            let ds = put(&fd, "time", &[lvl.time], 1, false)?;
            str_attr(&ds, "units", "s")?;
            put(&fd, "cycle", &[lvl.cycle as i64], 1, false)?;
            put(&fd, "dimension", &[D as i64], 1, false)?;
            put(&fd, "plotfile_format", &[PLOTFILE_FORMAT], 1, false)?;
            let bg: Vec<i32> = lvl.materials.iter().map(|m| m.background as i32).collect();
            put(&fd, "material_background", &bg, 1, false)?;
            let per_level = cells_per_level(lvl);
            put(&fd, "cells_per_level", &per_level, 1, false)?;
            for (name, values) in &strings.0 {
                fd.new_dataset_builder()
                    .with_data(values.as_slice())
                    .create(name.as_str())?;
            }
        }
        file.flush()?;
        file.close()?;
        // The rename must not land before the data: flush the file to the disk first.
        std::fs::File::open(tmp)
            .and_then(|f| f.sync_all())
            .map_err(Inner::Io)?;
        Ok(())
    };
    write_via_temporary(path, write).map_err(|e| match e {
        AtomicError::Io(e) => PlotfileError::Io(e),
        AtomicError::Inner(Inner::H5(source)) => PlotfileError::Hdf5 {
            path: path.to_path_buf(),
            source,
        },
        AtomicError::Inner(Inner::Io(source)) => PlotfileError::Io(WriteError {
            path: path.to_path_buf(),
            source,
        }),
    })?;
    let bytes = std::fs::metadata(path)
        .map_err(|source| WriteError {
            path: path.to_path_buf(),
            source,
        })?
        .len();
    Ok(PlotStats {
        cells: ncells as u64,
        points: npoints as u64,
        arrays: arrays.len(),
        bytes,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Interior cells per refinement level, levels 0 to the finest present.
fn cells_per_level<const D: usize>(lvl: &Level<D>) -> Vec<i64> {
    let top = lvl.blocks.iter().map(|b| b.level).max().unwrap_or(0) as usize;
    let mut v = vec![0i64; top + 1];
    for b in &lvl.blocks {
        v[b.level as usize] += b.interior.num_cells() as i64;
    }
    v
}

/// The string field data, as variable-length ASCII (non-ASCII characters become `?`).
struct FieldStrings(Vec<(String, Vec<VarLenAscii>)>);

impl FieldStrings {
    fn new<const D: usize>(
        lvl: &Level<D>,
        meta: &PlotMeta,
        names: &[&str],
        keys: &[String],
    ) -> Self {
        let axisym = lvl.geom.coord() == CoordSys::Axisymmetric;
        let axes: &[&str] = if axisym {
            &["r", "z"]
        } else {
            &["x", "y", "z"][..D]
        };
        let list = |v: &[&str]| v.iter().map(|s| ascii_lossy(s)).collect::<Vec<_>>();
        let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
        Self(vec![
            ("run_name".into(), list(&[meta.run_name.as_str()])),
            ("material_names".into(), list(names)),
            ("material_keys".into(), list(&keys)),
            (
                "coordinate_system".into(),
                list(&[if axisym { "axisymmetric" } else { "cartesian" }]),
            ),
            ("axis_names".into(), list(axes)),
        ])
    }
}

fn ascii_lossy(s: &str) -> VarLenAscii {
    let bytes: Vec<u8> = s
        .chars()
        .map(|c| {
            if c.is_ascii() && c != '\0' {
                c as u8
            } else {
                b'?'
            }
        })
        .collect();
    // Every byte is ASCII and non-NUL, which is all `from_ascii` checks.
    VarLenAscii::from_ascii(&bytes).unwrap_or_default()
}

/// Failure inside the writer.
enum Inner {
    H5(hdf5::Error),
    Io(std::io::Error),
}

impl From<hdf5::Error> for Inner {
    fn from(e: hdf5::Error) -> Self {
        Inner::H5(e)
    }
}

/// A scalar fixed-length ASCII attribute sized to the text (what VTK's own files use).
fn str_attr(loc: &Location, name: &str, s: &str) -> Result<(), hdf5::Error> {
    let v = FixedAscii::<1024>::from_ascii(s.as_bytes())
        .map_err(|e| hdf5::Error::from(format!("attribute {name}: {e}")))?;
    loc.new_attr_builder()
        .empty_as(&TypeDescriptor::FixedAscii(s.len().max(1)))
        .create(name)?
        .write_scalar(&v)
}

/// A dataset of `data.len() / comps` rows of `comps` components (1-D if `comps` is 1),
/// contiguous or, with `compress`, chunked with shuffle and deflate level 1.
fn put<T: H5Type>(
    g: &Group,
    name: &str,
    data: &[T],
    comps: usize,
    compress: bool,
) -> Result<hdf5::Dataset, hdf5::Error> {
    let rows = data.len() / comps;
    let mut b = g.new_dataset::<T>();
    if compress && rows > 0 {
        let c = rows.min(CHUNK_ROWS);
        b = if comps == 1 {
            b.chunk(c)
        } else {
            b.chunk((c, comps))
        };
        b = b.shuffle().deflate(1);
    }
    let ds = if comps == 1 {
        b.shape(rows).create(name)?
    } else {
        b.shape((rows, comps)).create(name)?
    };
    ds.write_raw(data)?;
    Ok(ds)
}

//! The run driver: turns a deck into a hydro level, runs it to the end time and writes the run
//! directory — the resolved deck, `history.csv`, `summary.json` and PNG plots of the fields.

use crate::error::CommandError;
use crate::fieldplot;
use crate::impact::{ImpactDiagnostics, ImpactRow};
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_io::atomic::write_bytes;
use didymos_io::deck::{BoundarySide, Deck, Region};
use didymos_io::plotfile::{plotfile_path, write_plotfile, PlotMeta};
use didymos_physics::eos::Eos;
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, InflowFunction, InflowState, Level,
    MaterialModel, RegionShape, RegionSpec, SweepParams, TagField, Totals,
};
use didymos_physics::state;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a finished run reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    /// Run name.
    pub name: String,
    /// Output directory.
    pub directory: String,
    /// Simulated time reached, s.
    pub time: f64,
    /// Cycles taken.
    pub cycles: u64,
    /// Cells of the mesh at the end.
    pub cells: u64,
    /// Cells per refinement level at the end (one entry without refinement).
    pub cells_per_level: Vec<u64>,
    /// Wall time, s.
    pub wall_seconds: f64,
    /// Cell updates (cells × cycles) per second per rayon thread.
    pub cell_updates_per_second_per_core: f64,
    /// Rayon threads used.
    pub threads: usize,
    /// Largest relative change of a material's mass, closed with the boundary budget.
    pub mass_error: f64,
    /// Relative change of total energy, closed with the boundary budget.
    pub energy_error: f64,
    /// Share of cycles whose step each limit set: cfl, volume_change, growth, end_time.
    pub dt_limit_shares: [f64; 4],
    /// Mass that left through the boundary, kg per material (per radian in r–z).
    pub mass_out: Vec<f64>,
    /// Energy the background fill's temperature floor added less what its speed caps removed,
    /// as a fraction of the initial total energy (decision note 0010).
    pub fill_energy_fraction: f64,
    /// Wall time per phase, s: ghost filling, the sweeps, the coarse–fine flux correction and
    /// the regrids (the rest of `wall_seconds` is time steps, tagging, diagnostics and output).
    pub phase_seconds: PhaseSeconds,
    /// Plotfiles written.
    pub plotfiles: u32,
    /// Wall time spent writing them, s.
    pub plotfile_seconds: f64,
    /// Peak resident memory of the process so far, bytes (Linux `VmHWM`; absent elsewhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_memory_bytes: Option<u64>,
    /// The impact diagnostics at the end, with a `[diagnostics]` section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact: Option<ImpactSummary>,
}

/// Wall time per phase of a run, s.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct PhaseSeconds {
    /// Ghost filling.
    pub ghost_fill: f64,
    /// The directional sweeps.
    pub sweeps: f64,
    /// The coarse–fine flux correction.
    pub flux_correction: f64,
    /// Regrids.
    pub regrid: f64,
}

/// The key impact results of a run (`[diagnostics]`).
#[derive(Clone, Debug, serde::Serialize)]
pub struct ImpactSummary {
    /// The impactor's momentum along the impact axis, kg m/s (per radian in r–z).
    pub impactor_momentum: f64,
    /// Height of the ejecta plane above the surface, m.
    pub ejecta_plane: f64,
    /// The last history row's measures.
    pub last: ImpactRow,
    /// The row of the largest β by the boundary flux.
    pub beta_boundary_flux_max: ImpactRow,
}

/// What the run driver keeps in a checkpoint besides the mesh state, so that a restart writes
/// the same history, plotfiles and diagnostics as the uninterrupted run.
#[derive(serde::Serialize, serde::Deserialize)]
struct DriverState {
    history: String,
    t0: Totals,
    // Infinite when the cadence is in cycles only, which JSON numbers cannot hold.
    #[serde(with = "f64_bits")]
    next_history: f64,
    #[serde(with = "f64_bits")]
    next_plot: f64,
    #[serde(with = "f64_bits")]
    next_checkpoint: f64,
    plot_n: u32,
    plotted_at: f64,
    cell_updates: f64,
    impact: Option<crate::impact::ImpactState>,
    // The largest step so far, for the collapse test (0 in checkpoints written before it).
    #[serde(default, with = "f64_bits")]
    dt_peak: f64,
}

/// A step below this share of the largest step of the run so far is a collapse: the run stops
/// with a diagnosis instead of crawling on (a physical run's step varies by far less; a tangled
/// or runaway cell takes it down by many orders of magnitude).
pub const DT_COLLAPSE: f64 = 1e-6;

/// An `f64` kept in JSON by its bits: exact, and infinities allowed.
mod f64_bits {
    pub fn serialize<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(v.to_bits())
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        <u64 as serde::Deserialize>::deserialize(d).map(f64::from_bits)
    }
}

/// Name of the periodic checkpoint a run keeps in its directory (overwritten atomically each
/// time): after a kill, the run restarts from it losing only the steps since.
pub const CHECKPOINT_FILE: &str = "checkpoint.ckpt";

/// Name of the checkpoint of the last state of a run that failed (to inspect it).
pub const FAILED_CHECKPOINT_FILE: &str = "checkpoint_failed.ckpt";

/// Name of the checkpoint of the end state (to continue a finished run to a later time).
pub const FINAL_CHECKPOINT_FILE: &str = "checkpoint_final.ckpt";

/// Runs a deck. `out` overrides the deck's output directory.
pub fn run_deck(deck: &Deck, out: Option<&Path>) -> Result<RunSummary, CommandError> {
    let mesh = deck.mesh.as_ref().ok_or_else(|| {
        CommandError::Input("the deck has no [mesh] section: `didymos run` needs one".into())
    })?;
    match mesh.lo.len() {
        1 => run_dim::<1>(deck, out, None),
        2 => run_dim::<2>(deck, out, None),
        d => Err(CommandError::Input(format!(
            "{d}-D meshes are not available yet (1-D and 2-D are)"
        ))),
    }
}

fn input<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> CommandError + '_ {
    move |e| CommandError::Input(format!("{what}: {e}"))
}

/// Specific internal energy (J/kg) of a material at density `rho` for the thermal state
/// given by at most one of energy, temperature, pressure; the EOS reference state otherwise.
fn thermal_energy(
    eos: &dyn Eos,
    rho: f64,
    energy: Option<f64>,
    temperature: Option<f64>,
    pressure: Option<f64>,
) -> Result<f64, String> {
    if let Some(e) = energy {
        return Ok(e);
    }
    if let Some(t) = temperature {
        return Ok(eos.energy_at_temperature(rho, t));
    }
    if let Some(p) = pressure {
        // Newton on p(ρ, e) = P; every model has ∂p/∂e > 0.
        let mut e = eos.reference_energy();
        for _ in 0..100 {
            let pt = eos.evaluate(rho, e);
            let r = pt.p - p;
            if r.abs() <= 1e-12 * p.abs().max(1.0) {
                return Ok(e);
            }
            if pt.dp_de <= 0.0 {
                break;
            }
            e -= r / pt.dp_de;
        }
        return Err(format!(
            "no internal energy gives p = {p:e} Pa at ρ = {rho:e} kg/m³ for this EOS"
        ));
    }
    Ok(eos.energy_at_temperature(
        rho,
        eos.temperature(eos.reference_density(), eos.reference_energy()),
    ))
}

/// Continues the run of the checkpoint at `path` to the end time of its deck, or to
/// `end_time` (a time string, e.g. "40 us") when given; `out` is the output directory
/// (default: the checkpoint's).
/// The continuation is bit for bit the uninterrupted run.
pub fn restart(
    path: &Path,
    end_time: Option<String>,
    out: Option<&Path>,
) -> Result<RunSummary, CommandError> {
    use didymos_io::checkpoint::{read_checkpoint, read_info};
    let bad = |e: didymos_io::checkpoint::CheckpointError| CommandError::Input(e.to_string());
    let info = read_info(path).map_err(bad)?;
    let mut set = Vec::new();
    if let Some(t) = end_time {
        set.push(format!("run.end_time={t}"));
    }
    let deck =
        didymos_io::deck::parse_deck(&format!("{} (its deck)", path.display()), &info.deck, &set)
            .map_err(|e| CommandError::Input(e.to_string()))?;
    let dir = out
        .map(Path::to_path_buf)
        .or_else(|| path.parent().map(Path::to_path_buf));
    match info.dims {
        1 => run_dim::<1>(
            &deck,
            dir.as_deref(),
            Some(read_checkpoint::<1>(path).map_err(bad)?),
        ),
        2 => run_dim::<2>(
            &deck,
            dir.as_deref(),
            Some(read_checkpoint::<2>(path).map_err(bad)?),
        ),
        d => Err(CommandError::Input(format!(
            "{}: a {d}-D checkpoint",
            path.display()
        ))),
    }
}

fn run_dim<const D: usize>(
    deck: &Deck,
    out: Option<&Path>,
    resume: Option<didymos_io::checkpoint::Checkpoint<D>>,
) -> Result<RunSummary, CommandError> {
    let started = Instant::now();
    let mesh = deck.mesh.as_ref().expect("checked by run_deck");
    let t_end = deck
        .run
        .end_time
        .ok_or_else(|| CommandError::Input("run.end_time is required for a run".into()))?;
    let coord = mesh.geometry;
    let axisym = coord == CoordSys::Axisymmetric;
    let lo: [f64; D] = std::array::from_fn(|d| mesh.lo[d]);
    let hi: [f64; D] = std::array::from_fn(|d| mesh.hi[d]);
    let cells: [i64; D] = std::array::from_fn(|d| mesh.cells[d]);
    let block: [i64; D] = std::array::from_fn(|d| mesh.block[d]);
    let geom =
        Geometry::<D>::from_bounds(coord, lo, hi, IntVect::new(cells)).map_err(input("mesh"))?;

    // Materials as the solver sees them.
    let mut models = Vec::with_capacity(deck.materials.len());
    for m in &deck.materials {
        let eos = m
            .eos
            .build()
            .map_err(|e| CommandError::Input(format!("material `{}`: eos.{e}", m.name)))?;
        let strength = match &m.strength {
            didymos_physics::strength::StrengthSpec::None => None,
            spec => Some(spec.build().map_err(|e| {
                CommandError::Input(format!("material `{}`: strength.{e}", m.name))
            })?),
        };
        models.push(MaterialModel {
            name: m.name.clone(),
            eos,
            shock_slope: m.shock_slope.unwrap_or_else(|| m.eos.shock_slope()),
            p_min: if m.background { 0.0 } else { f64::NEG_INFINITY },
            background: m.background,
            strength,
        });
    }
    let index_of = |name: &str| -> Result<usize, CommandError> {
        deck.materials
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| CommandError::Input(format!("no material named `{name}`")))
    };

    // Boundaries.
    let sides = [
        [&deck.boundaries.x_lo, &deck.boundaries.x_hi],
        [&deck.boundaries.y_lo, &deck.boundaries.y_hi],
        [&deck.boundaries.z_lo, &deck.boundaries.z_hi],
    ];
    let side = |s: &BoundarySide| -> Result<Boundary, CommandError> {
        Ok(match s {
            BoundarySide::Reflecting => Boundary::Reflecting,
            BoundarySide::Outflow => Boundary::Outflow,
            BoundarySide::Periodic => Boundary::Periodic,
            BoundarySide::Absorbing => Boundary::Absorbing,
            BoundarySide::Inflow(f) => {
                let m = index_of(&f.material)?;
                let eos = models[m].eos.as_ref();
                let energy = thermal_energy(eos, f.density, f.energy, f.temperature, f.pressure)
                    .map_err(input("inflow"))?;
                let mut velocity = [0.0; 3];
                for (v, &x) in velocity.iter_mut().zip(&f.velocity) {
                    *v = x;
                }
                Boundary::Inflow(InflowState {
                    material: m,
                    density: f.density,
                    energy,
                    velocity,
                })
            }
        })
    };
    let mut blo = Vec::with_capacity(D);
    let mut bhi = Vec::with_capacity(D);
    for s in sides.iter().take(D) {
        blo.push(side(s[0])?);
        bhi.push(side(s[1])?);
    }
    let boundaries = Boundaries::<D> {
        lo: std::array::from_fn(|d| blo[d].clone()),
        hi: std::array::from_fn(|d| bhi[d].clone()),
    };
    let h = &deck.hydro;
    // The update from the defaults keeps settings the deck does not expose (the scheme grows
    // options) at their values.
    #[allow(clippy::needless_update)]
    let config = HydroConfig {
        cfl: h.cfl,
        max_volume_change: h.max_volume_change,
        dt_growth: h.dt_growth,
        dt_start_fraction: h.dt_start_fraction,
        sweep: SweepParams {
            closure: h.closure,
            passive_fraction: h.passive_fraction,
            fill_speed_cap: h.fill_speed_cap.unwrap_or(f64::INFINITY),
            mixed_cell_yield: h.mixed_cell_yield,
        },
        ..HydroConfig::default()
    };
    // The advected per-material fields (deviatoric stress, plastic strain, damage,
    // distension) are carried only when a material has a model that uses them: in a
    // strengthless run they would be two thirds of every ghost copy and remap flux, and all
    // constant (decision note 0013).
    let nextra = if models.iter().any(|m| m.strength.is_some()) {
        state::extra_fields(D, axisym).len()
    } else {
        0
    };
    let far_field = if sides
        .iter()
        .take(D)
        .flatten()
        .any(|s| **s == BoundarySide::Absorbing)
    {
        Some(far_field(deck, &models, &index_of)?)
    } else {
        None
    };
    let mut lvl = Level::<D>::new(geom, block, models, boundaries, config, nextra)
        .map_err(|e| CommandError::Input(format!("mesh: {e}")))?;
    if let Some(f) = far_field {
        lvl.set_far_field_function(f);
    }
    // The initial state: zero, distension 1 in every material's slot (dense materials), then
    // the regions in deck order. Redone on each initial refinement so that the geometry is
    // painted at the finest resolution it gets.
    let initialise = |lvl: &mut Level<D>| -> Result<(), CommandError> {
        let _span = tracing::info_span!("initialise").entered();
        let di = state::distension_index(D, axisym);
        let nm = lvl.nmat();
        let nx = lvl.nextra;
        for b in &mut lvl.blocks {
            let n = b.ncell();
            for v in [&mut b.mom, &mut b.vol, &mut b.mass, &mut b.ie, &mut b.extra] {
                v.fill(0.0);
            }
            if nx > di {
                for m in 0..nm {
                    b.extra[(m * nx + di) * n..(m * nx + di + 1) * n].fill(1.0);
                }
            }
        }
        for (k, r) in deck.regions.iter().enumerate() {
            paint_region(lvl, r, index_of(&r.material)?, axisym)
                .map_err(|e| CommandError::Input(format!("regions[{k}]: {e}")))?;
        }
        lvl.fill_ghosts();
        Ok(())
    };
    if resume.is_none() {
        initialise(&mut lvl)?;
    }
    let a = &deck.amr;
    let mut adaptor = if a.max_level > 0 {
        let mut refine_materials = Vec::new();
        for name in &a.refine_materials {
            refine_materials.push(index_of(name)?);
        }
        let config = AmrConfig {
            max_level: a.max_level,
            regrid_interval: a.regrid_interval,
            buffer: a.buffer as usize,
            refine_materials,
            interfaces: a.interfaces,
            lohner: (a.lohner_refine < 1.0).then_some((a.lohner_refine, a.lohner_derefine)),
            mixed_cells: a.mixed_cells,
            fields: a
                .fields
                .iter()
                .map(|f| {
                    if f == "pressure" {
                        TagField::Pressure
                    } else {
                        TagField::Density
                    }
                })
                .collect(),
            gradient: a.gradient_refine.zip(a.gradient_derefine),
            shock_level: a.shock_level,
            regions: a
                .regions
                .iter()
                .map(|r| RegionSpec {
                    shape: match (&r.lo, &r.hi, &r.center, r.radius) {
                        (Some(lo), Some(hi), _, _) => RegionShape::Box {
                            lo: lo.clone(),
                            hi: hi.clone(),
                        },
                        (_, _, Some(c), Some(radius)) => RegionShape::Ball {
                            center: c.clone(),
                            radius,
                        },
                        // The deck reader admits only the two forms.
                        _ => RegionShape::Ball {
                            center: vec![0.0; D],
                            radius: 0.0,
                        },
                    },
                    refine: r.kind == "refine",
                    level: r.level,
                })
                .collect(),
        };
        let mut ad = Adaptor::new(&mut lvl, config).map_err(input("amr"))?;
        for _ in 0..if resume.is_none() { a.max_level } else { 0 } {
            if !ad.adapt(&mut lvl).map_err(input("amr"))? {
                break;
            }
            initialise(&mut lvl)?;
        }
        Some(ad)
    } else {
        None
    };

    // Output directory.
    let dir = out
        .map(Path::to_path_buf)
        .or_else(|| deck.output.directory.as_ref().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("out").join(&deck.run.name));
    write_bytes(
        &dir.join("deck.resolved.toml"),
        deck.resolved_toml().as_bytes(),
    )?;

    let threads = rayon::current_num_threads();
    let ncells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    tracing::info!(
        run = %deck.run.name,
        cells = ncells,
        blocks = lvl.blocks.len(),
        threads,
        "starting: end time {t_end:e} s, output {}",
        dir.display()
    );
    // A restart: the mesh, the adaptor's tree and the driver's state as the checkpoint kept
    // them (decision note 0015).
    let mut driver: Option<DriverState> = None;
    if let Some(ck) = resume {
        let bad = |e: didymos_physics::hydro::RestoreError| {
            CommandError::Input(format!("checkpoint: {e}"))
        };
        lvl.restore(ck.level).map_err(bad)?;
        match (adaptor.as_mut(), ck.adaptor) {
            (Some(ad), Some(s)) => ad.restore(s, &lvl).map_err(bad)?,
            (None, None) => {}
            _ => {
                return Err(CommandError::Input(
                    "checkpoint: its [amr] setting differs from the deck's".into(),
                ))
            }
        }
        driver = Some(serde_json::from_slice(&ck.driver).map_err(|e| {
            CommandError::Input(format!("checkpoint: the run driver's state: {e}"))
        })?);
    }
    let t0 = match &driver {
        Some(s) => s.t0.clone(),
        None => lvl.totals(),
    };
    let mut impact = match (&deck.diagnostics, &driver) {
        (
            Some(spec),
            Some(DriverState {
                impact: Some(st), ..
            }),
        ) => Some(ImpactDiagnostics::from_state(spec, &lvl, st)?),
        (Some(spec), _) => Some(ImpactDiagnostics::new(spec, &mut lvl)?),
        (None, _) => None,
    };
    let out = &deck.output;
    // Levels of the history's cell counts: every level the deck allows.
    let levels = deck.amr.max_level + 1;
    let history_dt = match (out.history_interval, out.history_cycles) {
        (Some(t), _) => t,
        (None, Some(_)) => f64::INFINITY,
        (None, None) => t_end / 200.0,
    };
    // Whether a cadence in cycles is due at this cycle.
    let cycle_due = |every: Option<u64>, cycle: u64| every.is_some_and(|n| cycle % n == 0);
    let plot_meta = PlotMeta {
        run_name: deck.run.name.clone(),
        compress: false,
    };
    let plot_dt = deck.output.plot_interval.unwrap_or(f64::INFINITY);
    let mut plot_n = 0u32;
    let mut plot_seconds = 0.0;
    let mut write_plot = |lvl: &Level<D>, n: &mut u32| -> Result<(), CommandError> {
        let _span = tracing::debug_span!("plotfile").entered();
        let st = write_plotfile(&plotfile_path(&dir, *n), lvl, &plot_meta)
            .map_err(|e| CommandError::Failed(format!("plotfile: {e}")))?;
        plot_seconds += st.seconds;
        *n += 1;
        Ok(())
    };
    let ckpt_dt = deck.output.checkpoint_interval.unwrap_or(f64::INFINITY);
    let (
        mut history,
        mut next_history,
        mut next_plot,
        mut plotted_at,
        mut next_ckpt,
        mut cell_updates,
        mut dt_peak,
    );
    if let Some(s) = driver.take() {
        history = s.history;
        next_history = s.next_history;
        next_plot = s.next_plot;
        plotted_at = s.plotted_at;
        next_ckpt = s.next_checkpoint;
        plot_n = s.plot_n;
        cell_updates = s.cell_updates;
        dt_peak = s.dt_peak;
    } else {
        write_plot(&lvl, &mut plot_n)?;
        next_plot = plot_dt;
        plotted_at = lvl.time;
        next_ckpt = ckpt_dt;
        cell_updates = 0.0f64;
        dt_peak = 0.0f64;
        history = String::new();
        history_header(&mut history, &lvl, levels);
        if impact.is_some() {
            ImpactDiagnostics::header(&mut history);
        }
        history.push('\n');
        history_row(&mut history, &lvl, levels, &t0, &t0, 0.0);
        if let Some(d) = impact.as_mut() {
            d.row(&mut history, &lvl)?;
        }
        history.push('\n');
        next_history = history_dt;
    }
    // The driver's state now, for a checkpoint.
    macro_rules! driver_state {
        () => {
            DriverState {
                history: history.clone(),
                t0: t0.clone(),
                next_history,
                next_plot,
                next_checkpoint: next_ckpt,
                plot_n,
                plotted_at,
                cell_updates,
                impact: impact.as_ref().map(|d| d.state()),
                dt_peak,
            }
        };
    }
    let resolved = deck.resolved_toml();
    // Writes the checkpoint of the state now (atomically; the previous one stays until the
    // new one is complete).
    let checkpoint = |lvl: &Level<D>,
                      adaptor: &Option<Adaptor<D>>,
                      s: DriverState,
                      name: &str|
     -> Result<(), CommandError> {
        let _span = tracing::debug_span!("checkpoint").entered();
        let driver = serde_json::to_vec(&s)
            .map_err(|e| CommandError::Failed(format!("checkpoint: driver state: {e}")))?;
        let ck = didymos_io::checkpoint::Checkpoint {
            deck: resolved.clone(),
            level: lvl.snapshot(),
            adaptor: adaptor.as_ref().map(|a| a.snapshot()),
            driver,
        };
        didymos_io::checkpoint::write_checkpoint(&dir.join(name), &ck)
            .map_err(|e| CommandError::Failed(format!("checkpoint: {e}")))?;
        Ok(())
    };
    let mut last_log = Instant::now();
    let progress_bar = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let _run_span = tracing::info_span!("run", name = %deck.run.name).entered();
    while lvl.time < t_end {
        let step = lvl.advance(t_end).map_err(|e| {
            format!(
                "the run went non-physical: {e} (block {}, cell {:?})",
                e.block, e.cell
            )
        });
        let step = step.and_then(|dt| {
            let collapsed = dt < DT_COLLAPSE * dt_peak && lvl.time < t_end;
            dt_peak = dt_peak.max(dt);
            if collapsed {
                let (block, cell, why) = lvl.time_step_report();
                Err(format!(
                    "the time step collapsed to {dt:.3e} s (largest so far {:.3e} s) at cycle {}, \
                     t = {:e} s; block {block}, cell {cell:?}: {why}",
                    dt_peak, lvl.cycle, lvl.time
                ))
            } else {
                Ok(dt)
            }
        });
        let dt = match step {
            Ok(dt) => dt,
            Err(what) => {
                // Keep what was learned: the history so far, a plot, a plotfile and a
                // checkpoint of the last state to inspect (or to restart from with other
                // settings).
                let _ = write_bytes(&dir.join("history.csv"), history.as_bytes());
                let _ = fieldplot::write_fields(&lvl, &dir.join("fields_failed.png"));
                let _ = write_plotfile(&dir.join("plt_failed.vtkhdf"), &lvl, &plot_meta);
                let s = driver_state!();
                let _ = checkpoint(&lvl, &adaptor, s, FAILED_CHECKPOINT_FILE);
                return Err(CommandError::Failed(format!(
                    "{what}; the history, fields_failed.png, plt_failed.vtkhdf and \
                     {FAILED_CHECKPOINT_FILE} are in {}",
                    dir.display()
                )));
            }
        };
        if let Some(d) = impact.as_mut() {
            d.stations.record(&lvl);
        }
        cell_updates += lvl
            .blocks
            .iter()
            .map(|b| b.interior.num_cells())
            .sum::<u64>() as f64;
        if let Some(ad) = adaptor.as_mut() {
            if lvl.cycle % ad.config().regrid_interval == 0 {
                let _span = tracing::debug_span!("regrid").entered();
                ad.adapt(&mut lvl).map_err(|e| {
                    CommandError::Failed(format!("regrid at cycle {}: {e}", lvl.cycle))
                })?;
            }
        }
        let history_due = lvl.time >= next_history * (1.0 - 1e-12);
        if history_due || cycle_due(out.history_cycles, lvl.cycle) || lvl.time >= t_end {
            let t = lvl.totals();
            history_row(&mut history, &lvl, levels, &t0, &t, dt);
            if let Some(d) = impact.as_mut() {
                let _span = tracing::debug_span!("diagnostics").entered();
                d.row(&mut history, &lvl)?;
            }
            history.push('\n');
            if history_due {
                next_history += history_dt;
            }
        }
        let plot_due = lvl.time >= next_plot * (1.0 - 1e-12);
        if plot_due || cycle_due(out.plot_cycles, lvl.cycle) {
            write_plot(&lvl, &mut plot_n)?;
            plotted_at = lvl.time;
            if plot_due {
                next_plot += plot_dt;
            }
        }
        let ckpt_due = lvl.time >= next_ckpt * (1.0 - 1e-12);
        if (ckpt_due || cycle_due(out.checkpoint_cycles, lvl.cycle)) && lvl.time < t_end {
            if ckpt_due {
                next_ckpt += ckpt_dt;
            }
            let s = driver_state!();
            checkpoint(&lvl, &adaptor, s, CHECKPOINT_FILE)?;
        }
        // On a terminal a progress line redrawn in place five times a second; otherwise (a
        // log file, a batch job) a plain log line every 5 s.
        let every = if progress_bar { 0.2 } else { 5.0 };
        if last_log.elapsed().as_secs_f64() > every {
            last_log = Instant::now();
            let el = started.elapsed().as_secs_f64();
            let eta = el * (t_end - lvl.time) / lvl.time.max(1e-300);
            if progress_bar {
                let cells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
                let frac = (lvl.time / t_end).clamp(0.0, 1.0);
                let filled = (frac * 30.0) as usize;
                let _ = write!(
                    std::io::stderr(),
                    "\r[{}{}] {:5.1} %  t {:.3e} s  cycle {}  cells {}  wall {:.0} s  eta {:.0} s ",
                    "#".repeat(filled),
                    ".".repeat(30 - filled),
                    100.0 * frac,
                    lvl.time,
                    lvl.cycle,
                    cells,
                    el,
                    eta
                );
                continue;
            }
            tracing::info!(
                "t = {:.4e} s ({:.1} %), cycle {}, dt {:.3e} s, wall {:.0} s, eta {:.0} s",
                lvl.time,
                100.0 * lvl.time / t_end,
                lvl.cycle,
                dt,
                el,
                eta
            );
            // Where the step is set, for a run that crawls: one scan of the level per log
            // line (every 5 s), only when asked for with `--log debug`.
            if tracing::enabled!(tracing::Level::DEBUG) {
                let (block, cell, why) = lvl.time_step_report();
                tracing::debug!("time step set in block {block}, cell {cell:?}: {why}");
            }
        }
    }
    if progress_bar {
        let _ = writeln!(std::io::stderr());
    }
    if plotted_at < lvl.time {
        write_plot(&lvl, &mut plot_n)?;
        plotted_at = lvl.time;
    }
    // The final checkpoint: a finished run can be continued to a later end time.
    if ckpt_dt.is_finite() || out.checkpoint_cycles.is_some() {
        let s = driver_state!();
        checkpoint(&lvl, &adaptor, s, FINAL_CHECKPOINT_FILE)?;
    }
    let wall = started.elapsed().as_secs_f64();
    let t1 = lvl.totals();
    let (mass_error, energy_error) = lvl.closure_errors(&t0, &t1);
    let counts = lvl.dt_limit_counts;
    let total: u64 = counts.iter().sum::<u64>().max(1);
    let shares = counts.map(|c| c as f64 / total as f64);
    tracing::info!(
        "finished: {} cycles in {wall:.1} s; time-step limits: CFL {:.1} %, volume change {:.1} %, \
         growth {:.1} %, end time {:.1} %",
        lvl.cycle,
        100.0 * shares[0],
        100.0 * shares[1],
        100.0 * shares[2],
        100.0 * shares[3]
    );
    write_bytes(&dir.join("history.csv"), history.as_bytes())?;
    if let Some(d) = &impact {
        write_bytes(&dir.join("stations.csv"), d.stations_csv::<D>().as_bytes())?;
        d.write_plot::<D>(&dir.join("impact.png"), &deck.run.name)
            .map_err(|e| CommandError::Failed(e.to_string()))?;
    }
    fieldplot::write_fields(&lvl, &dir.join("fields.png"))?;
    let summary = RunSummary {
        name: deck.run.name.clone(),
        directory: dir.display().to_string(),
        time: lvl.time,
        cycles: lvl.cycle,
        cells: lvl.blocks.iter().map(|b| b.interior.num_cells()).sum(),
        cells_per_level: cells_per_level(&lvl),
        wall_seconds: wall,
        cell_updates_per_second_per_core: cell_updates / wall.max(1e-9) / threads as f64,
        threads,
        mass_error,
        energy_error,
        dt_limit_shares: shares,
        mass_out: lvl.budget.mass.clone(),
        fill_energy_fraction: lvl.budget.fill_energy / t0.energy().abs().max(1e-300),
        phase_seconds: PhaseSeconds {
            ghost_fill: lvl.phase_seconds.ghost_fill,
            sweeps: lvl.phase_seconds.sweeps,
            flux_correction: lvl.phase_seconds.flux_correction,
            regrid: lvl.phase_seconds.regrid,
        },
        plotfiles: plot_n,
        plotfile_seconds: plot_seconds,
        peak_memory_bytes: peak_memory(),
        impact: impact.as_ref().and_then(|d| {
            let last = *d.rows.last()?;
            let max = d
                .rows
                .iter()
                .copied()
                .max_by(|a, b| a.beta_boundary_flux.total_cmp(&b.beta_boundary_flux))?;
            Some(ImpactSummary {
                impactor_momentum: d.impactor_momentum,
                ejecta_plane: d.plane_height,
                last,
                beta_boundary_flux_max: max,
            })
        }),
    };
    let json = serde_json::to_string_pretty(&summary).unwrap_or_default();
    write_bytes(&dir.join("summary.json"), json.as_bytes())?;
    Ok(summary)
}

/// Cells per refinement level of the mesh.
fn cells_per_level<const D: usize>(lvl: &Level<D>) -> Vec<u64> {
    let mut out = Vec::new();
    for b in &lvl.blocks {
        let l = b.level as usize;
        if out.len() <= l {
            out.resize(l + 1, 0);
        }
        out[l] += b.interior.num_cells();
    }
    out
}

/// The process's peak resident set size, bytes, from `/proc/self/status` (Linux).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn history_header<const D: usize>(s: &mut String, lvl: &Level<D>, levels: u32) {
    let _ = write!(s, "time[s],cycle[-],dt[s],cells[-]");
    for l in 0..levels {
        let _ = write!(s, ",cells_level{l}[-]");
    }
    for m in &lvl.materials {
        let _ = write!(s, ",mass_{}[kg],internal_energy_{}[J]", m.name, m.name);
    }
    let axes = ["x", "y", "z"];
    for a in axes.iter().take(D) {
        let _ = write!(s, ",momentum_{a}[kg*m/s]");
    }
    let _ = write!(
        s,
        ",kinetic_energy[J],total_energy[J],energy_out[J],plastic_work[J],mass_out[kg],mass_error[-],energy_error[-]"
    );
}

fn history_row<const D: usize>(
    s: &mut String,
    lvl: &Level<D>,
    levels: u32,
    t0: &Totals,
    t: &Totals,
    dt: f64,
) {
    let cells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    let _ = write!(s, "{:.9e},{},{:.6e},{}", lvl.time, lvl.cycle, dt, cells);
    for l in 0..levels {
        let n: u64 = lvl
            .blocks
            .iter()
            .filter(|b| b.level == l)
            .map(|b| b.interior.num_cells())
            .sum();
        let _ = write!(s, ",{n}");
    }
    for m in 0..lvl.nmat() {
        let _ = write!(s, ",{:.12e},{:.12e}", t.mass[m], t.internal[m]);
    }
    for d in 0..D {
        let _ = write!(s, ",{:.12e}", t.momentum[d]);
    }
    let b = &lvl.budget;
    let (dm, de) = lvl.closure_errors(t0, t);
    let _ = write!(
        s,
        ",{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.3e},{:.3e}",
        t.kinetic,
        t.energy(),
        b.energy(),
        b.plastic_work,
        b.mass.iter().sum::<f64>(),
        dm,
        de
    );
}

/// The medium beyond the absorbing sides: at a ghost cell's centre, the last deck region (in
/// deck order, as they are painted) that contains it, at that region's density, energy and
/// velocity (a radial velocity field is taken as rest). Point-sampled: a ghost cell straddling
/// an interface takes the material at its centre.
fn far_field<const D: usize>(
    deck: &Deck,
    models: &[MaterialModel],
    index_of: &dyn Fn(&str) -> Result<usize, CommandError>,
) -> Result<InflowFunction<D>, CommandError> {
    let mut media = Vec::with_capacity(deck.regions.len());
    for (k, r) in deck.regions.iter().enumerate() {
        let m = index_of(&r.material)?;
        let eos = models[m].eos.as_ref();
        let density = r.density.unwrap_or_else(|| eos.reference_density());
        let energy = thermal_energy(eos, density, r.energy, r.temperature, r.pressure)
            .map_err(|e| CommandError::Input(format!("regions[{k}]: {e}")))?;
        let mut velocity = [0.0; 3];
        if r.radial_velocity.is_none() {
            for (v, &x) in velocity.iter_mut().zip(&r.velocity) {
                *v = x;
            }
        }
        let state = InflowState {
            material: m,
            density,
            energy,
            velocity,
        };
        media.push((r.geometry.clone(), state));
    }
    Ok(InflowFunction(Box::new(move |_, _, x: [f64; D], _| {
        let mut p = [0.0; 3];
        p[..D].copy_from_slice(&x);
        media
            .iter()
            .rev()
            .find(|(g, _)| g.as_ref().is_none_or(|g| g.contains(p, D)))
            .map_or(
                InflowState {
                    material: 0,
                    density: 0.0,
                    energy: 0.0,
                    velocity: [0.0; 3],
                },
                |(_, st)| st.clone(),
            )
    })))
}

/// Paints one deck region onto the level.
fn paint_region<const D: usize>(
    lvl: &mut Level<D>,
    r: &Region,
    m: usize,
    axisym: bool,
) -> Result<(), String> {
    let eos = lvl.materials[m].eos.as_ref();
    let rho = r.density.unwrap_or_else(|| eos.reference_density());
    let samples = r.samples;
    let shape = r.geometry.clone();
    let frac = move |lo: [f64; 3], hi: [f64; 3]| -> f64 {
        match &shape {
            None => 1.0,
            Some(s) => s.cell_fraction(lo, hi, D, axisym, samples).unwrap_or(0.0),
        }
    };
    let e = match r.deposit_energy {
        Some(total) => {
            // Spread the deposit over the region's mass: e = E / Σ f ρ V.
            let mass = region_mass(lvl, rho, &frac);
            if mass <= 0.0 {
                return Err("deposit_energy: the region covers no cell".into());
            }
            total / mass
        }
        None => thermal_energy(eos, rho, r.energy, r.temperature, r.pressure)?,
    };
    let mut vel = [0.0; 3];
    for (v, &x) in vel.iter_mut().zip(&r.velocity) {
        *v = x;
    }
    match r.radial_velocity {
        None => lvl.paint(m, rho, e, vel, &frac),
        Some(speed) => {
            lvl.paint(m, rho, e, [0.0; 3], &frac);
            // Add the momentum of a radial velocity field to the painted part of each cell.
            let origin: [f64; 3] =
                std::array::from_fn(|d| r.radial_origin.get(d).copied().unwrap_or(0.0));
            let geom = lvl.geom;
            let dx = geom.cell_size(0);
            for b in &mut lvl.blocks {
                let n = b.ncell();
                for c in b.interior.cells() {
                    let ctr = geom.cell_center(0, c);
                    let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
                    let mut dist2 = 0.0;
                    for d in 0..D {
                        lo[d] = ctr[d] - 0.5 * dx[d];
                        hi[d] = ctr[d] + 0.5 * dx[d];
                        dist2 += (ctr[d] - origin[d]).powi(2);
                    }
                    let f = frac(lo, hi);
                    if f <= 0.0 || dist2 <= 0.0 {
                        continue;
                    }
                    let mass = f * rho * geom.cell_volume(0, c);
                    let i = b.index(c);
                    for d in 0..D {
                        b.mom[d * n + i] += mass * speed * (ctr[d] - origin[d]) / dist2.sqrt();
                    }
                }
            }
        }
    }
    Ok(())
}

fn region_mass<const D: usize>(
    lvl: &Level<D>,
    rho: f64,
    frac: &dyn Fn([f64; 3], [f64; 3]) -> f64,
) -> f64 {
    let geom = &lvl.geom;
    let dx = geom.cell_size(0);
    let mut mass = 0.0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let ctr = geom.cell_center(0, c);
            let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
            for d in 0..D {
                lo[d] = ctr[d] - 0.5 * dx[d];
                hi[d] = ctr[d] + 0.5 * dx[d];
            }
            mass += frac(lo, hi) * rho * geom.cell_volume(0, c);
        }
    }
    mass
}

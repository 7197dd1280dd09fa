//! The impact diagnostics of a run with a `[diagnostics]` section: both crater finders, the
//! three β and the ejecta, one set per history row (history columns in `docs/user-guide/
//! decks.md`, definitions in `docs/theory/crater.md` and `docs/theory/beta.md`).

use crate::error::CommandError;
use didymos_amr::CoordSys;
use didymos_io::deck::DiagnosticsSpec;
use didymos_physics::diag::{
    crater_robust, crater_simple, default_lines, Beta, BetaTally, CraterSize, CraterSpec, Stations,
};
use didymos_physics::hydro::Level;
use std::fmt::Write as _;

/// One history row's diagnostics.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ImpactRow {
    /// Simulated time, s.
    pub time: f64,
    /// Crater depth by the simple finder, m.
    pub depth_simple: f64,
    /// Crater diameter by the simple finder, m.
    pub diameter_simple: f64,
    /// Crater depth by the robust finder, m.
    pub depth_robust: f64,
    /// Crater diameter by the robust finder, m.
    pub diameter_robust: f64,
    /// β by the ejecta above the surface plus the boundary flux.
    pub beta_boundary_flux: f64,
    /// β by CTH's lost mass × 90th-percentile speed.
    pub beta_cth_v90: f64,
    /// β by the upward crossings of the ejecta plane.
    pub beta_plane_crossing: f64,
    /// Ejected mass: non-fill mass above the surface moving up plus what left above it, kg
    /// (per radian in r–z).
    pub ejected_mass: f64,
}

/// The deck's target materials as indices into the level's materials.
fn target_indices<const D: usize>(
    spec: &DiagnosticsSpec,
    lvl: &Level<D>,
) -> Result<Vec<usize>, CommandError> {
    spec.target
        .iter()
        .map(|name| {
            lvl.materials
                .iter()
                .position(|m| &m.name == name)
                .ok_or_else(|| {
                    CommandError::Input(format!("diagnostics.target: no material `{name}`"))
                })
        })
        .collect()
}

/// The diagnostics' state over a run.
pub struct ImpactDiagnostics {
    crater: CraterSpec,
    /// The β tally.
    pub tally: BetaTally,
    /// Height of the ejecta plane above the surface, m.
    pub plane_height: f64,
    /// The impactor's momentum along the impact axis (magnitude), kg m/s (per radian in r–z).
    pub impactor_momentum: f64,
    /// Rows so far.
    pub rows: Vec<ImpactRow>,
    /// Peak-pressure stations, recorded every cycle.
    pub stations: Stations,
    /// The impact point (on the axis, at the surface), m.
    pub origin: [f64; 3],
}

impl ImpactDiagnostics {
    /// Sets up the diagnostics on the initial state: the impactor is every material that is
    /// neither target nor fill; its momentum and volume-equivalent radius (the default plane
    /// height) are taken from `lvl` now. Also sets the boundary budget's planes.
    pub fn new<const D: usize>(
        spec: &DiagnosticsSpec,
        lvl: &mut Level<D>,
    ) -> Result<Self, CommandError> {
        if D < 2 {
            return Err(CommandError::Input(
                "diagnostics: the crater and β need a 2-D or 3-D mesh".into(),
            ));
        }
        let z = D - 1;
        let target = target_indices(spec, lvl)?;
        let t0 = lvl.totals();
        let impactor: Vec<usize> = (0..lvl.nmat())
            .filter(|m| !target.contains(m) && !lvl.materials[*m].background)
            .collect();
        let p = t0.momentum[z].abs();
        if impactor.is_empty() || p.is_nan() || p <= 0.0 {
            return Err(CommandError::Input(
                "diagnostics: β needs an impactor (a material that is neither target nor \
                 background) moving along the last mesh axis at the start"
                    .into(),
            ));
        }
        let v: f64 = impactor.iter().map(|&m| t0.volume[m]).sum();
        let radius = match (D, lvl.geom.coord()) {
            (2, CoordSys::Axisymmetric) => {
                (3.0 * v * 2.0 * std::f64::consts::PI / (4.0 * std::f64::consts::PI)).cbrt()
            }
            (2, _) => (v / std::f64::consts::PI).sqrt(),
            _ => (3.0 * v / (4.0 * std::f64::consts::PI)).cbrt(),
        };
        let plane_height = spec.ejecta_plane.unwrap_or(radius);
        let fill: Vec<bool> = lvl.materials.iter().map(|m| m.background).collect();
        lvl.budget.set_plane(z, spec.surface, &fill);
        lvl.budget.set_crossing(z, spec.surface + plane_height);
        let mut crater = CraterSpec::new(target, spec.surface);
        crater.threshold = spec.threshold;
        let mut origin = [0.0; 3];
        origin[z] = spec.surface;
        let points = match &spec.stations {
            Some(pts) => pts
                .iter()
                .map(|p| {
                    let mut x = [0.0; 3];
                    x[..p.len().min(3)].copy_from_slice(&p[..p.len().min(3)]);
                    x
                })
                .collect(),
            None => {
                let o: [f64; D] = std::array::from_fn(|d| origin[d]);
                default_lines(o, 0.005, 0.05, 10)
            }
        };
        let mut stations = Stations::new(points);
        stations.record(lvl);
        Ok(Self {
            crater,
            tally: BetaTally::new(p, spec.surface),
            plane_height,
            impactor_momentum: p,
            rows: Vec::new(),
            stations,
            origin,
        })
    }

    /// The history header fields this adds (each with a leading comma).
    pub fn header(s: &mut String) {
        let _ = write!(
            s,
            ",crater_depth_simple[m],crater_diameter_simple[m],crater_depth_robust[m],\
             crater_diameter_robust[m],ejecta_mass_above_surface[kg],\
             ejecta_momentum_above_surface[kg*m/s],ejecta_v90[m/s],mass_out_above_surface[kg],\
             momentum_out_above_surface[kg*m/s],mass_crossing_plane[kg],ejected_mass[kg],\
             beta_boundary_flux[-],beta_cth_v90[-],beta_plane_crossing[-]"
        );
    }

    /// The stations' table (CSV).
    pub fn stations_csv<const D: usize>(&self) -> String {
        let o: [f64; D] = std::array::from_fn(|d| self.origin[d]);
        self.stations.csv(o)
    }

    /// Measures the state now and appends its fields to the history row `s`.
    pub fn row<const D: usize>(
        &mut self,
        s: &mut String,
        lvl: &Level<D>,
    ) -> Result<ImpactRow, CommandError> {
        let err = |e: didymos_physics::diag::CraterError| {
            CommandError::Failed(format!("crater finder at t = {:e} s: {e}", lvl.time))
        };
        let simple: CraterSize = crater_simple(lvl, &self.crater).map_err(err)?;
        let robust: CraterSize = crater_robust(lvl, &self.crater).map_err(err)?;
        let b: Beta = self.tally.record(lvl, &lvl.budget);
        let ejected = b.ejecta.mass + b.mass_out;
        let _ = write!(
            s,
            ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},\
             {:.9e},{:.9e}",
            simple.depth,
            simple.diameter,
            robust.depth,
            robust.diameter,
            b.ejecta.mass,
            b.ejecta.momentum,
            b.ejecta.v90,
            b.mass_out,
            b.momentum_out,
            b.plane_mass,
            ejected,
            b.boundary_flux,
            b.cth_v90,
            b.plane_crossing
        );
        let row = ImpactRow {
            time: lvl.time,
            depth_simple: simple.depth,
            diameter_simple: simple.diameter,
            depth_robust: robust.depth,
            diameter_robust: robust.diameter,
            beta_boundary_flux: b.boundary_flux,
            beta_cth_v90: b.cth_v90,
            beta_plane_crossing: b.plane_crossing,
            ejected_mass: ejected,
        };
        self.rows.push(row);
        Ok(row)
    }
}

impl ImpactDiagnostics {
    /// Writes `impact.png`: crater depth and diameter by both finders, β by its three
    /// definitions against time, and the stations' peak pressure against distance.
    pub fn write_plot<const D: usize>(
        &self,
        path: &std::path::Path,
        title: &str,
    ) -> Result<(), crate::plot::PlotError> {
        use crate::plot::{write_panels, Panel, Series};
        let us = |r: &ImpactRow| r.time * 1e6;
        let series = |label: &str, f: &dyn Fn(&ImpactRow) -> f64| Series {
            label: label.into(),
            points: self.rows.iter().map(|r| (us(r), f(r))).collect(),
            markers: false,
        };
        let o: [f64; D] = std::array::from_fn(|d| self.origin[d]);
        let z = D - 1;
        let mut vertical = Vec::new();
        let mut diagonal = Vec::new();
        for (k, x) in self.stations.points.iter().enumerate() {
            let p = self.stations.peak[k];
            if !p.is_finite() {
                continue;
            }
            let dx = x[0] - o[0];
            let dz = o[z] - x[z];
            let pt = (100.0 * dx.hypot(dz), p / 1e9);
            if dx.abs() < 1e-12 {
                vertical.push(pt);
            } else {
                diagonal.push(pt);
            }
        }
        let panels = [
            Panel {
                title: "crater depth".into(),
                x_label: "time [µs]".into(),
                y_label: "depth [cm]".into(),
                series: vec![
                    series("simple", &|r| 100.0 * r.depth_simple),
                    series("robust", &|r| 100.0 * r.depth_robust),
                ],
            },
            Panel {
                title: "crater diameter".into(),
                x_label: "time [µs]".into(),
                y_label: "diameter [cm]".into(),
                series: vec![
                    series("simple", &|r| 100.0 * r.diameter_simple),
                    series("robust", &|r| 100.0 * r.diameter_robust),
                ],
            },
            Panel {
                title: "momentum enhancement β".into(),
                x_label: "time [µs]".into(),
                y_label: "β [-]".into(),
                series: vec![
                    series("boundary flux", &|r| r.beta_boundary_flux),
                    series("CTH lost mass × v90", &|r| r.beta_cth_v90),
                    series("plane crossing", &|r| r.beta_plane_crossing),
                ],
            },
            Panel {
                title: "peak pressure at the stations".into(),
                x_label: "distance from the impact point [cm]".into(),
                y_label: "peak pressure [GPa]".into(),
                series: vec![
                    Series {
                        label: "below the impact point".into(),
                        points: vertical,
                        markers: true,
                    },
                    Series {
                        label: "45° line".into(),
                        points: diagonal,
                        markers: true,
                    },
                ],
            },
        ];
        write_panels(path, title, &panels, 2)
    }
}

/// What a checkpoint keeps of the diagnostics, every float as its bits (exact, and the
/// stations' −∞ survives).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ImpactState {
    impactor_momentum: u64,
    plane_height: u64,
    tally: [u64; 3],
    rows: Vec<[u64; 9]>,
    points: Vec<[u64; 3]>,
    peak: Vec<u64>,
    time: Vec<u64>,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn unbits(v: &[u64]) -> Vec<f64> {
    v.iter().map(|x| f64::from_bits(*x)).collect()
}

impl ImpactDiagnostics {
    /// The state to keep in a checkpoint.
    pub fn state(&self) -> ImpactState {
        let row = |r: &ImpactRow| {
            [
                r.time,
                r.depth_simple,
                r.diameter_simple,
                r.depth_robust,
                r.diameter_robust,
                r.beta_boundary_flux,
                r.beta_cth_v90,
                r.beta_plane_crossing,
                r.ejected_mass,
            ]
            .map(f64::to_bits)
        };
        ImpactState {
            impactor_momentum: self.impactor_momentum.to_bits(),
            plane_height: self.plane_height.to_bits(),
            tally: self.tally.state().map(f64::to_bits),
            rows: self.rows.iter().map(row).collect(),
            points: self
                .stations
                .points
                .iter()
                .map(|p| p.map(f64::to_bits))
                .collect(),
            peak: bits(&self.stations.peak),
            time: bits(&self.stations.time),
        }
    }

    /// The diagnostics of a restarted run: the deck's settings with the state `s` a
    /// checkpoint kept (the impactor momentum and plane come from the state, not from the
    /// restored mesh, which no longer holds the impactor as it was).
    pub fn from_state<const D: usize>(
        spec: &DiagnosticsSpec,
        lvl: &Level<D>,
        s: &ImpactState,
    ) -> Result<Self, CommandError> {
        let target = target_indices(spec, lvl)?;
        let mut crater = CraterSpec::new(target, spec.surface);
        crater.threshold = spec.threshold;
        let p = f64::from_bits(s.impactor_momentum);
        let mut tally = BetaTally::new(p, spec.surface);
        tally.set_state(s.tally.map(f64::from_bits));
        let mut origin = [0.0; 3];
        origin[D - 1] = spec.surface;
        let rows = s
            .rows
            .iter()
            .map(|r| {
                let r = r.map(f64::from_bits);
                ImpactRow {
                    time: r[0],
                    depth_simple: r[1],
                    diameter_simple: r[2],
                    depth_robust: r[3],
                    diameter_robust: r[4],
                    beta_boundary_flux: r[5],
                    beta_cth_v90: r[6],
                    beta_plane_crossing: r[7],
                    ejected_mass: r[8],
                }
            })
            .collect();
        Ok(Self {
            crater,
            tally,
            plane_height: f64::from_bits(s.plane_height),
            impactor_momentum: p,
            rows,
            stations: Stations {
                points: s.points.iter().map(|p| p.map(f64::from_bits)).collect(),
                peak: unbits(&s.peak),
                time: unbits(&s.time),
            },
            origin,
        })
    }
}

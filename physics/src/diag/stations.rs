//! Peak-pressure stations: fixed (Eulerian) points that record the largest pressure the cell
//! holding them has had, and when. The code comparison of Stickle et al. (2020, §3) reports
//! peak pressure against depth along the vertical line below the impact point and along the
//! 45° line from it, 0.5–5 cm; [`default_lines`] gives those points.
//!
//! Each station reads the mixture pressure ([`Level::mixture`]) of the finest leaf cell whose
//! box holds it, once per call; calling it every cycle catches the peak to within a cycle.

use crate::hydro::Level;

/// Peak-pressure records at fixed points.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stations {
    /// Station positions, m (mesh axes; r–z: (r, z)), D entries used of 3.
    pub points: Vec<[f64; 3]>,
    /// Largest pressure seen at each station, Pa (−∞ before the first record).
    pub peak: Vec<f64>,
    /// Time of that peak, s.
    pub time: Vec<f64>,
}

/// The benchmark's stations below an impact point `origin` (m) on a surface normal to the last
/// axis: `n` points from `from` to `to` (m) along the downward vertical, and as many along the
/// 45° line (down and outward along the first axis). `D ≥ 2`.
pub fn default_lines<const D: usize>(
    origin: [f64; D],
    from: f64,
    to: f64,
    n: usize,
) -> Vec<[f64; 3]> {
    let z = D - 1;
    let mut out = Vec::with_capacity(2 * n);
    for diagonal in [false, true] {
        for k in 0..n {
            let s = if n > 1 {
                from + (to - from) * k as f64 / (n - 1) as f64
            } else {
                from
            };
            let mut p = [0.0; 3];
            p[..D].copy_from_slice(&origin);
            if diagonal {
                let h = s * std::f64::consts::FRAC_1_SQRT_2;
                p[0] += h;
                p[z] -= h;
            } else {
                p[z] -= s;
            }
            out.push(p);
        }
    }
    out
}

impl Stations {
    /// Stations at `points` (m), nothing recorded yet.
    pub fn new(points: Vec<[f64; 3]>) -> Self {
        let n = points.len();
        Self {
            points,
            peak: vec![f64::NEG_INFINITY; n],
            time: vec![0.0; n],
        }
    }

    /// Reads every station's pressure now and keeps the largest. A station outside the mesh
    /// records nothing.
    pub fn record<const D: usize>(&mut self, lvl: &Level<D>) {
        for (k, x) in self.points.iter().enumerate() {
            let mut best: Option<(u32, f64)> = None;
            for b in &lvl.blocks {
                let h = lvl.geom.cell_size(b.level);
                let lo = b.interior.lo();
                let mut c = lo;
                let mut inside = true;
                for d in 0..D {
                    let i = ((x[d] - lvl.geom.lo()[d]) / h[d]).floor() as i64;
                    if i < lo.0[d] || i > b.interior.hi().0[d] {
                        inside = false;
                        break;
                    }
                    c.0[d] = i;
                }
                if inside && best.is_none_or(|(l, _)| b.level > l) {
                    best = Some((b.level, lvl.mixture(b, b.index(c)).2));
                }
            }
            if let Some((_, p)) = best {
                if p > self.peak[k] {
                    self.peak[k] = p;
                    self.time[k] = lvl.time;
                }
            }
        }
    }

    /// The table as CSV: one row per station (position, distance and angle below the
    /// horizontal from `origin`, peak pressure, its time).
    pub fn csv<const D: usize>(&self, origin: [f64; D]) -> String {
        let z = D - 1;
        let mut s = String::from(
            "station[-],x[m],z[m],distance[m],angle[deg],peak_pressure[Pa],time_of_peak[s]\n",
        );
        for (k, x) in self.points.iter().enumerate() {
            let dx = x[0] - origin[0];
            let dz = origin[z] - x[z];
            let dist = dx.hypot(dz);
            let ang = dz.atan2(dx).to_degrees();
            s.push_str(&format!(
                "{k},{:.9e},{:.9e},{dist:.9e},{ang:.3},{:.9e},{:.9e}\n",
                x[0], x[z], self.peak[k], self.time[k]
            ));
        }
        s
    }
}

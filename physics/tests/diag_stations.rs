//! Peak-pressure stations on Sod's shock tube (Sod 1978; γ = 1.4, left ρ = 1, p = 1, right
//! ρ = 0.125, p = 0.1, diaphragm at x = 0.5), run in 2-D planar to t = 0.2 with stations along
//! the tube. Exact (the project's Riemann solver, `exact::RiemannProblem`): p* = 0.30313, the
//! shock at x = 0.5 + 1.75216 t (0.8504 at t = 0.2).
//!
//! - stations the shock has passed record p* as their peak, within 1 % (the scheme's overshoot
//!   behind a captured shock is a fraction of a per cent at 200 cells), at or after its arrival;
//! - a station the shock has not reached keeps the initial 0.1 exactly;
//! - a station in the rarefaction keeps the initial 1.0 (pressure only falls there);
//! - the default lines are 0.5–5 cm down the vertical and the 45° line.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::diag::{default_lines, Stations};
use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, Level};

#[test]
fn stations_record_the_shock_pressure_of_sod() {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Cartesian,
        [0.0, 0.0],
        [1.0, 0.02],
        IntVect::new([200, 4]),
    )
    .unwrap();
    let mut lvl = Level::new(
        geom,
        [50, 4],
        vec![ideal_gas(1.4)],
        Boundaries::all(Boundary::Reflecting),
        HydroConfig::default(),
        0,
    )
    .unwrap();
    lvl.paint(0, 0.125, 0.1 / (0.4 * 0.125), [0.0; 3], &|_, _| 1.0);
    lvl.paint(0, 1.0, 1.0 / 0.4, [0.0; 3], &|lo, hi| {
        overlap(lo, hi, 0.0, 0.5)
    });
    let xs = [0.3, 0.6, 0.7, 0.8, 0.95];
    let mut st = Stations::new(xs.iter().map(|&x| [x, 0.011, 0.0]).collect());
    lvl.fill_ghosts();
    st.record(&lvl);
    let t_end = 0.2;
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
        st.record(&lvl);
    }
    let (p_star, u_s) = (0.30313, 1.75216);
    println!("{}", st.csv([0.5, 0.02]));
    assert!(
        (st.peak[0] - 1.0).abs() < 1e-12,
        "rarefaction station {}",
        st.peak[0]
    );
    for k in 1..4 {
        let err = (st.peak[k] - p_star).abs() / p_star;
        assert!(
            err < 0.01,
            "station x = {}: peak {} vs {p_star}",
            xs[k],
            st.peak[k]
        );
        let arrival = (xs[k] - 0.5) / u_s;
        assert!(
            st.time[k] >= arrival - 0.01,
            "x = {}: peak at {} before arrival {arrival}",
            xs[k],
            st.time[k]
        );
    }
    assert!(
        (st.peak[4] - 0.1).abs() < 1e-12,
        "unreached station {}",
        st.peak[4]
    );

    let lines = default_lines([0.0, 0.0], 0.005, 0.05, 10);
    assert_eq!(lines.len(), 20);
    assert!((lines[0][1] + 0.005).abs() < 1e-15 && lines[0][0] == 0.0);
    assert!((lines[9][1] + 0.05).abs() < 1e-15);
    let d = lines[19][0].hypot(lines[19][1]);
    assert!((d - 0.05).abs() < 1e-15 && (lines[19][0] + lines[19][1]).abs() < 1e-15);
}

//! The pictures of a walk: CoM x, y, z against time (as the paper's Fig. 6) and a top view with
//! the footholds, each static CoM domain and the CoM path; and the replay's picture, planned
//! against simulated CoM.

use wrenchwalk_pattern::{Pattern, Phase};
use wrenchwalk_sim::{ReplayReport, TrackedSample};

use crate::plot::{PALETTE, Plot, xyz_against_time};

/// CoM x, y and z against time, one panel each, dashed like the planned trajectory of Fig. 6.
pub fn com_plot(pattern: &Pattern, title: &str) -> String {
    xyz_against_time(title, "CoM", |axis, p| {
        let points: Vec<[f64; 2]> = pattern
            .samples
            .iter()
            .map(|s| [s.t, s.com.position[axis]])
            .collect();
        p.line(points, PALETTE[axis], 1.6, true);
        p.legend("planned CoM", PALETTE[axis], true);
    })
}

/// Top view: footholds (sole outlines), static domains, the CoM path.
pub fn top_view(pattern: &Pattern, title: &str) -> String {
    let mut p = Plot::new(format!("{title}: top view"), 900.0, 520.0)
        .labels("x (m)", "y (m)")
        .equal_aspect();
    for f in &pattern.footholds {
        let corners: Vec<[f64; 2]> = f.placement.corners().iter().map(|c| [c.x, c.y]).collect();
        let color = if f.foot.to_string() == "left" {
            PALETTE[0]
        } else {
            PALETTE[1]
        };
        p.polygon(corners, color, color, 0.12);
        if let Some(d) = &f.domain {
            p.polygon(
                d.polygon.iter().map(|v| [v.x, v.y]).collect(),
                PALETTE[2],
                PALETTE[2],
                0.25,
            );
            p.marker([d.center.x, d.center.y], 2.5, PALETTE[2]);
        }
    }
    let path: Vec<[f64; 2]> = pattern
        .samples
        .iter()
        .map(|s| [s.com.position.x, s.com.position.y])
        .collect();
    p.line(path, PALETTE[3], 1.8, false);
    if let Some(first) = pattern.samples.iter().find(|s| s.phase == Phase::Transfer) {
        p.marker(
            [first.com.position.x, first.com.position.y],
            3.0,
            PALETTE[3],
        );
    }
    p.legend("left footholds", PALETTE[0], false)
        .legend("right footholds", PALETTE[1], false)
        .legend("static CoM domains", PALETTE[2], false)
        .legend("CoM path", PALETTE[3], false);
    p.to_svg()
}

/// The replay's picture, as the paper's Fig. 6: CoM x, y and z against time, planned dashed,
/// simulated solid (and the commanded joint angles' whole-body CoM, thin), one panel each.
pub fn com_tracking(report: &ReplayReport, title: &str) -> String {
    let series = |axis: usize, f: fn(&TrackedSample) -> [f64; 3]| -> Vec<[f64; 2]> {
        report.samples.iter().map(|s| [s.t, f(s)[axis]]).collect()
    };
    xyz_against_time(title, "CoM", |axis, p| {
        p.line(
            series(axis, |s| s.planned_com.into()),
            PALETTE[0],
            1.6,
            true,
        );
        p.line(
            series(axis, |s| s.commanded_com.into()),
            PALETTE[2],
            0.9,
            false,
        );
        p.line(
            series(axis, |s| s.simulated_com.into()),
            PALETTE[1],
            1.6,
            false,
        );
        p.legend("planned", PALETTE[0], true);
        p.legend("commanded (FK)", PALETTE[2], false);
        p.legend("simulated", PALETTE[1], false);
        if let (Some(fall), Some(last)) = (&report.fell, report.samples.last()) {
            let at = [fall.time, last.simulated_com[axis]];
            p.marker(at, 4.0, PALETTE[3]);
            p.label(at, "fell", PALETTE[3]);
        }
    })
}

//! The replay's picture, as the paper's Fig. 6: CoM x, y and z against time, planned dashed,
//! simulated solid (and the commanded joint angles' whole-body CoM, thin), one panel each.

use wrenchwalk_sim::{ReplayReport, TrackedSample};

use crate::plot::{PALETTE, xyz_against_time};

/// The three panels as one SVG document.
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

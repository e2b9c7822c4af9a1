//! A pattern file's rows as what the simulator plays.

use nalgebra::DVector;
use wrenchwalk_kinematics::SoleFrame;
use wrenchwalk_sim::Reference;

use crate::table::PatternTable;

/// The simulator's reference: times, joint angles, the planned pelvis pose and CoM, and the
/// feet in support (a foothold index). `sole_links` are the robot's left and right sole
/// frames.
pub fn reference(table: &PatternTable, sole_links: [SoleFrame; 2]) -> Reference {
    let rows = &table.rows;
    Reference {
        times: table.times(),
        joint_names: table.joint_names.clone(),
        q: rows
            .iter()
            .map(|r| DVector::from_column_slice(&r.joints))
            .collect(),
        pelvis: rows.iter().map(|r| r.pelvis.isometry()).collect(),
        com: rows.iter().map(|r| r.com).collect(),
        support: rows
            .iter()
            .map(|r| r.footholds.map(|f| f.is_some()))
            .collect(),
        sole_links,
    }
}

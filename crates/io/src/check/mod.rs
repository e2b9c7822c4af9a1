//! The independent stability auditor of a walking pattern (`wrenchwalk check`, and the Python
//! package's `check`).
//!
//! It reads a pattern file (as `wrenchwalk walk` writes it, or any tool that writes the same
//! columns) and the scenario it is meant for, recomputes the motion from the pelvis poses and
//! joint angles alone ([`audit`]), and reports per phase the smallest stability margin, every
//! sample that fails and why, and how far the pattern's own CoM columns are from the whole-body
//! CoM of its joint angles. Besides the per-sample physics it checks the file itself: that it
//! is whole (`completeness`), that no rows are missing (`timing`), that its columns agree
//! with its joint angles and with each other (`columns`) and its footholds with the plan
//! (`footholds`); every tolerance is finite and bounded (`settings`). It fails a pattern whose
//! joint torques exceed their URDF effort limits (`torques`) or whose CoM acceleration steps
//! faster than the jerk bound (`jerk`), and reports each joint's peak torque and the largest
//! jerk.
//!
//! The per-sample work (forward kinematics, the cone test and its margin, inverse dynamics) is
//! done in parallel on rayon's pool, then reported in sample order: the report, down to the
//! order of its failures and the first error, is the one a single thread gives.

mod audit;
mod columns;
mod completeness;
mod doc;
mod figures;
mod footholds;
mod jerk;
mod landing;
mod report;
mod settings;
mod timing;
mod torques;

pub use audit::{AuditReport, Failure, FailureKind, PhaseAudit, audit, audit_torques};
pub use figures::{FIGURE_NAMES, Figure, LOAD_WORTH_DRAWING, torque_figures};
pub use jerk::JerkAudit;
pub use landing::LandingAudit;
pub use settings::{AuditSettings, jerk_option, tolerance_option};
pub use torques::{JointTorque, TorqueAudit, TorqueSample};

//! The walking pattern: what the generator emits, one sample per time step.

use nalgebra::{DVector, Isometry3, Vector3};
use wrenchwalk_cone::Contact;
use wrenchwalk_terrain::Placement;

use crate::domain::StaticDomain;
use crate::scenario::Foot;
use crate::transfer::ComState;

/// Which part of Algorithm 1 a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Phase {
    /// Lowering the CoM from standing upright to the walking height (line 1).
    Start,
    /// Moving the CoM with both feet down (line 4).
    Transfer,
    /// Swinging a foot with the CoM held (line 5).
    Swing,
    /// Bringing the CoM between the feet and rising to the goal height (line 7).
    End,
}

impl Phase {
    /// The phase's name as written in pattern files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Start => "start",
            Phase::Transfer => "transfer",
            Phase::Swing => "swing",
            Phase::End => "end",
        }
    }
}

/// One foothold of the walk: where a foot stood, and the contacts it offered.
#[derive(Debug, Clone, PartialEq)]
pub struct FootholdRecord {
    /// Which foot.
    pub foot: Foot,
    /// The placement on the terrain.
    pub placement: Placement,
    /// Its four corner contacts with normals and friction (rebuild `W_c` from these).
    pub contacts: Vec<Contact>,
    /// The static CoM domain over this foothold alone, if computed (support footholds).
    pub domain: Option<StaticDomain>,
}

/// One sample of the pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Phase.
    pub phase: Phase,
    /// Index of the footstep being prepared or made (0 before the first step).
    pub step: usize,
    /// Index into [`Pattern::footholds`] of the left foot's foothold, `None` in the air.
    pub left_foothold: Option<usize>,
    /// Same for the right foot.
    pub right_foothold: Option<usize>,
    /// CoM position, velocity and (applied) acceleration.
    pub com: ComState,
    /// Pelvis pose, world.
    pub pelvis: Isometry3<f64>,
    /// Left and right sole poses, world.
    pub soles: [Isometry3<f64>; 2],
    /// Joint configuration in the robot's degree-of-freedom order ([`Pattern::joint_names`]).
    pub q: DVector<f64>,
    /// Centroidal angular momentum `L` (eq. 6) from the legs' instantaneous motion, N·m·s.
    pub angular_momentum: Vector3<f64>,
    /// `L̇` from this sample to the next, `(L_{k+1} − L_k) / (t_{k+1} − t_k)`: with
    /// [`ComState::acceleration`] (also applied from this sample to the next) it is what the
    /// generator checked, `−w_G + w_L + w_A ∈ W_c` at this sample's CoM. Zero at the end.
    pub angular_momentum_rate: Vector3<f64>,
}

/// Per-phase statistics for the summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseStats {
    /// Samples in the phase.
    pub samples: usize,
    /// Smallest stability margin over the phase (see [`crate::margin`]), N or N·m.
    pub min_margin: f64,
    /// Smallest `λmin` and largest `λmax` of the intervals the accelerations were chosen from
    /// (the accelerating steps of transfer phases; braking steps are fixed by the distance
    /// left), m/s².
    pub lambda_range: (f64, f64),
}

/// A generated walking pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct Pattern {
    /// Joint names, in the order of each sample's `q`.
    pub joint_names: Vec<String>,
    /// Every foothold, in order: the two start footholds (left, right), then one per step.
    pub footholds: Vec<FootholdRecord>,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
    /// Total mass of the robot, kg.
    pub mass: f64,
    /// Number of footsteps.
    pub steps: usize,
}

impl Pattern {
    /// Duration walked, s.
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// Horizontal distance the CoM travelled, m.
    pub fn walked_distance(&self) -> f64 {
        self.samples
            .windows(2)
            .map(|w| {
                let d = w[1].com.position - w[0].com.position;
                (d.x * d.x + d.y * d.y).sqrt()
            })
            .sum()
    }

    /// The contacts in support at a sample.
    pub fn support_contacts(&self, sample: &Sample) -> Vec<Contact> {
        [sample.left_foothold, sample.right_foothold]
            .iter()
            .flatten()
            .flat_map(|&i| self.footholds[i].contacts.iter().copied())
            .collect()
    }
}

/// The CoM height one part of the walk used (its double-support target), and why it is not
/// the one the gait's rule asks for, when it is not.
#[derive(Debug, Clone, PartialEq)]
pub struct ComHeightUsed {
    /// The phase whose target it is: [`Phase::Start`] (the squat), [`Phase::Transfer`] (a
    /// step: its transfer and swing) or [`Phase::End`].
    pub phase: Phase,
    /// The step (as [`Sample::step`]: 0 for the start, the number of steps for the end).
    pub step: usize,
    /// The height used, world z, m.
    pub height: f64,
    /// How far that is above the mean height of the two soles' centres before the step, m.
    pub above_feet: f64,
    /// The height the gait's rule (`gait.com_height` or `gait.com_height_above_feet`) gives
    /// for the feet before the step, world z, m.
    pub rule: f64,
    /// Why `height` differs from `rule` (`None` when it does not).
    pub reason: Option<String>,
}

/// What made the generator lengthen a phase.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SlowdownCause {
    /// A joint would have moved faster than its URDF velocity limit.
    JointSpeed {
        /// The joint.
        joint: String,
        /// Its fastest speed at the planned pace, rad/s (or m/s).
        rate: f64,
        /// Its URDF velocity limit.
        limit: f64,
    },
    /// The swing leg's angular momentum left the single-support cone, or took the margin
    /// below [`crate::Options::swing_margin`] (swings only).
    SwingMargin,
    /// A joint's torque would have passed its URDF effort limit (`gait.torque_limits`). A swing
    /// is then played slower; a transfer accelerates less at the samples refused for it (`k`
    /// halved there, or for the whole transfer), which changes its braking too, so that its
    /// duration may come out a little shorter than planned as well as longer.
    Torque {
        /// The joint.
        joint: String,
        /// Its torque at the first sample beyond the limit, N·m (N for a prismatic joint),
        /// signed.
        torque: f64,
        /// Its URDF effort limit.
        limit: f64,
    },
}

/// A phase the generator made last longer than planned (a swing longer than
/// `gait.swing_duration`, a transfer slower than its `k` alone gives).
#[derive(Debug, Clone, PartialEq)]
pub struct Slowdown {
    /// The phase.
    pub phase: Phase,
    /// Its step (as [`Sample::step`]).
    pub step: usize,
    /// When it begins, s.
    pub t: f64,
    /// How long it would have lasted, s.
    pub planned: f64,
    /// How long it lasts, s.
    pub duration: f64,
    /// Why, in the order they applied.
    pub causes: Vec<SlowdownCause>,
}

//! The bounds on every number a scenario or footstep plan gives: beyond them a walk would take
//! unbounded time or memory, or the generator's numbers would lose their meaning. Each is
//! refused on loading with an error naming the file, the field and its line; the table in
//! `docs/scenarios.md` lists them all.

/// Shortest time step `T`, s: a swing slowed to its longest is `MAX_SWING_DURATION · 1.5⁶ / T`
/// samples, each an inverse-kinematics solve; at 1 ms that is already ~57 000.
pub const MIN_TIME_STEP: f64 = 1e-3;
/// Longest time step `T`, s: the acceleration chosen at a sample is held for `T` (eq. 8–9),
/// so the motion between samples is not checked; 50 ms is ten times the paper's 5 ms.
pub const MAX_TIME_STEP: f64 = 0.05;
/// Fewest samples per swing (`swing_duration ≥ MIN_SWING_SAMPLES · time_step`): the lift-off
/// and touch-down quarters need a few samples each for the finite-difference `L̇` to mean
/// anything.
pub const MIN_SWING_SAMPLES: f64 = 10.0;
/// Longest swing, s: a swing slower than this holds the CoM still for no benefit, and the
/// retries multiply it by up to 1.5⁶ ≈ 11.
pub const MAX_SWING_DURATION: f64 = 5.0;
/// Most ray directions `K` of a static domain: each costs one ray interval per step; past a
/// few thousand the polygon gains nothing visible.
pub const MAX_DIRECTIONS: i64 = 4096;
/// Fewest ray directions `K`: three boundary points make the smallest polygon.
pub const MIN_DIRECTIONS: i64 = 3;
/// Smallest acceleration blend `k`: `k = 0` takes `λmin`, the least acceleration towards the
/// target (zero or less from rest), and the CoM never leaves; the generator halves `k` down to
/// this value when the criterion fails.
pub const MIN_K: f64 = 0.01;
/// Smallest friction coefficient μ: below it (wet ice is ~0.05) the contacts bear almost no
/// horizontal force, so any CoM transfer takes longer than [`MAX_TRANSFER_DURATION`].
pub const MIN_FRICTION: f64 = 0.05;
/// Largest friction coefficient μ: no sole on any ground exceeds ~2; past 10 the friction
/// cones' faces are nearly parallel and add nothing but round-off.
pub const MAX_FRICTION: f64 = 10.0;
/// Largest CoM height (`com_height`, `com_height_above_feet`), m: no biped's. Heights within
/// it but out of the legs' reach are refused by the generator, which knows the legs.
pub const MAX_COM_HEIGHT: f64 = 100.0;
/// Steepest `max_slope_deg`, degrees: on a surface steeper than 85° the normal force is
/// under a tenth of the weight, and no friction the bounds allow holds a foot there.
pub const MAX_SLOPE_DEG: f64 = 85.0;
/// Largest swing apex, m: a metre above the footholds is beyond any leg.
pub const MAX_SWING_HEIGHT: f64 = 1.0;
/// Highest start of the slow set-down, m: 5 cm is already most of a step's lift.
pub const MAX_LANDING_HEIGHT: f64 = 0.05;
/// Slowest set-down, m/s: at [`MAX_LANDING_HEIGHT`] it takes `1.875 · 0.05 / 0.02` ≈ 4.7 s,
/// within [`MAX_SWING_DURATION`].
pub const MIN_LANDING_SPEED: f64 = 0.02;
/// Fastest set-down, m/s: faster is no longer a soft landing.
pub const MAX_LANDING_SPEED: f64 = 2.0;
/// Smallest `max_jerk`, m/s³: at 1 m/s³ a transfer's acceleration takes a second to reach
/// 1 m/s², about the slowest a walk can be and still move.
pub const MIN_MAX_JERK: f64 = 1.0;
/// Largest finite `max_jerk`, m/s³: beyond it a single 5 ms sample could already jump by
/// 50 m/s² (write `inf` for no bound at all).
pub const MAX_MAX_JERK: f64 = 1e4;
/// Smallest sole length and width, m: a sole narrower than a centimetre supports nothing.
pub const MIN_SOLE_SIZE: f64 = 0.01;
/// Largest sole length and width, m.
pub const MAX_SOLE_SIZE: f64 = 2.0;
/// Largest magnitude of a sole offset's coordinate, m.
pub const MAX_SOLE_OFFSET: f64 = 2.0;
/// Largest magnitude of a sole offset's roll, pitch or yaw, rad.
pub const MAX_SOLE_RPY: f64 = std::f64::consts::TAU;
/// Largest angle, degrees, by which `root_forward` and `root_up` given as vectors may miss
/// being perpendicular (the forward axis is then made perpendicular to the up axis).
pub const ROOT_AXES_TOLERANCE_DEG: f64 = 5.0;
/// Most footsteps of a plan: each takes seconds to generate; a longer walk is several.
pub const MAX_STEPS: usize = 1000;
/// Largest `max_step_length`, m: beyond any leg.
pub const MAX_STEP_LENGTH: f64 = 5.0;
/// Largest foothold coordinate (|x|, |y|), m: the generator computes about the start stance,
/// but a foothold farther out than 10⁶ m is kept to ~10⁻¹⁰ m by an `f64`, the order of the CoM
/// tracking tolerance.
pub const MAX_COORDINATE: f64 = 1e6;
/// Largest foothold yaw (|yaw_deg|), degrees: two turns either way.
pub const MAX_YAW_DEG: f64 = 720.0;
/// Longest CoM transfer, s: one that has not arrived by then has contacts that bear almost no
/// acceleration (friction too low, the target at the domain's edge).
pub const MAX_TRANSFER_DURATION: f64 = 60.0;

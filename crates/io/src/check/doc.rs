//! The auditor's checks and tolerances as a Markdown section (docs/validation.md), written
//! from the defaults and bounds themselves so that the page cannot drift from the code.

use super::settings::AuditSettings;

impl AuditSettings {
    /// The section "What `check` tests" of docs/validation.md: every check by the kind `check`
    /// prints, what fails it and its tolerance, why the tolerances are what they are, and the
    /// bounds of the options.
    pub fn documentation() -> String {
        let d = AuditSettings::default();
        format!(
            "### What `check` tests\n\n\
Every failure names the sample (row 0 is the first after the header), its time and phase, and\n\
the check by its kind, as printed and as `\"kind\"` in `--json`. Default tolerances are those of\n\
`AuditSettings::default()`.\n\n\
| kind | fails when | tolerance |\n\
|---|---|---|\n\
| `outside_cone` | `−w_G + w_L + w_A` of the recomputed motion lies outside `W_c` of the support soles (Clarabel; the native solver, certified, where Clarabel does not answer), or no foot is in support | {cone:e} of the demand's norm |\n\
| `penetration` | a sole corner is below the terrain | {contact:e} m |\n\
| `lift_off` | a corner of a support sole is above the terrain, or off it | {contact:e} m |\n\
| `support_slip` | a corner of a support sole moved since it touched down (a slide or a turn in place) | {slip:e} m |\n\
| `joint_limit` | a joint is beyond its URDF limits | {joint:e} rad (m) |\n\
| `joint_velocity` | a joint moves to the next sample faster than its URDF velocity limit | none |\n\
| `joint_torque` | a joint's `|τ|` (inverse dynamics of the recomputed motion, below) exceeds its URDF effort limit; a joint without one is reported, never failed | {torque:e} of the limit |\n\
| `jerk` | the CoM acceleration columns step faster than the bound between two samples, `|p̈ₖ − p̈ₖ₋₁| / (tₖ − tₖ₋₁)` (Euclidean norm; the first sample steps from rest over the first time step); the bound is the scenario's `gait.max_jerk` or `--max-jerk`, none (reported only) when infinite | {jerk:e} of the bound, plus half a unit in the last place of each number read |\n\
| `landing_speed` | a swing sole, within the scenario's `gait.landing_height` of the foothold it lands on (along the foothold's normal), moves to the next sample faster than `gait.landing_speed` (no test when `landing_height` is 0; the speeds are reported either way) | {column:e} m per time step |\n\
| `incomplete` | the first sample is not in `start`, or the last not in `end`: the file was cut short, or its beginning is gone | none |\n\
| `phase_order` | a phase follows one it cannot follow: the order is start → transfer ⇄ swing → end | none |\n\
| `not_double_support` | a foot is in the air at the first or the last sample | none |\n\
| `not_at_rest` | the CoM velocity columns are not zero at the first or last sample, or the acceleration columns at the last (the first carries the acceleration the walk starts with), or a sole corner moves over the first or the last time step | {rest:e} m/s (m/s²); {slip:e} m |\n\
| `time_step` | `t` does not increase, or a step is longer than the scenario's `gait.time_step`: rows are missing (the generator ends each motion segment at its exact time, so shorter steps occur) | {time:e} of the step |\n\
| `com_mismatch` | the CoM columns are not the whole-body CoM of the pelvis and joint columns (forward kinematics of the scenario's robot) | {column:e} m |\n\
| `sole_mismatch` | a sole's columns are not the sole pose of the pelvis and joint columns (largest corner distance) | {column:e} m |\n\
| `derivative_mismatch` | over a step, the mean rate of a position (velocity) column lies outside the velocity (acceleration) columns at the step's two ends, per axis | {derivative:e} of the axis's largest rate |\n\
| `foothold_mismatch` | a foot is in the air outside a swing; a foothold number is not the plan's, or is the other foot's; a foot changes foothold without a swing; a support sole is not on its foothold as the plan places it (largest corner distance) | {contact:e} m |\n\
| `quaternion` | a pose's quaternion columns do not have norm 1 (a zero pelvis quaternion is refused as input, exit 2, naming the sample) | {quaternion:e} |\n\
| `non_finite` | the recomputed CoM, acceleration, `L̇` or a contact overflows (huge numbers in the columns) | none |\n\n\
Why these tolerances. `wrenchwalk walk` writes every number with Rust's `{{}}` of f64, the\n\
shortest text that reads back to the same bits, so the file loses nothing: forward kinematics of\n\
the written joint angles gives the CoM to the generator's tracking tolerance (1e-11 m; measured\n\
1e-11 m on flat ground) and the soles to rounding (1e-15 m). The column tolerance of {column:e} m is\n\
five orders above that, and admits a tool that writes seven significant digits (1e-7 m on\n\
coordinates of metres, 1e-7 rad on joint angles over legs of a metre), while a CoM column moved\n\
by a micrometre fails. Times are exact too (the longest step of flat ground is 0.005 s +\n\
8e-16 s), hence {time:e} relative. Between samples the generator's profiles are polynomials with\n\
at most a jump of acceleration, so the mean of a rate over a step lies between its end values\n\
to the step squared: measured within 1e-12 of the largest rate, against {derivative:e} allowed.\n\
The generator's first and last velocities, and last acceleration, are exact zeros. Patterns made\n\
with `walk --pelvis-com` fail `com_mismatch`: their CoM columns are the paper's model, a point\n\
fixed in the pelvis, not where the robot's CoM is (the audit itself always uses the latter).\n\n\
Bounds. `--contact-tolerance` and `--column-tolerance` take a finite number in [0, {max_distance}] m,\n\
`--torque-tolerance` one in [0, {max_relative}], `--max-jerk` a positive number of m/s³ or `inf`;\n\
anything else (`nan`, `inf`, `-1`, `0.5`) is refused before the pattern is read, with one line\n\
naming the option, exit 2. A library caller's `AuditSettings` are refused likewise, naming the\n\
field: distances (contact, slip, column) in [0, {max_distance}] m, the joint-limit tolerance in\n\
[0, {max_joint}] rad, relative ones (cone, time step, derivative, torque, jerk) in\n\
[0, {max_relative}], the rest tolerance in [0, {max_rest}] m/s, `max_jerk` positive.\n\n\
Joint torques. Per sample, inverse dynamics (recursive Newton–Euler,\n\
`Robot::inverse_dynamics`) of the recomputed motion with the contact wrench the motion needs on\n\
the support soles: all of it on the one sole in single support; in double support the ankles'\n\
torque-minimising split, kept within the friction cones\n\
(`wrenchwalk_pattern::split_contact_wrench`). A sample where a joint's |τ| exceeds its URDF\n\
effort limit times 1 + {torque:e} fails as `joint_torque`, naming the joint, the torque and\n\
the limit; the tolerance is the accuracy of inverse dynamics on differenced motion, far below\n\
any servo's margin. `check` prints the joints nearest their limit and lists every joint's peak\n\
|τ|, its sample and its limit under `torques` in `--json`, with the largest distance of the\n\
sole wrenches from their cones and the largest base residual (what the sole wrenches leave\n\
unexplained: round-off when they are consistent). `check --out DIR` writes the report\n\
(`audit.json`) and the torques against time per joint group: `torques-left-leg.svg`,\n\
`torques-right-leg.svg` and `torques-rest.svg` (the joints off the legs that move or carry a\n\
torque), |τ| over the effort limit with ±1 dashed, the swings shaded. `--no-torques` (library:\n\
`AuditSettings::torques = false`) skips the pass: the same report without its torques, about\n\
1 ms less per double-support sample (`wrenchwalk init` audits its candidate gaits so and runs\n\
the torque pass on the gait that passes everything else).\n\n\
CoM jerk. The largest |Δp̈|/Δt between consecutive samples of the pattern's own acceleration\n\
columns, with its sample, time and phase, is printed beside the largest touch-down speed (and\n\
under `jerk` in `--json`). The pattern is exact as `walk` writes it, so the allowance beyond\n\
the bound is {jerk:e} of it plus the round-off of the printed numbers (half a unit in the last\n\
place of each acceleration and time); a tool that prints fewer digits gets no more than that.\n\
The scenarios' walks are generated without a jerk bound today (the paper's λ switches at once):\n\
their jerks are reported, and fail only against `--max-jerk`.\n",
            cone = d.cone_tolerance,
            contact = d.contact_tolerance,
            slip = d.slip_tolerance,
            joint = d.joint_limit_tolerance,
            rest = d.rest_tolerance,
            torque = d.torque_tolerance,
            jerk = d.jerk_tolerance,
            time = d.time_step_tolerance,
            column = d.column_tolerance,
            derivative = d.derivative_tolerance,
            quaternion = AuditSettings::QUATERNION_NORM_TOLERANCE,
            max_distance = AuditSettings::MAX_DISTANCE_TOLERANCE,
            max_joint = AuditSettings::MAX_JOINT_LIMIT_TOLERANCE,
            max_relative = AuditSettings::MAX_RELATIVE_TOLERANCE,
            max_rest = AuditSettings::MAX_REST_TOLERANCE,
        )
    }
}

//! What a successful leg IK solve reports, whichever solver answered.

/// Which algorithm produced a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkMethod {
    /// The analytic 6-DoF solution.
    ClosedForm,
    /// Damped least squares.
    DampedLeastSquares,
}

/// What a successful solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// The algorithm that answered.
    pub method: IkMethod,
    /// Iterations taken (Newton polish steps for the closed form).
    pub iterations: usize,
    /// Distance between the reached and the wanted sole origin, m.
    pub position_error: f64,
    /// Angle between the reached and the wanted sole orientation, rad.
    pub orientation_error: f64,
}

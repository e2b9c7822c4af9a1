//! The stability criteria of paper §4.2 as predicates.
//!
//! A robot is statically stable when `−w_G ∈ W_c`, dynamically stable when
//! `−w_G + w_L + w_A ∈ W_c`. Deciding membership needs a solver, which this crate does not
//! own: the predicates take any [`Membership`] oracle (the projectors of `wrenchwalk-distance`
//! implement it).

use nalgebra::Vector3;

use crate::error::ConeError;
use crate::wrench::{Wrench, angular_inertia_wrench, gravity_wrench, linear_inertia_wrench};
use crate::wrench_cone::WrenchCone;

/// Something that decides whether a wrench (moment about the cone's reference) lies in a cone.
pub trait Membership {
    /// The oracle's error; it must be able to carry this crate's input errors.
    type Error: From<ConeError>;

    /// Whether `w` lies in `cone` (to the oracle's stated tolerance).
    fn contains(&self, cone: &WrenchCone, w: &Wrench) -> Result<bool, Self::Error>;
}

/// The centroidal state the dynamic criterion needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentroidalState {
    /// Total mass `M`, kilograms.
    pub mass: f64,
    /// Centre of mass `p0`, world frame.
    pub com: Vector3<f64>,
    /// CoM acceleration `p̈0`.
    pub acceleration: Vector3<f64>,
    /// Rate of the centroidal angular momentum `L̇`.
    pub angular_momentum_rate: Vector3<f64>,
}

impl CentroidalState {
    /// A robot at rest with its CoM at `com`.
    pub fn at_rest(mass: f64, com: Vector3<f64>) -> Self {
        Self {
            mass,
            com,
            acceleration: Vector3::zeros(),
            angular_momentum_rate: Vector3::zeros(),
        }
    }
}

/// `−w_G`, the wrench the contacts must supply to hold the robot still, about `reference`.
pub fn static_demand(
    mass: f64,
    com: &Vector3<f64>,
    reference: &Vector3<f64>,
) -> Result<Wrench, ConeError> {
    Ok(-gravity_wrench(mass, com, reference)?)
}

/// `−w_G + w_L + w_A`, the wrench the contacts must supply for the motion, about `reference`.
pub fn dynamic_demand(
    state: &CentroidalState,
    reference: &Vector3<f64>,
) -> Result<Wrench, ConeError> {
    let wg = gravity_wrench(state.mass, &state.com, reference)?;
    let wl = linear_inertia_wrench(state.mass, &state.com, &state.acceleration, reference)?;
    let wa = angular_inertia_wrench(&state.angular_momentum_rate)?;
    Ok(-wg + wl + wa)
}

/// Static stability: `−w_G ∈ W_c`.
pub fn is_statically_stable<M: Membership>(
    cone: &WrenchCone,
    mass: f64,
    com: &Vector3<f64>,
    oracle: &M,
) -> Result<bool, M::Error> {
    let w = static_demand(mass, com, &cone.reference())?;
    oracle.contains(cone, &w)
}

/// Dynamic stability: `−w_G + w_L + w_A ∈ W_c`.
pub fn is_dynamically_stable<M: Membership>(
    cone: &WrenchCone,
    state: &CentroidalState,
    oracle: &M,
) -> Result<bool, M::Error> {
    let w = dynamic_demand(state, &cone.reference())?;
    oracle.contains(cone, &w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrench::{force_of, moment_of};

    #[test]
    fn demand_at_rest_is_weight_through_com() {
        let com = Vector3::new(0.1, 0.0, 0.8);
        let state = CentroidalState::at_rest(75.0, com);
        let w = dynamic_demand(&state, &Vector3::zeros()).unwrap();
        assert_eq!(w, static_demand(75.0, &com, &Vector3::zeros()).unwrap());
        assert!((force_of(&w) - Vector3::new(0.0, 0.0, 75.0 * 9.81)).norm() < 1e-12);
        // The line of action passes through the CoM: moment = com × f.
        assert!((moment_of(&w) - com.cross(&force_of(&w))).norm() < 1e-12);
    }

    #[test]
    fn accelerating_forward_needs_forward_force() {
        let state = CentroidalState {
            acceleration: Vector3::new(1.0, 0.0, 0.0),
            ..CentroidalState::at_rest(10.0, Vector3::new(0.0, 0.0, 1.0))
        };
        let w = dynamic_demand(&state, &Vector3::zeros()).unwrap();
        assert!((force_of(&w) - Vector3::new(10.0, 0.0, 98.1)).norm() < 1e-12);
    }
}

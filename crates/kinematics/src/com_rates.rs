//! The differential form of placing the root over a planned centre of mass.
//!
//! A pattern generator puts the root (pelvis) where the whole-body CoM lands on the plan with
//! the soles on their footholds, by IK of the legs. Its velocities — for the centroidal angular
//! momentum `L` of eq. (6) — follow from the legs' Jacobians in closed form: with each sole
//! moving at a given twist and the root turning at a given rate, the joint rates of a leg are
//! affine in the root's linear velocity `v`, and so is the CoM velocity; one 3×3 system gives the
//! `v` that moves the CoM as planned. The same matrix is `∂ CoM / ∂ root translation` with the
//! soles held, the Jacobian a Newton iteration on the root's position needs.

use nalgebra::{DVector, Isometry3, Matrix3, Matrix6, Matrix6x3, Vector3, Vector6};

use crate::chain::joint_column;
use crate::error::{KinematicsError, Result};
use crate::leg::Leg;
use crate::model::{Robot, check_pose, check_vec3};
use crate::velocity::Twist;

/// The root's twist and the legs' joint rates that move the whole-body CoM at a requested
/// velocity while each sole moves at its requested twist (the joints outside the legs held).
/// Computed by [`Robot::com_following_rates`].
#[derive(Debug, Clone, PartialEq)]
pub struct ComFollowingRates {
    /// The root's twist: velocity of its origin and angular velocity, world.
    pub root: Twist,
    /// Joint velocities in degree-of-freedom order; zero outside the legs' free joints.
    pub qd: DVector<f64>,
    /// `∂ CoM / ∂ root translation` with the soles held still and the legs following (world).
    pub com_jacobian: Matrix3<f64>,
    /// The centroidal angular momentum `L` of this motion (eq. 6; kg m²/s, world, about the
    /// whole-body CoM), from the same forward kinematics.
    pub angular_momentum: Vector3<f64>,
}

/// A leg's Jacobian is taken as singular (stretched knee, aligned axes) when its LU factors'
/// smallest pivot is this small relative to the largest: joint rates there are not determined.
const SINGULAR_PIVOT_RATIO: f64 = 1e-9;

impl Robot {
    /// The root's linear velocity and the legs' joint rates for a posture (`root`, `q`) whose
    /// whole-body CoM is to move at `com_velocity` while the root turns at `root_angular` and
    /// the sole of `legs[i]` moves with `sole_twists[i]` (velocity of the sole frame's origin
    /// and angular velocity, world). Every leg needs six free joints (the usual humanoid leg),
    /// away from a singular configuration.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use wrenchwalk_kinematics::{Robot, RobotState, Twist};
    ///
    /// # let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/paper_humanoid.urdf");
    /// let robot = Robot::from_urdf_file(path)?;
    /// let legs = robot.default_legs()?;
    /// // Crouch: pelvis 6 cm down with the soles where standing put them.
    /// let q0 = robot.zero_configuration();
    /// let standing = Isometry3::translation(0.0, 0.0, 1.0);
    /// let soles = [0, 1].map(|i| legs[i].sole_pose(&robot, &standing, &q0).unwrap());
    /// let pelvis = Isometry3::translation(0.0, 0.0, 0.94);
    /// let mut q = q0.clone();
    /// for (leg, sole) in legs.iter().zip(&soles) {
    ///     leg.solve(&robot, &pelvis, sole, &mut q)?;
    /// }
    /// // Move the CoM forward at 0.2 m/s, feet still.
    /// let still = [Twist::zero(), Twist::zero()];
    /// let rates = robot.com_following_rates(
    ///     &legs, &pelvis, &q, &Vector3::zeros(), &Vector3::new(0.2, 0.0, 0.0), &still)?;
    /// let v = robot.com_velocity(RobotState::new(&pelvis, &rates.root, &q, &rates.qd))?;
    /// assert!((v - Vector3::new(0.2, 0.0, 0.0)).norm() < 1e-12);
    /// # Ok::<(), wrenchwalk_kinematics::KinematicsError>(())
    /// ```
    pub fn com_following_rates(
        &self,
        legs: &[Leg],
        root: &Isometry3<f64>,
        q: &DVector<f64>,
        root_angular: &Vector3<f64>,
        com_velocity: &Vector3<f64>,
        sole_twists: &[Twist],
    ) -> Result<ComFollowingRates> {
        check_vec3("root angular velocity", root_angular)?;
        check_vec3("CoM velocity", com_velocity)?;
        self.check_rates_input(legs, root, q, sole_twists)?;
        let poses = self.fk_unchecked(root, q);
        let coms = self.link_coms(&poses);
        let (sub_mass, sub_moment) = self.subtree_sums(&coms);
        let com = sub_moment[0] / sub_mass[0];
        let p_root = root.translation.vector;
        let mut a = Matrix3::identity();
        let mut rhs = com_velocity - root_angular.cross(&(com - p_root));
        let mut per_leg = Vec::with_capacity(legs.len());
        for (leg, twist) in legs.iter().zip(sole_twists) {
            let rates = self.leg_rates(leg, &poses, &sub_mass, &sub_moment, root_angular, twist)?;
            // q̇ = a − B v: the CoM moves by Jc q̇ besides the root's rigid motion.
            a -= rates.com_columns * rates.per_root_velocity;
            rhs -= rates.com_columns * rates.at_rest_root;
            per_leg.push(rates);
        }
        let v = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| KinematicsError::InvalidArgument {
                what: "CoM-following rates".to_owned(),
                reason: "the CoM does not move with the root (singular ∂CoM/∂root)".to_owned(),
            })?;
        let root_twist = Twist {
            linear: v,
            angular: *root_angular,
        };
        let qd = self.assemble_rates(legs, &per_leg, &v);
        let twists = self.twists_unchecked(&poses, &root_twist, &qd);
        Ok(ComFollowingRates {
            angular_momentum: self.momentum_about(
                &poses,
                &twists,
                &coms,
                &self.com_from_link_coms(&coms),
            ),
            root: root_twist,
            qd,
            com_jacobian: a,
        })
    }

    /// The legs' joint rates that move each sole of `legs[i]` with `sole_twists[i]` while the
    /// root moves with `root_twist` (world; the joints outside the legs held): the rates of a
    /// posture whose root follows a planned motion, as in the paper's model with the CoM fixed
    /// at the hip. Zero outside the legs' free joints; six free joints per leg, away from a
    /// singular configuration.
    pub fn leg_joint_rates(
        &self,
        legs: &[Leg],
        root: &Isometry3<f64>,
        q: &DVector<f64>,
        root_twist: &Twist,
        sole_twists: &[Twist],
    ) -> Result<DVector<f64>> {
        root_twist.check("root twist")?;
        self.check_rates_input(legs, root, q, sole_twists)?;
        let poses = self.fk_unchecked(root, q);
        let (sub_mass, sub_moment) = self.subtree_sums(&self.link_coms(&poses));
        let per_leg = legs
            .iter()
            .zip(sole_twists)
            .map(|(leg, twist)| {
                self.leg_rates(
                    leg,
                    &poses,
                    &sub_mass,
                    &sub_moment,
                    &root_twist.angular,
                    twist,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(self.assemble_rates(legs, &per_leg, &root_twist.linear))
    }

    fn check_rates_input(
        &self,
        legs: &[Leg],
        root: &Isometry3<f64>,
        q: &DVector<f64>,
        sole_twists: &[Twist],
    ) -> Result<()> {
        check_pose("root pose", root)?;
        self.check_vector("configuration", q)?;
        for twist in sole_twists {
            twist.check("sole twist")?;
        }
        if legs.len() != sole_twists.len() {
            return Err(KinematicsError::InvalidArgument {
                what: "sole twists".to_owned(),
                reason: format!("{} legs but {} sole twists", legs.len(), sole_twists.len()),
            });
        }
        self.ensure_mass()
    }

    /// The full joint-rate vector for root velocity `v` from each leg's affine rates.
    fn assemble_rates(&self, legs: &[Leg], per_leg: &[LegRates], v: &Vector3<f64>) -> DVector<f64> {
        let mut qd = DVector::zeros(self.dof_count());
        for (leg, rates) in legs.iter().zip(per_leg) {
            let leg_qd = rates.at_rest_root - rates.per_root_velocity * v;
            for (k, &j) in leg.chain.free.iter().enumerate() {
                if let Some(d) = self.joints[j].dof {
                    qd[d] = leg_qd[k];
                }
            }
        }
        qd
    }

    /// Per link: the mass and first moment `Σ m c` (world) of the subtree it roots, from the
    /// links' world CoMs.
    fn subtree_sums(&self, coms: &[Vector3<f64>]) -> (Vec<f64>, Vec<Vector3<f64>>) {
        let mut mass: Vec<f64> = self.links.iter().map(|l| l.inertial.mass).collect();
        let mut moment: Vec<Vector3<f64>> = self
            .links
            .iter()
            .zip(coms)
            .map(|(l, c)| l.inertial.mass * c)
            .collect();
        // Joints are stored parents first: children's sums are complete before their parents'.
        for joint in self.joints.iter().rev() {
            mass[joint.parent] += mass[joint.child];
            let m = moment[joint.child];
            moment[joint.parent] += m;
        }
        (mass, moment)
    }

    /// One leg's joint rates as an affine function of the root's linear velocity, and the CoM
    /// velocity per unit joint rate.
    fn leg_rates(
        &self,
        leg: &Leg,
        poses: &[Isometry3<f64>],
        sub_mass: &[f64],
        sub_moment: &[Vector3<f64>],
        root_angular: &Vector3<f64>,
        twist: &Twist,
    ) -> Result<LegRates> {
        let leg = &leg.chain;
        leg.check_robot(self)?;
        if leg.free.len() != 6 {
            return Err(KinematicsError::InvalidArgument {
                what: format!("leg `{}`", leg.name),
                reason: format!(
                    "CoM-following rates need six free joints, it has {}",
                    leg.free.len()
                ),
            });
        }
        if let Some(mimic) = self
            .joints
            .iter()
            .find(|j| j.mimic.is_some_and(|m| leg.free.contains(&m.master)))
        {
            return Err(KinematicsError::InvalidArgument {
                what: format!("leg `{}`", leg.name),
                reason: format!(
                    "joint `{}` mimics one of its joints (not supported by CoM-following rates)",
                    mimic.name
                ),
            });
        }
        let sole = (poses[leg.sole_link] * leg.sole_offset).translation.vector;
        let root = poses[0].translation.vector;
        let mut jacobian = Matrix6::zeros();
        let mut com_columns = nalgebra::Matrix3x6::zeros();
        for (k, &j) in leg.free.iter().enumerate() {
            let joint = &self.joints[j];
            let frame = &poses[joint.child];
            let axis = frame.rotation * joint.axis.into_inner();
            let point = frame.translation.vector;
            let rotational = joint.is_rotational();
            let (linear, angular) = joint_column(&axis, &point, rotational, &sole);
            // The subtree beyond the joint moves as its CoM does: the column at that point,
            // weighted by the subtree's share of the mass.
            let centre = if sub_mass[joint.child] > 0.0 {
                sub_moment[joint.child] / sub_mass[joint.child]
            } else {
                point
            };
            let com = (sub_mass[joint.child] / self.total_mass)
                * joint_column(&axis, &point, rotational, &centre).0;
            jacobian.fixed_view_mut::<3, 1>(0, k).copy_from(&linear);
            jacobian.fixed_view_mut::<3, 1>(3, k).copy_from(&angular);
            com_columns.set_column(k, &com);
        }
        let lu = jacobian.lu();
        let pivots = lu.u().diagonal().abs();
        if !(pivots.min() > SINGULAR_PIVOT_RATIO * pivots.max()) {
            return Err(KinematicsError::InvalidLeg {
                leg: leg.name.clone(),
                reason: "singular configuration (stretched or aligned joints): joint rates are \
                         not determined"
                    .to_owned(),
            });
        }
        // The root's rigid motion moves the sole by v + ω × (p_sole − p_root), ω; the joints
        // make up the rest of the sole's twist.
        let rigid = Vector6::from_iterator(
            root_angular
                .cross(&(sole - root))
                .iter()
                .chain(root_angular.iter())
                .copied(),
        );
        let wanted =
            Vector6::from_iterator(twist.linear.iter().chain(twist.angular.iter()).copied());
        let solve = |b: &Vector6<f64>| lu.solve(b).unwrap_or_else(Vector6::zeros);
        let at_rest_root = solve(&(wanted - rigid));
        let mut per_root_velocity = Matrix6x3::zeros();
        for axis in 0..3 {
            let mut e = Vector6::zeros();
            e[axis] = 1.0;
            per_root_velocity.set_column(axis, &solve(&e));
        }
        Ok(LegRates {
            at_rest_root,
            per_root_velocity,
            com_columns,
        })
    }
}

/// A leg's joint rates `q̇ = at_rest_root − per_root_velocity · v` for root velocity `v`, and
/// the CoM velocity per unit joint rate (`∂ CoM / ∂ q` over the leg's joints).
struct LegRates {
    at_rest_root: Vector6<f64>,
    per_root_velocity: Matrix6x3<f64>,
    com_columns: nalgebra::Matrix3x6<f64>,
}

//! The robot a scenario names, checked against the scenario: the URDF loads, `root_link` is its
//! root, the sole links exist and end legs the generator can solve. Errors name the scenario
//! file, its field and the URDF file.

use wrenchwalk_kinematics::{KinematicsError, Robot};

use wrenchwalk_terrain::FileError;

use crate::body::{Body, rest_configuration};
use crate::error::PatternError;
use crate::scenario::Scenario;

impl Scenario {
    /// The robot's body, built from the URDF text and checked against the `[robot]` fields.
    pub fn body(&self) -> Result<Body, PatternError> {
        let spec = &self.robot;
        let robot = spec.model().map_err(|e| {
            self.robot_error(
                "robot.urdf",
                e,
                ": the URDF is not one kinematic tree the generator can load (fix the element named)",
            )
        })?;
        if let Some(root) = &spec.root_link {
            self.check_root(&robot, root)?;
        }
        let [left, right] = spec.leg_specs();
        let mut legs = Vec::with_capacity(2);
        for (leg, sole, field) in [
            (left, &spec.left_sole, "robot.left_sole"),
            (right, &spec.right_sole, "robot.right_sole"),
        ] {
            let hint = if robot.link_index(&sole.link).is_err() {
                ": name the URDF link whose frame is the sole (centre of its bottom face), or \
                 the foot's link with the sole's pose in it ({ link = ..., xyz = [...], rpy = [...] })"
            } else {
                ": the sole link must end a six-joint leg from the root link (three hip axes \
                 through one point, a knee, two ankle axes through one point)"
            };
            legs.push(
                robot
                    .leg(&leg)
                    .map_err(|e| self.robot_error(field, e, hint))?,
            );
        }
        rest_configuration(&robot, &legs, &spec.posture).map_err(|(i, message)| {
            let held = &spec.posture[i];
            PatternError::File(FileError {
                file: self.file.display().to_string(),
                line: held.line,
                column: held.column,
                field: format!("robot.posture.{}", held.joint),
                message: format!("{message} ({})", spec_urdf(self)),
            })
        })?;
        Body::new(robot, spec).map_err(|e| match e {
            PatternError::Kinematics(e) => self.robot_error(
                "robot.urdf",
                e,
                ": the robot needs mass, and a centre of mass the legs can carry",
            ),
            other => other,
        })
    }

    /// `root_link` must name the URDF's root link: the generator moves that link as the
    /// pelvis.
    fn check_root(&self, robot: &Robot, root: &str) -> Result<(), PatternError> {
        let actual = robot.root().name.as_str();
        if root == actual {
            return Ok(());
        }
        let what = if robot.link_index(root).is_ok() {
            "is a link of"
        } else {
            "names no link of"
        };
        Err(PatternError::Scenario {
            file: self.file.display().to_string(),
            field: "robot.root_link",
            message: format!(
                "`{root}` {what} {}, whose root is `{actual}`: the generator moves the URDF's \
                 root link as the pelvis (name `{actual}`, or leave root_link out)",
                spec_urdf(self)
            ),
        })
    }

    fn robot_error(
        &self,
        field: &'static str,
        source: KinematicsError,
        hint: &str,
    ) -> PatternError {
        PatternError::Robot {
            scenario: self.file.display().to_string(),
            field,
            urdf: spec_urdf(self),
            source: Box::new(source),
            hint: hint.to_string(),
        }
    }
}

fn spec_urdf(s: &Scenario) -> String {
    s.robot.urdf.display().to_string()
}

//! Load a URDF, compute the whole-body CoM and solve both legs' IK for given sole poses.
//! `cargo run -p wrenchwalk-kinematics --example urdf_com_ik [-- path/to/robot.urdf]`
//!
//! Without an argument it loads the paper's humanoid, `fixtures/robots/paper_humanoid.urdf`.
//! Your own URDF needs sole links with common names (`l_sole`, `left_foot`, …; see
//! `docs/robot.md` for naming them yourself) with the frame at the centre of each sole.
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_kinematics::Robot;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/paper_humanoid.urdf"
    );
    // (`cargo test` may pass test-harness flags to this example; those are not files.)
    let path = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let file = path.as_deref().unwrap_or(fixture);
    let robot = Robot::from_urdf_file(file)?;
    // What loading changed in the file's values (a repaired inertia, say).
    for w in robot.warnings() {
        eprintln!("warning: {file}: {w}");
    }
    println!(
        "{}: {:.1} kg, {} degrees of freedom",
        robot.name(),
        robot.total_mass(),
        robot.dof_count()
    );

    // Standing upright on the ground: all joints at zero, the pelvis raised until the left
    // sole touches z = 0.
    let [left, right] = robot.default_legs()?;
    let mut q = robot.zero_configuration();
    let drop = left
        .sole_pose(&robot, &Isometry3::identity(), &q)?
        .translation
        .z;
    let upright = Isometry3::translation(0.0, 0.0, -drop);
    let soles = [
        left.sole_pose(&robot, &upright, &q)?,
        right.sole_pose(&robot, &upright, &q)?,
    ];
    let com = robot.center_of_mass(&upright, &q)?;
    println!(
        "upright: pelvis {:.3} m up, CoM at {:.3?}",
        -drop,
        com.as_slice()
    );

    // The same CoM, independently: the mass-weighted mean of the links' CoMs placed by FK.
    let poses = robot.forward_kinematics(&upright, &q)?;
    let moment: Vector3<f64> = (robot.links().iter().zip(&poses))
        .map(|(link, pose)| link.inertial.mass * (pose * Point3::from(link.inertial.com)).coords)
        .sum();
    assert!((moment / robot.total_mass() - com).norm() < 1e-12);

    // A walking posture: the pelvis 8 cm lower and 3 cm ahead; the left sole 10 cm ahead on a
    // 10° slope (toes up), 2 cm higher; the right sole where it stood. Bent knees in the seed
    // pick the knee-forward branch of the closed form.
    for knee in ["l_knee_pitch", "r_knee_pitch"] {
        if let Ok(dof) = robot.dof_index(knee) {
            q[dof] = 0.5;
        }
    }
    let pelvis = Translation3::new(0.03, 0.0, -0.08) * upright;
    let left_target = Isometry3::from_parts(
        Translation3::from(soles[0].translation.vector + Vector3::new(0.1, 0.0, 0.02)),
        UnitQuaternion::from_euler_angles(0.0, -10f64.to_radians(), 0.0),
    );
    for (leg, target) in [(&left, left_target), (&right, soles[1])] {
        let report = leg.solve(&robot, &pelvis, &target, &mut q)?;
        // Forward kinematics checks the answer.
        let reached = leg.sole_pose(&robot, &pelvis, &q)?;
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-9);
        assert!(reached.rotation.angle_to(&target.rotation) < 1e-9);
        println!("{} leg ({:?}):", leg.name(), report.method);
        for (name, dof) in leg
            .free_joint_names(&robot)
            .iter()
            .zip(leg.free_dofs(&robot))
        {
            println!("  {name:<16} {:+.4} rad", q[dof]);
        }
    }
    println!(
        "walking posture: CoM at {:.3?}",
        robot.center_of_mass(&pelvis, &q)?.as_slice()
    );
    Ok(())
}

//! The committed fixtures: every footstep plan validates end to end on its terrain, every
//! scenario loads, and the slope fixture as a mesh or a height field gives the same footholds.

use std::path::{Path, PathBuf};

use nalgebra::Vector2;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_pattern::{ComHeight, Foot, FootstepPlan, Scenario};
use wrenchwalk_terrain::{FootholdLimits, HeightGrid, InMemory, Surface, Terrain};

const SLUGS: [&str; 4] = ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn sole() -> FlatSole {
    FlatSole::new(0.31, 0.14).unwrap()
}

#[test]
fn every_footstep_plan_fixture_validates_end_to_end() {
    for slug in SLUGS {
        let terrain =
            Terrain::from_file(root().join(format!("fixtures/terrains/{slug}.toml"))).unwrap();
        let plan = FootstepPlan::from_file(root().join(format!("fixtures/footsteps/{slug}.toml")))
            .unwrap();
        assert!(
            plan.steps.len() >= 6,
            "{slug}: only {} steps",
            plan.steps.len()
        );
        assert!(
            (plan.max_step_length - 0.45).abs() < 1e-12,
            "{slug}: the stated step length"
        );
        let placed = plan
            .place(&terrain, &sole(), &FootholdLimits::default())
            .unwrap_or_else(|e| panic!("{slug}: {e}"));
        // Alternating feet, consecutive footholds within the stated step length.
        let (mut l, mut r) = (plan.start_left, plan.start_right);
        for (k, s) in plan.steps.iter().enumerate() {
            if k > 0 {
                assert_ne!(s.foot, plan.steps[k - 1].foot, "{slug}: step {}", k + 1);
            }
            let stance = if s.foot == Foot::Left { r } else { l };
            let d = ((s.foothold.x - stance.x).powi(2) + (s.foothold.y - stance.y).powi(2)).sqrt();
            assert!(
                d <= plan.max_step_length,
                "{slug}: step {} is {d:.3} m",
                k + 1
            );
            match s.foot {
                Foot::Left => l = s.foothold,
                Foot::Right => r = s.foothold,
            }
        }
        // Every sole wholly on its surface: corners on the terrain, carrying its normal.
        let all = [placed.start_left, placed.start_right]
            .into_iter()
            .chain(placed.steps.iter().map(|s| s.1));
        for p in all {
            for c in p.contacts(0.5).unwrap() {
                let pos = c.position();
                let hit = terrain.surface_at(pos.x, pos.y).unwrap();
                assert!(
                    (hit.point.z - pos.z).abs() < 1e-9,
                    "{slug}: corner off the surface"
                );
                assert!((c.normal() - p.normal).norm() < 1e-12);
            }
            assert!(
                p.slope <= 20.0001f64.to_radians(),
                "{slug}: slope {}",
                p.slope.to_degrees()
            );
        }
        // Ending with both feet side by side, facing the same way.
        let (left, right) = placed.stance_after(placed.steps.len());
        let heading = left.foothold.yaw;
        let d = right.pose.translation.vector - left.pose.translation.vector;
        // Within the 1 µm the plan files are written to.
        assert!(
            (d.x * heading.cos() + d.y * heading.sin()).abs() < 2e-6,
            "{slug}"
        );
        assert!((left.foothold.yaw - right.foothold.yaw).abs() < 1e-9);
    }
}

#[test]
fn the_cylinder_plan_turns_60_degrees_over_12_cylinders() {
    let terrain =
        Terrain::from_file(root().join("fixtures/terrains/cylinders-60deg.toml")).unwrap();
    let plan =
        FootstepPlan::from_file(root().join("fixtures/footsteps/cylinders-60deg.toml")).unwrap();
    let placed = plan
        .place(&terrain, &sole(), &FootholdLimits::default())
        .unwrap();
    let Terrain::Cylinders(field) = &terrain else {
        panic!("not cylinders")
    };
    assert_eq!(field.cylinders().len(), 12);
    // Steps 1..=12 each stand on their own cylinder (body i), the last two on the ground.
    for (i, (_, p)) in placed.steps.iter().enumerate() {
        let expected = if i < 12 { i } else { 12 };
        assert_eq!(p.body, expected, "step {}", i + 1);
    }
    let right = field.cylinders().iter().step_by(2).count();
    assert_eq!(right, 6);
    let last = plan.steps.last().unwrap().foothold.yaw.to_degrees();
    assert!((last - 60.0).abs() < 1e-3, "turned {last}°");
}

#[test]
fn scenario_fixtures_load() {
    for slug in SLUGS {
        let path = root().join(format!("fixtures/scenarios/{slug}.toml"));
        let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{slug}: {e}"));
        assert_eq!(s.gait.friction, 0.5);
        assert!(s.robot.urdf.is_file());
        let placed = s.place_footsteps().unwrap();
        assert_eq!(placed.steps.len(), s.footsteps.steps.len());
    }
}

/// The scenario fixtures as they are, read from memory with a stand-in for the robot's URDF,
/// so that everything but the URDF is checked whether or not the robot fixture exists yet.
#[test]
fn scenario_fixtures_parse_with_their_paper_values() {
    let fixtures = root().join("fixtures");
    let mut files =
        InMemory::new().with("robots/paper_humanoid.urdf", "<robot name=\"stand-in\"/>");
    for folder in ["scenarios", "terrains", "footsteps"] {
        for entry in std::fs::read_dir(fixtures.join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let name = Path::new(folder).join(path.file_name().unwrap());
            files.insert(name, std::fs::read(&path).unwrap());
        }
    }
    for (slug, com) in [
        ("flat", ComHeight::Constant(0.72)),
        ("slope-set-1", ComHeight::Constant(0.72)),
        ("slope-set-2", ComHeight::Constant(0.75)),
        ("cylinders-60deg", ComHeight::AboveFeet(0.72)),
    ] {
        let s = Scenario::from_source(&files, format!("scenarios/{slug}.toml"))
            .unwrap_or_else(|e| panic!("{slug}: {e}"));
        assert_eq!(s.robot.urdf_text, "<robot name=\"stand-in\"/>", "{slug}");
        assert_eq!(s.gait.com_height, com, "{slug}");
        assert_eq!(
            (
                s.gait.friction,
                s.gait.k,
                s.gait.time_step,
                s.gait.directions
            ),
            (0.5, 0.3, 0.005, 64)
        );
        assert_eq!(
            (
                s.robot.left_sole.link.as_str(),
                s.robot.right_sole.link.as_str()
            ),
            ("l_sole", "r_sole")
        );
        assert_eq!(s.robot.root_link.as_deref(), Some("pelvis"));
        assert_eq!(s.urdf_name(), "paper_humanoid.urdf");
        s.place_footsteps()
            .unwrap_or_else(|e| panic!("{slug}: {e}"));
    }
}

trait UrdfName {
    fn urdf_name(&self) -> String;
}

impl UrdfName for Scenario {
    fn urdf_name(&self) -> String {
        self.robot
            .urdf
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned()
    }
}

#[test]
fn the_slope_fixture_as_mesh_or_height_field_gives_the_same_footholds() {
    let built_in = Terrain::from_file(root().join("fixtures/terrains/slope-set-1.toml")).unwrap();
    let mesh = Terrain::from_file(root().join("fixtures/terrains/slope-set-1-mesh.toml")).unwrap();
    assert_eq!(mesh.kind(), "mesh");
    let Terrain::Slopes(run) = &built_in else {
        panic!("not slopes")
    };
    // A 5 mm grid over the run (1 m wide), sampled from the built-in terrain.
    let x0 = run.start().x;
    let length = run.profile().last().unwrap()[0];
    let nx = (length / 0.005).floor() as usize + 1;
    let grid = HeightGrid::sample(
        Vector2::new(x0, -0.45),
        Vector2::new(0.005, 0.05),
        nx,
        19,
        |x, y| built_in.height_at(x, y),
    )
    .unwrap();
    let grid = Terrain::HeightField(grid);
    let plan = FootstepPlan::from_file(root().join("fixtures/footsteps/slope-set-1.toml")).unwrap();
    let limits = FootholdLimits::default();
    let a = plan.place(&built_in, &sole(), &limits).unwrap();
    for other in [&mesh, &grid] {
        let b = plan
            .place(other, &sole(), &limits)
            .unwrap_or_else(|e| panic!("{}: {e}", other.kind()));
        let pairs = [(a.start_left, b.start_left), (a.start_right, b.start_right)]
            .into_iter()
            .chain(a.steps.iter().zip(&b.steps).map(|(p, q)| (p.1, q.1)));
        let mut n = 0;
        for (p, q) in pairs {
            for (c, d) in p.corners().iter().zip(q.corners()) {
                assert!((c - d).norm() < 1e-6, "{}: {c:?} vs {d:?}", other.kind());
            }
            assert!((p.normal - q.normal).norm() < 1e-6);
            n += 1;
        }
        assert_eq!(n, 2 + plan.steps.len());
    }
}

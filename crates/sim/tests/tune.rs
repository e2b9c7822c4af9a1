//! Temporary: settings sweep (env SIM_SCENARIO, SIM_DT, SIM_ITERS, SIM_K, SIM_D).

mod common;

use wrenchwalk_sim::{SimSettings, replay};

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

#[test]
#[ignore]
fn tune() {
    let name = std::env::var("SIM_SCENARIO").unwrap_or("flat".into());
    let s = common::scenario(&name);
    let robot = common::robot(&s);
    let p = common::pattern_with(&s, std::env::var("SIM_PELVIS_COM").is_err());
    let reference = common::reference(&s, &p);
    let d = SimSettings::default();
    for spec in std::env::var("SIM_RUNS").unwrap_or("x".into()).split(';') {
        let f: Vec<f64> = spec.split(',').filter_map(|x| x.parse().ok()).collect();
        let g = |i: usize, v: f64| f.get(i).copied().unwrap_or(v);
        let settings = SimSettings {
            time_step: g(0, env("SIM_DT", d.time_step)),
            substeps: g(1, env("SIM_ITERS", d.substeps as f64)) as usize,
            stiffness: g(2, env("SIM_K", d.stiffness)),
            damping: g(3, env("SIM_D", d.damping)),
            weld_constant_joints: env("SIM_WELD", 1.0) > 0.5,
            ..d.clone()
        };
        let mu = env("SIM_MU", s.gait.friction);
        let report = replay(&robot, &s.terrain, mu, &reference, &settings).unwrap();
        if let Ok(path) = std::env::var("SIM_DUMP") {
            let mut out = String::from(
                "t,phase,ls,rs,px,py,pz,cx,cy,cz,sx,sy,sz,lx,ly,lyaw,rx,ry,ryaw,ltilt,rtilt,lz,rz\n",
            );
            for (k, x) in report.samples.iter().enumerate() {
                let yaw = |i: usize| {
                    let v = x.simulated_soles[i].rotation * nalgebra::Vector3::x();
                    v.y.atan2(v.x)
                };
                out += &format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    x.t,
                    p.samples[k].phase.name(),
                    reference.support[k][0] as u8,
                    reference.support[k][1] as u8,
                    x.planned_com.x,
                    x.planned_com.y,
                    x.planned_com.z,
                    x.commanded_com.x,
                    x.commanded_com.y,
                    x.commanded_com.z,
                    x.simulated_com.x,
                    x.simulated_com.y,
                    x.simulated_com.z,
                    x.simulated_soles[0].translation.x,
                    x.simulated_soles[0].translation.y,
                    yaw(0),
                    x.simulated_soles[1].translation.x,
                    x.simulated_soles[1].translation.y,
                    yaw(1)
                );
                let tilt = |i: usize| {
                    (x.simulated_soles[i].rotation * nalgebra::Vector3::z())
                        .z
                        .clamp(-1.0, 1.0)
                        .acos()
                };
                out.pop();
                out += &format!(
                    ",{},{},{},{}\n",
                    tilt(0),
                    tilt(1),
                    x.simulated_soles[0].translation.z,
                    x.simulated_soles[1].translation.z
                );
            }
            std::fs::write(&path, out).unwrap();
        }
        println!("strikes {:?}", report.swing_strikes);
        println!(
            "{name} dt {} it {} k {} d {}: fell {:?} slip {:.4} {:.4} yaw {:.3} {:.3} | plan max {:.4?} rms {:.4?} | cmd max {:.4?} rms {:.4?} | joint {:?} | {} steps {:.2}s rtf {:.2}",
            settings.time_step,
            settings.substeps,
            settings.stiffness,
            settings.damping,
            report.fell.as_ref().map(|f| (f.time, f.reason.to_string())),
            report.slip[0].max,
            report.slip[1].max,
            report.slip[0].max_yaw,
            report.slip[1].max_yaw,
            report.com_vs_plan.max.as_slice(),
            report.com_vs_plan.rms.as_slice(),
            report.com_vs_commanded.max.as_slice(),
            report.com_vs_commanded.rms.as_slice(),
            report.max_joint_error.as_ref().map(|e| (
                e.joint.clone(),
                (e.error * 1e4).round() / 1e4,
                e.time
            )),
            report.steps,
            report.wall_time,
            report.real_time_factor()
        );
    }
}

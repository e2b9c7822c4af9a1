//! The ray interval computed directly as two conic programs (an oracle independent of the
//! iteration of eq. 10–11): minimise and maximise `λ` subject to `w0 + λ ū = Σ G_i f_i`,
//! `f_i ∈ F_i`, `λ ≥ 0`.

use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use wrenchwalk_cone::{Wrench, WrenchCone};

use crate::clarabel_projector::{Columns, ForceBlock, settings, status_name};
use crate::error::DistanceError;
use crate::magnitude::magnitude;
use crate::ray::RayInterval;
use crate::recentre::Recentred;

enum Extreme {
    Value(f64),
    Infeasible(Wrench),
    Unbounded,
}

fn solve_extreme(
    cone: &WrenchCone,
    origin: &Wrench,
    u: &Wrench,
    sign: f64,
    accuracy: f64,
) -> Result<Extreme, DistanceError> {
    let block = ForceBlock::for_cone(cone);
    let nf = block.len(cone);
    let rows = 6 + nf + 1;
    let mut a = Columns::new(rows);
    let mut cones = vec![SupportedConeT::ZeroConeT(6)];
    cones.extend(block.push_columns(cone, &mut a, 1.0, 6));
    // λ: −ū in the equality rows, and the row s = λ ≥ 0.
    a.push((0..6).map(|r| (r, -u[r])).chain([(6 + nf, -1.0)]));
    cones.push(SupportedConeT::NonnegativeConeT(1));
    let a = a.build();
    let n = nf + 1;
    let mut p = Columns::new(n);
    for _ in 0..n {
        p.push([]);
    }
    let p = p.build();
    let mut q = vec![0.0; n];
    q[nf] = sign;
    let mut b = vec![0.0; rows];
    b[..6].copy_from_slice(origin.as_slice());
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings(accuracy, accuracy, 200))
        .map_err(|e| DistanceError::ClarabelSetup {
            source: std::sync::Arc::new(e),
        })?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved => Ok(Extreme::Value(sol.x[nf].max(0.0))),
        // Infeasibility certificates of reduced accuracy still classify the ray: the values
        // they would qualify are not used.
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            // Farkas: z with Aᵀz = 0, bᵀz < 0; its equality part is a separator (up to sign).
            Ok(Extreme::Infeasible(-Wrench::from_column_slice(&sol.z[..6])))
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => Ok(Extreme::Unbounded),
        status => Err(DistanceError::ClarabelStatus {
            status: status_name(status),
        }),
    }
}

/// `{λ ≥ 0 | origin + λ direction ∈ cone}` as two conic programs in Clarabel (minimise and
/// maximise `λ`). Slower than [`crate::ray_interval`] and independent of it: the reference in
/// tests. An empty answer's separator is Clarabel's infeasibility certificate.
pub fn ray_interval_direct(
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
) -> Result<RayInterval, DistanceError> {
    crate::ray::checked_ray(origin, direction)?;
    // About the contacts' centroid, lengths in units of their spread (see the `recentre`
    // module): every column of the program then has entries of order one, whatever the
    // reference. λ is the same for the ray's image.
    let local = Recentred::new(cone, true)?;
    let (origin, direction) = (local.wrench(origin), local.wrench(direction));
    // Scale both to unit norm: λ' = λ‖ū‖/‖w0‖.
    let s0 = match magnitude(&origin) {
        n if n > 0.0 => n,
        _ => 1.0,
    };
    let length = magnitude(&direction);
    let w0 = origin / s0;
    let u = direction / length;
    let back = s0 / length;
    let accuracy = 1e-9;
    let cone = local.cone();
    let min = match solve_extreme(cone, &w0, &u, 1.0, accuracy)? {
        Extreme::Value(v) => v,
        Extreme::Infeasible(separator) => {
            return Ok(RayInterval::Empty {
                separator: local.dual_back(&separator),
            });
        }
        Extreme::Unbounded => {
            return Err(DistanceError::ClarabelStatus {
                status: "DualInfeasible (minimising λ ≥ 0 cannot be unbounded)".into(),
            });
        }
    };
    let answer = match solve_extreme(cone, &w0, &u, -1.0, accuracy)? {
        Extreme::Value(max) => RayInterval::Bounded {
            min: min * back,
            max: max * back,
        },
        Extreme::Unbounded => RayInterval::Unbounded { min: min * back },
        Extreme::Infeasible(_) => {
            return Err(DistanceError::ClarabelStatus {
                status: "PrimalInfeasible after a feasible minimisation".into(),
            });
        }
    };
    crate::ray::finite_interval(&answer)?;
    Ok(answer)
}

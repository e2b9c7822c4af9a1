//! The projection as a conic program solved by Clarabel: the independent reference.
//!
//! Lifted form (sparse, well conditioned near the cone): variables `x = (f_1 … f_m, e)`,
//! minimise `½‖e‖²` subject to `Σ G_i f_i + e = p` and `f_i ∈ F_i` (a second-order cone per
//! contact), or, for pyramids, `f_i = Σ_j β_ij e_ij` with `β ≥ 0`. The point is scaled to unit
//! norm first (the cone is scale-invariant), which keeps Clarabel's absolute tolerances
//! meaningful for forces of any size.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::Vector3;
use wrenchwalk_cone::{Wrench, WrenchCone};

use crate::error::{DistanceError, ensure_finite};
use crate::magnitude::magnitude;
use crate::projection::{
    ConeProjector, Projected, Projection, SolverKind, membership_via_projection,
};

/// The accuracy the Clarabel backend guarantees for its certificate.
pub(crate) const CLARABEL_TOLERANCE: f64 = 1e-6;

/// Projection by Clarabel's interior-point method. Answers with status `Solved`, or with
/// `AlmostSolved` when the answer's Moreau certificate holds to its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClarabelProjector {
    /// Clarabel's gap and feasibility tolerances (on the unit-scaled problem).
    pub accuracy: f64,
    /// Clarabel's iteration cap.
    pub max_iterations: u32,
}

impl Default for ClarabelProjector {
    fn default() -> Self {
        Self {
            accuracy: 1e-8,
            max_iterations: 200,
        }
    }
}

/// Column-wise builder of a sparse matrix in CSC form.
pub(crate) struct Columns {
    rows: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    nzval: Vec<f64>,
}

impl Columns {
    pub(crate) fn new(rows: usize) -> Self {
        Self {
            rows,
            colptr: vec![0],
            rowval: Vec::new(),
            nzval: Vec::new(),
        }
    }

    /// Appends a column from `(row, value)` entries in increasing row order.
    pub(crate) fn push(&mut self, entries: impl IntoIterator<Item = (usize, f64)>) {
        for (r, v) in entries {
            if v != 0.0 {
                self.rowval.push(r);
                self.nzval.push(v);
            }
        }
        self.colptr.push(self.rowval.len());
    }

    pub(crate) fn build(self) -> CscMatrix<f64> {
        let n = self.colptr.len() - 1;
        CscMatrix::new(self.rows, n, self.colptr, self.rowval, self.nzval)
    }
}

/// How forces are parametrised in a program: per contact, the variable columns and how to turn
/// the solution back into a force.
pub(crate) struct ForceBlock {
    /// Number of variables per contact (3 for exact cones, k for pyramids).
    pub per_contact: usize,
}

impl ForceBlock {
    pub(crate) fn for_cone(cone: &WrenchCone) -> Self {
        Self {
            per_contact: cone.model().edges().unwrap_or(3),
        }
    }

    /// Number of force variables.
    pub(crate) fn len(&self, cone: &WrenchCone) -> usize {
        self.per_contact * cone.len()
    }

    /// Appends the force columns to `a`: rows 0..6 carry `G_i` (times `sign`), then the cone
    /// rows start at `cone_row`. Returns the cone list for these rows.
    pub(crate) fn push_columns(
        &self,
        cone: &WrenchCone,
        a: &mut Columns,
        sign: f64,
        cone_row: usize,
    ) -> Vec<SupportedConeT<f64>> {
        let mut cones = Vec::new();
        for (i, fr) in cone.frames().iter().enumerate() {
            match cone.model().edges() {
                None => {
                    let base = cone_row + 3 * i;
                    for axis in 0..3 {
                        let mut f = Vector3::zeros();
                        f[axis] = 1.0;
                        let w = fr.wrench_of(&f);
                        // SOC rows s = (reach nᵀf, t1ᵀf, t2ᵀf) = −A f.
                        let entries: Vec<(usize, f64)> = (0..6)
                            .map(|r| (r, sign * w[r]))
                            .chain([
                                (base, -fr.reach * fr.n[axis]),
                                (base + 1, -fr.t1[axis]),
                                (base + 2, -fr.t2[axis]),
                            ])
                            .collect();
                        a.push(entries);
                    }
                    cones.push(SupportedConeT::SecondOrderConeT(3));
                }
                Some(_) => {
                    for (j, e) in cone.edges(i).iter().enumerate() {
                        let w = fr.wrench_of(e);
                        let row = cone_row + self.per_contact * i + j;
                        a.push((0..6).map(|r| (r, sign * w[r])).chain([(row, -1.0)]));
                    }
                }
            }
        }
        if cone.model().edges().is_some() {
            cones.push(SupportedConeT::NonnegativeConeT(self.len(cone)));
        }
        cones
    }

    /// The contact forces from the solution's force variables.
    pub(crate) fn forces(&self, cone: &WrenchCone, x: &[f64]) -> Vec<Vector3<f64>> {
        (0..cone.len())
            .map(|i| {
                let block = &x[self.per_contact * i..self.per_contact * (i + 1)];
                match cone.model().edges() {
                    None => Vector3::new(block[0], block[1], block[2]),
                    Some(_) => cone
                        .edges(i)
                        .iter()
                        .zip(block)
                        .map(|(e, b)| e * b.max(0.0))
                        .sum(),
                }
            })
            .collect()
    }
}

/// Clarabel settings with feasibility tolerance `accuracy` and gap tolerance `gap`.
pub(crate) fn settings(accuracy: f64, gap: f64, max_iterations: u32) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(max_iterations)
        .tol_gap_abs(gap)
        .tol_gap_rel(gap)
        .tol_feas(accuracy)
        .tol_infeas_abs(accuracy)
        .tol_infeas_rel(accuracy)
        .build()
        .expect("constant settings are valid")
}

pub(crate) fn status_name(status: SolverStatus) -> String {
    format!("{status:?}")
}

impl ClarabelProjector {
    fn solve(&self, cone: &WrenchCone, point: &Wrench) -> Projected {
        ensure_finite(point, "query point")?;
        let scale = magnitude(point);
        if !scale.is_finite() {
            return Err(DistanceError::Overflow {
                what: "query point",
            });
        }
        if scale == 0.0 {
            return Ok(Projection {
                nearest: Wrench::zeros(),
                distance: 0.0,
                forces: vec![Vector3::zeros(); cone.len()],
                iterations: 0,
                solver: SolverKind::Clarabel,
                tolerance: CLARABEL_TOLERANCE,
            });
        }
        let q = point / scale;
        let block = ForceBlock::for_cone(cone);
        let nf = block.len(cone);
        let rows = 6 + nf;
        let mut a = Columns::new(rows);
        let mut cones = vec![SupportedConeT::ZeroConeT(6)];
        cones.extend(block.push_columns(cone, &mut a, 1.0, 6));
        for r in 0..6 {
            a.push([(r, 1.0)]);
        }
        let a = a.build();
        let n = nf + 6;
        let mut p = Columns::new(n);
        for j in 0..n {
            if j >= nf {
                p.push([(j, 1.0)]);
            } else {
                p.push([]);
            }
        }
        let p = p.build();
        let mut b = vec![0.0; rows];
        b[..6].copy_from_slice(q.as_slice());
        let qvec = vec![0.0; n];
        let mut solver = DefaultSolver::new(
            &p,
            &qvec,
            &a,
            &b,
            &cones,
            // The objective is ½‖e‖²: a gap ε on it is an error of about ε/d on the distance
            // d, so the gap tolerance is much tighter than the feasibility one.
            settings(
                self.accuracy,
                self.accuracy * self.accuracy.sqrt(),
                self.max_iterations,
            ),
        )
        .map_err(|e| DistanceError::ClarabelSetup {
            source: std::sync::Arc::new(e),
        })?;
        solver.solve();
        let sol = &solver.solution;
        // `AlmostSolved` stops just short of the tight gap tolerance; such an answer is kept
        // only when its Moreau certificate holds (checked below), so it is never wrong.
        let almost = sol.status == SolverStatus::AlmostSolved;
        if sol.status != SolverStatus::Solved && !almost {
            return Err(DistanceError::ClarabelStatus {
                status: status_name(sol.status),
            });
        }
        // Interior-point forces sit a hair inside or outside their cones: project each onto
        // its cone and rebuild the nearest point from them, so that it is exactly in W_c.
        let mut forces: Vec<Vector3<f64>> = block
            .forces(cone, &sol.x[..nf])
            .iter()
            .zip(cone.frames())
            .map(|(f, fr)| wrenchwalk_cone::onto_friction_cone(f, &fr.n, fr.reach))
            .collect();
        let v = cone.resultant(&forces)?;
        for f in &mut forces {
            *f *= scale;
        }
        let answer = Projection {
            nearest: v * scale,
            distance: (q - v).norm() * scale,
            forces,
            iterations: sol.iterations as usize,
            solver: SolverKind::Clarabel,
            tolerance: CLARABEL_TOLERANCE,
        };
        if almost && !answer.certify(cone, point).holds(CLARABEL_TOLERANCE) {
            return Err(DistanceError::ClarabelStatus {
                status: status_name(sol.status),
            });
        }
        Ok(answer)
    }
}

impl ConeProjector for ClarabelProjector {
    fn project(&self, cone: &WrenchCone, point: &Wrench) -> Projected {
        self.solve(cone, point)
    }

    fn tolerance(&self) -> f64 {
        CLARABEL_TOLERANCE
    }
}

membership_via_projection!(ClarabelProjector);

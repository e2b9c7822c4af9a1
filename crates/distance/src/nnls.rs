//! A tiny non-negative least-squares solver over at most seven columns in wrench space, on the
//! stack: the inner problem of the native solver.
//!
//! It keeps a list of active columns with positive weights that are least-squares optimal on
//! their span, and admits one new column at a time (Lawson–Hanson's inner loop): solve the
//! unconstrained problem on the active columns; if a weight is not positive, step back to the
//! boundary and drop the column that hit zero; repeat.
//!
//! The QR factors of the active columns are kept between solves and extended a column at a
//! time: Gram–Schmidt of a column depends only on the columns before it, so a prefix stays
//! valid when columns are appended, or removed after it, and the factors equal those a
//! recomputation would give, bit for bit.

use nalgebra::{Vector3, Vector6};

/// Capacity: six generators suffice in 6-D, plus the one entering.
pub(crate) const CAPACITY: usize = 7;

/// Columns whose residual after orthogonalisation falls below this (columns have unit norm)
/// are treated as linearly dependent.
const RANK_TOL: f64 = 1e-12;

/// Active columns (unit wrenches), their contact, the force that makes each column, and
/// weights.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ActiveSet {
    pub len: usize,
    pub col: [Vector6<f64>; CAPACITY],
    pub contact: [usize; CAPACITY],
    pub force: [Vector3<f64>; CAPACITY],
    pub weight: [f64; CAPACITY],
    /// `col[..factored] = basis[..factored] · r` (upper triangular, unit-norm basis).
    qr: Qr,
}

/// Gram–Schmidt factors of a prefix of the active columns.
#[derive(Debug, Clone, Copy)]
struct Qr {
    factored: usize,
    basis: [Vector6<f64>; CAPACITY],
    r: [[f64; CAPACITY]; CAPACITY],
}

/// Why admitting a column made no progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stall {
    /// The new column is (numerically) in the span of the active ones.
    Dependent,
    /// The new column would get a non-positive weight.
    NoDescent,
    /// No room left (cannot happen in exact arithmetic).
    Full,
}

impl ActiveSet {
    pub(crate) fn new() -> Self {
        Self {
            len: 0,
            col: [Vector6::zeros(); CAPACITY],
            contact: [0; CAPACITY],
            force: [Vector3::zeros(); CAPACITY],
            weight: [0.0; CAPACITY],
            qr: Qr {
                factored: 0,
                basis: [Vector6::zeros(); CAPACITY],
                r: [[0.0; CAPACITY]; CAPACITY],
            },
        }
    }

    /// `Σ w_j col_j`.
    pub(crate) fn combination(&self) -> Vector6<f64> {
        (0..self.len).fold(Vector6::zeros(), |acc, j| {
            acc + self.weight[j] * self.col[j]
        })
    }

    fn remove(&mut self, j: usize) {
        // Columns before `j` keep their factors.
        self.qr.factored = self.qr.factored.min(j);
        for k in j..self.len - 1 {
            self.col[k] = self.col[k + 1];
            self.contact[k] = self.contact[k + 1];
            self.force[k] = self.force[k + 1];
            self.weight[k] = self.weight[k + 1];
        }
        self.len -= 1;
    }

    /// Admits a unit column (with its contact and force) and restores NNLS optimality for `q`.
    pub(crate) fn admit(
        &mut self,
        col: Vector6<f64>,
        contact: usize,
        force: Vector3<f64>,
        q: &Vector6<f64>,
    ) -> Result<(), Stall> {
        if self.len == CAPACITY {
            return Err(Stall::Full);
        }
        let entering = self.len;
        self.col[entering] = col;
        self.contact[entering] = contact;
        self.force[entering] = force;
        self.weight[entering] = 0.0;
        self.len += 1;
        let mut first = true;
        loop {
            let mut z = [0.0; CAPACITY];
            if !self.qr.least_squares(&self.col[..self.len], q, &mut z) {
                // Only the entering column can be dependent: the others were independent.
                self.remove(self.len - 1);
                return Err(Stall::Dependent);
            }
            if z[..self.len].iter().all(|&x| x > 0.0) {
                self.weight[..self.len].copy_from_slice(&z[..self.len]);
                return Ok(());
            }
            if first && z[self.len - 1] <= 0.0 {
                self.remove(self.len - 1);
                return Err(Stall::NoDescent);
            }
            first = false;
            // Step from w towards z until the first weight reaches zero.
            let mut alpha = 1.0;
            let mut hit = usize::MAX;
            for j in 0..self.len {
                if z[j] <= 0.0 {
                    let a = self.weight[j] / (self.weight[j] - z[j]);
                    if a < alpha {
                        alpha = a;
                        hit = j;
                    }
                }
            }
            for j in 0..self.len {
                self.weight[j] += alpha * (z[j] - self.weight[j]);
            }
            if hit < self.len {
                self.weight[hit] = 0.0;
            }
            let mut j = 0;
            while j < self.len {
                if self.weight[j] <= 0.0 {
                    self.remove(j);
                } else {
                    j += 1;
                }
            }
            if self.len == 0 {
                return Ok(());
            }
        }
    }
}

impl Qr {
    /// Unconstrained least squares `min ‖q − A z‖` for unit columns `A`, by modified
    /// Gram–Schmidt with re-orthogonalisation where needed, factoring only the columns past
    /// the valid prefix. Returns false when the columns are dependent (then the last column,
    /// the only one that can be, is left unfactored).
    fn least_squares(
        &mut self,
        cols: &[Vector6<f64>],
        q: &Vector6<f64>,
        z: &mut [f64; CAPACITY],
    ) -> bool {
        let k = cols.len();
        let (basis, r) = (&mut self.basis, &mut self.r);
        for j in self.factored.min(k)..k {
            let mut v = cols[j];
            for row in r.iter_mut().take(j) {
                row[j] = 0.0;
            }
            // One Gram–Schmidt pass, and a second only when the first cancelled much of the
            // column ("twice is enough": re-orthogonalise when the norm fell below 1/√2 of
            // what it was).
            let before = v.norm();
            for i in 0..j {
                let c = basis[i].dot(&v);
                r[i][j] += c;
                v -= c * basis[i];
            }
            if j > 0 && v.norm() < std::f64::consts::FRAC_1_SQRT_2 * before {
                for i in 0..j {
                    let c = basis[i].dot(&v);
                    r[i][j] += c;
                    v -= c * basis[i];
                }
            }
            let norm = v.norm();
            if !(norm > RANK_TOL) {
                self.factored = j;
                return false;
            }
            r[j][j] = norm;
            basis[j] = v / norm;
        }
        self.factored = k;
        let mut y = [0.0; CAPACITY];
        for i in 0..k {
            y[i] = basis[i].dot(q);
        }
        for i in (0..k).rev() {
            let mut acc = y[i];
            for j in i + 1..k {
                acc -= r[i][j] * z[j];
            }
            z[i] = acc / r[i][i];
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthant_projection_is_clipping() {
        // Columns e1..e6: NNLS of q is max(q, 0).
        let q = Vector6::new(0.5, -0.2, 0.3, -1.0, 0.0, 0.7);
        let mut set = ActiveSet::new();
        for i in 0..6 {
            let mut e = Vector6::zeros();
            e[i] = 1.0;
            if e.dot(&(q - set.combination())) > 0.0 {
                set.admit(e, i, Vector3::zeros(), &q).unwrap();
            }
        }
        let v = set.combination();
        for i in 0..6 {
            assert!((v[i] - q[i].max(0.0)).abs() < 1e-15);
        }
    }

    #[test]
    fn dependent_column_is_refused() {
        let q = Vector6::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let mut set = ActiveSet::new();
        let e1 = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        set.admit(e1, 0, Vector3::zeros(), &q).unwrap();
        assert_eq!(
            set.admit(e1, 1, Vector3::zeros(), &q),
            Err(Stall::Dependent)
        );
        assert_eq!(set.len, 1);
    }

    #[test]
    fn entering_column_evicts_one_with_negative_weight() {
        // q = a + c exactly; b = a + e4 has a component q lacks, so once c is in, b's
        // unconstrained weight turns negative and it must leave.
        let a = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let b = Vector6::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0).normalize();
        let c = Vector6::new(0.0, 1.0, 0.0, -0.2, 0.0, 0.0).normalize();
        let q = a + c;
        let mut set = ActiveSet::new();
        set.admit(b, 1, Vector3::zeros(), &q).unwrap();
        set.admit(c, 2, Vector3::zeros(), &q).unwrap();
        set.admit(a, 0, Vector3::zeros(), &q).unwrap();
        assert!((set.combination() - q).norm() < 1e-14);
        assert!(set.contact[..set.len].iter().all(|&k| k != 1));
    }
}

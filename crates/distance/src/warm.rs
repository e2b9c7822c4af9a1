//! Warm starts: the active generators of a previous projection, to seed the next one.

use nalgebra::Vector3;

/// Most generators an answer needs in 6-D wrench space (Carathéodory).
pub(crate) const MAX_GENERATORS: usize = 6;

/// The active set of a previous native projection: which contacts and which boundary forces
/// carried the answer. Reuse one across a sequence of nearby queries (a ray walk, a time step)
/// to cut iterations; any projector accepts one and solvers that cannot use it ignore it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WarmStart {
    pub(crate) len: usize,
    pub(crate) contact: [usize; MAX_GENERATORS],
    pub(crate) force: [Vector3<f64>; MAX_GENERATORS],
}

impl WarmStart {
    /// An empty warm start (equivalent to a cold start).
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the stored generators.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Number of stored generators.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The stored `(contact index, force direction)` pairs.
    pub fn generators(&self) -> impl Iterator<Item = (usize, Vector3<f64>)> + '_ {
        (0..self.len).map(|j| (self.contact[j], self.force[j]))
    }
}

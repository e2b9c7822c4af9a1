//! Ray intervals and membership do not depend on the point moments are taken about, but their
//! accuracy does: contacts 100 m from the reference give moments a hundred times their forces,
//! and every tolerance relative to `‖w‖` is then a hundred times too loose for the forces (a
//! ray's `λ` was off by 3.5e-3). So those answers are computed about the contacts' centroid,
//! with lengths in units of the contacts' spread, and mapped back.
//!
//! The map is exact: with `a = c − r` (the centroid seen from the caller's reference `r`) and
//! `L` the unit of length, a wrench `[f; τ]` about `r` is `[f; (τ − a × f) / L]` about `c`
//! (moments in N·L), a linear bijection `T` of wrench space that maps the cone about `r` onto
//! the cone about `c`. A point is in one exactly when its image is in the other, and the `λ`
//! of a ray are the same for the ray's image; a dual direction `s'` (a separator) maps back as
//! `Tᵀ s'`.

use std::borrow::Cow;

use nalgebra::Vector3;
use wrenchwalk_cone::{Contact, Wrench, WrenchCone, centroid, force_of, moment_of, wrench};

use crate::error::DistanceError;

/// A cone re-expressed about its contacts' centroid (unchanged when that is its reference
/// already, as for every cone built by [`WrenchCone::about_centroid`]).
pub(crate) struct Recentred<'a> {
    cone: Cow<'a, WrenchCone>,
    /// The centroid seen from the caller's reference.
    offset: Vector3<f64>,
    /// The unit of length of the moments about the centroid, metres.
    length: f64,
}

impl<'a> Recentred<'a> {
    /// The cone about its centroid. With `rescale`, lengths are also measured in units of the
    /// largest distance of a contact from the centroid, which puts the force and moment
    /// columns of every contact on one scale (for a solver with absolute tolerances).
    pub(crate) fn new(cone: &'a WrenchCone, rescale: bool) -> Result<Self, DistanceError> {
        let c = centroid(cone.contacts());
        let spread = cone
            .contacts()
            .iter()
            .map(|k| (k.position() - c).norm())
            .fold(0.0, f64::max);
        let length = if rescale && spread > 0.0 && spread.is_finite() {
            spread
        } else {
            1.0
        };
        if c == cone.reference() && length == 1.0 {
            return Ok(Self {
                cone: Cow::Borrowed(cone),
                offset: Vector3::zeros(),
                length,
            });
        }
        let contacts = cone
            .contacts()
            .iter()
            .map(|k| Contact::new((k.position() - c) / length, k.normal(), k.friction()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            cone: Cow::Owned(WrenchCone::new(&contacts, Vector3::zeros(), cone.model())?),
            offset: c - cone.reference(),
            length,
        })
    }

    /// The cone about the centroid.
    pub(crate) fn cone(&self) -> &WrenchCone {
        &self.cone
    }

    /// `T w`: a wrench about the caller's reference, about the centroid.
    pub(crate) fn wrench(&self, w: &Wrench) -> Wrench {
        if self.is_identity() {
            return *w;
        }
        let f = force_of(w);
        wrench(f, (moment_of(w) - self.offset.cross(&f)) / self.length)
    }

    /// `Tᵀ s`: a dual direction about the centroid (a separator), about the caller's reference.
    pub(crate) fn dual_back(&self, s: &Wrench) -> Wrench {
        if self.is_identity() {
            return *s;
        }
        let m = moment_of(s) / self.length;
        wrench(force_of(s) + self.offset.cross(&m), m)
    }

    fn is_identity(&self) -> bool {
        matches!(self.cone, Cow::Borrowed(_))
    }
}

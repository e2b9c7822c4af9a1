//! `‖w‖` for wrenches of any finite size: the plain sum of squares overflows to infinity above
//! about 1e154 and underflows below 1e-154, which turned a query point of 1e300 into a
//! "distance" of NaN. Inside that range the plain norm is used, so ordinary answers keep their
//! bits.

use wrenchwalk_cone::Wrench;

/// `‖w‖` without overflow or underflow of the squares; infinite only when the norm itself
/// exceeds `f64::MAX`.
#[inline]
pub(crate) fn magnitude(w: &Wrench) -> f64 {
    let plain = w.norm();
    if plain.is_finite() && plain > 1e-140 {
        return plain;
    }
    let largest = w.amax();
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    largest * (w / largest).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_wrenches_have_their_norm() {
        for s in [1e300, 1e-300, 1.0, 5e-324] {
            let w = Wrench::new(3.0, 0.0, 4.0, 0.0, 0.0, 0.0) * s;
            let expected = 5.0 * s;
            assert!((magnitude(&w) - expected).abs() <= 1e-15 * expected.max(5e-324) + 5e-324);
        }
        assert_eq!(magnitude(&Wrench::zeros()), 0.0);
        assert_eq!(magnitude(&Wrench::repeat(f64::MAX)), f64::INFINITY);
    }
}

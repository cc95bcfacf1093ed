//! The contact dispatcher: which algorithm solves a pair, from the two shapes' contact classes
//! ([`ContactClass`]). The geometry functors (`Ig2_*`, [`crate::law::GeomFunctor`]) are the
//! user's declaration of which pairs to allow; this table decides how an allowed pair is solved.
//!
//! | body 1 \ body 2 | Ball | Smooth | SweptKernel |
//! |---|---|---|---|
//! | HalfSpace | [`PairAlgorithm::WallSphere`] | [`PairAlgorithm::WallSupport`] | [`PairAlgorithm::WallSupport`] |
//! | Ball | [`PairAlgorithm::SphereSphere`] | [`PairAlgorithm::Smooth`] | [`PairAlgorithm::SweptKernels`] |
//! | Smooth | [`PairAlgorithm::Smooth`] | [`PairAlgorithm::Smooth`] | [`PairAlgorithm::SweptKernels`] |
//! | SweptKernel | [`PairAlgorithm::SweptKernels`] | [`PairAlgorithm::SweptKernels`] | [`PairAlgorithm::SweptKernels`] |
//!
//! Body 1 is the boundary of a pair with a boundary ([`crate::shape::ShapeKind::first_rank`]);
//! two half-spaces never touch.

use crate::shape::ContactClass;

/// How a pair of shapes is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairAlgorithm {
    /// Two balls: analytic ([`super::sphere_sphere`]).
    SphereSphere,
    /// A wall and a ball: analytic ([`super::wall_sphere`]).
    WallSphere,
    /// A wall and a convex shape: the support point along the wall's inward normal
    /// ([`super::smooth::wall_smooth`]).
    WallSupport,
    /// Smooth support maps and balls among themselves: PCN, GJK or the hybrid (Algorithms 1–3,
    /// [`super::smooth::smooth_pair`]), as the functor's [`super::Algorithm`] says.
    Smooth,
    /// At least one swept kernel: GJK on the kernels, EPA when they overlap (Eq. 30,
    /// [`super::sphero::sphero_pair`]).
    SweptKernels,
}

/// The algorithm of the pair (body 1 of class `a`, body 2 of class `b`); `None` for pairs that
/// cannot touch (two half-spaces) or that come in the wrong order (a half-space as body 2).
pub fn pair_algorithm(a: ContactClass, b: ContactClass) -> Option<PairAlgorithm> {
    use ContactClass::*;
    Some(match (a, b) {
        (_, HalfSpace) | (NoContact, _) | (_, NoContact) => return None,
        (HalfSpace, Ball) => PairAlgorithm::WallSphere,
        (HalfSpace, _) => PairAlgorithm::WallSupport,
        (Ball, Ball) => PairAlgorithm::SphereSphere,
        (SweptKernel, _) | (_, SweptKernel) => PairAlgorithm::SweptKernels,
        (Ball | Smooth, Ball | Smooth) => PairAlgorithm::Smooth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::ContactClass as C;

    #[test]
    fn every_ordered_pair_of_classes_has_its_algorithm() {
        use PairAlgorithm as P;
        // The table of the module docs, written out cell by cell (body 1, body 2, algorithm).
        let table = [
            (C::Ball, C::Ball, Some(P::SphereSphere)),
            (C::Ball, C::HalfSpace, None),
            (C::Ball, C::Smooth, Some(P::Smooth)),
            (C::Ball, C::SweptKernel, Some(P::SweptKernels)),
            (C::HalfSpace, C::Ball, Some(P::WallSphere)),
            (C::HalfSpace, C::HalfSpace, None),
            (C::HalfSpace, C::Smooth, Some(P::WallSupport)),
            (C::HalfSpace, C::SweptKernel, Some(P::WallSupport)),
            (C::Smooth, C::Ball, Some(P::Smooth)),
            (C::Smooth, C::HalfSpace, None),
            (C::Smooth, C::Smooth, Some(P::Smooth)),
            (C::Smooth, C::SweptKernel, Some(P::SweptKernels)),
            (C::SweptKernel, C::Ball, Some(P::SweptKernels)),
            (C::SweptKernel, C::HalfSpace, None),
            (C::SweptKernel, C::Smooth, Some(P::SweptKernels)),
            (C::SweptKernel, C::SweptKernel, Some(P::SweptKernels)),
        ];
        for (a, b, want) in table {
            assert_eq!(pair_algorithm(a, b), want, "{a:?} with {b:?}");
        }
    }
}

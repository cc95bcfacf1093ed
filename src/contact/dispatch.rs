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
        (_, HalfSpace) => return None,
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
    use crate::shape::ContactClass::*;

    #[test]
    fn every_ordered_pair_of_classes_has_its_algorithm() {
        let all = [Ball, HalfSpace, Smooth, SweptKernel];
        for a in all {
            for b in all {
                let got = pair_algorithm(a, b);
                let want = match (a, b) {
                    (_, HalfSpace) => None,
                    (HalfSpace, Ball) => Some(PairAlgorithm::WallSphere),
                    (HalfSpace, _) => Some(PairAlgorithm::WallSupport),
                    (Ball, Ball) => Some(PairAlgorithm::SphereSphere),
                    (Smooth, Smooth) | (Ball, Smooth) | (Smooth, Ball) => Some(PairAlgorithm::Smooth),
                    _ => Some(PairAlgorithm::SweptKernels),
                };
                assert_eq!(got, want, "{a:?} with {b:?}");
            }
        }
    }
}

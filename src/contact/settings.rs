//! The narrow phase's tolerances in one documented place, with the values every test and
//! benchmark was run with as defaults. An interaction loop holds one
//! ([`crate::engine::InteractionLoop::settings`]); [`crate::contact::query_with`] takes one.

use super::pcn::PcnSettings;
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Every tolerance of the narrow phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NarrowPhaseSettings {
    /// PCN (Algorithm 1) when run alone.
    pub pcn: PcnSettings,
    /// The hybrid (Algorithm 3) and the GJK-on-eroded-shapes stage (Algorithm 2 with erosion).
    pub hybrid: HybridSettings,
    /// Swept kernels: GJK particles, capsules, facets (Section 5, Eq. 30).
    pub swept: SweptSettings,
}

/// Tolerances of the hybrid PCN–GJK (Algorithm 3) and of GJK on the eroded smooth shapes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HybridSettings {
    /// PCN iterations after which the hybrid switches to GJK ("PCN converges slowly").
    pub switch_iterations: u32,
    /// The erosion margin is at most this fraction of each shape's smallest half-length.
    pub margin_fraction: Real,
    /// ... and at most this fraction of the overlap along the starting normal (an upper bound
    /// of the depth), so the eroded shapes stay apart.
    pub depth_fraction: Real,
    /// GJK's relative accuracy on the eroded shapes (Algorithm 2, line 11).
    pub gjk_rel_tol: Real,
    /// GJK's intersection threshold, as a fraction of the sum of the two margins.
    pub gjk_abs_tol: Real,
    /// GJK's iteration limit on the eroded shapes.
    pub gjk_max_iterations: u32,
    /// Tilt \[rad\] of the four probes that test whether a normal is a (kink) minimum.
    pub probe_step: Real,
    /// Overlaps closer than this fraction of the two bounding radii count as equal.
    pub overlap_tol: Real,
}

impl Default for HybridSettings {
    fn default() -> Self {
        HybridSettings {
            switch_iterations: 10,
            margin_fraction: 0.5,
            depth_fraction: 0.6,
            gjk_rel_tol: 1e-10,
            gjk_abs_tol: 1e-12,
            gjk_max_iterations: 64,
            probe_step: 1e-5,
            overlap_tol: 1e-12,
        }
    }
}

/// Tolerances of GJK on swept kernels and of EPA when the kernels overlap.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweptSettings {
    /// GJK's relative accuracy of the kernel distance (Algorithm 2, line 11).
    pub gjk_rel_tol: Real,
    /// GJK's intersection threshold, as a fraction of the two bounding radii.
    pub gjk_abs_tol: Real,
    /// GJK's iteration limit.
    pub gjk_max_iterations: u32,
    /// EPA's relative accuracy of the kernels' penetration depth.
    pub epa_rel_tol: Real,
    /// EPA's absolute accuracy, as a fraction of the two bounding radii.
    pub epa_abs_tol: Real,
    /// EPA's iteration limit.
    pub epa_max_iterations: u32,
    /// EPA's limit on the polytope's faces.
    pub epa_max_faces: usize,
    /// A particle face counts as lying on a facet when `|n_facet · n| > 1 − this`.
    pub face_parallel_tol: Real,
}

impl Default for SweptSettings {
    fn default() -> Self {
        SweptSettings {
            gjk_rel_tol: 1e-12,
            gjk_abs_tol: 1e-12,
            gjk_max_iterations: 128,
            epa_rel_tol: 1e-9,
            epa_abs_tol: 1e-13,
            epa_max_iterations: 256,
            epa_max_faces: 1024,
            face_parallel_tol: 1e-9,
        }
    }
}

//! The hybrid PCN–GJK algorithm (Section 6, Algorithm 3 of the paper) and the plain GJK query of
//! smooth shapes eroded by a margin (Algorithm 2 with Eq. 30).
//!
//! PCN and GJK minimise the same function (Eq. 36: the support function of the Minkowski
//! difference over the normal), so the search can switch from one to the other. PCN runs first;
//! when it converges slowly (the iteration limit of the hybrid's PCN stage, or a stalled LM step
//! as for the flat face-to-face contact of Fig. 18), GJK takes over from PCN's current normal on
//! the shapes eroded by the margins `δA`, `δB`: the eroded support point is `S(n) − δ n̂`
//! (Algorithm 3, lines 8–9). The GJK distance `d_AB` of the eroded kernels gives the normal
//! `c = −v/‖v‖`; the contact points are the support points of the full shapes along `c` and the
//! depth is `(pA − pB)·c` (lines 16–17), which equals `δA + δB − d_AB` (Eq. 30) when the shapes
//! are exactly their kernels swept by the margin spheres.
//!
//! The margin is [`MARGIN_FRACTION`] of each shape's smallest half-length, so that the kernels
//! stay apart for any overlap below half the smaller particle's smallest half-length.

use crate::contact::gjk::{gjk_distance, GjkSettings, GjkStatus};
use crate::contact::pcn::{pcn, Outcome, PcnOutput, PcnSettings};
use crate::contact::support::Placed;
use crate::math::{Real, Vec3};
use serde::{Deserialize, Serialize};

/// The erosion margin of a shape as a fraction of its smallest half-length.
pub const MARGIN_FRACTION: Real = 0.5;

/// PCN iterations after which the hybrid switches to GJK ("PCN converges slowly").
pub const HYBRID_SWITCH: u32 = 10;

/// Contact detection algorithm of the smooth-shape geometry functors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Algorithm {
    /// Parametric common normal, Levenberg–Marquardt (Algorithm 1).
    Pcn,
    /// GJK on the shapes eroded by a margin, depth by Eq. (30) (Algorithm 2).
    Gjk,
    /// PCN, switching to GJK when it converges slowly (Algorithm 3).
    #[default]
    Hybrid,
}

impl Algorithm {
    /// The name users pass (`"PCN"`, `"GJK"`, `"hybrid"`).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Pcn => "PCN",
            Algorithm::Gjk => "GJK",
            Algorithm::Hybrid => "hybrid",
        }
    }
    /// Parse a user's name (case-insensitive).
    pub fn parse(s: &str) -> Option<Algorithm> {
        match s.to_ascii_lowercase().as_str() {
            "pcn" => Some(Algorithm::Pcn),
            "gjk" => Some(Algorithm::Gjk),
            "hybrid" | "pcn-gjk" | "pcn_gjk" => Some(Algorithm::Hybrid),
            _ => None,
        }
    }
}

/// GJK on the eroded shapes from the normal guess `c0`: Algorithm 2 with the erosion of
/// Algorithm 3. The margins are sized from the overlap along `c0`, an upper bound of the
/// penetration depth: `δA = δB = 0.6 (pA − pB)·c0` (capped at [`MARGIN_FRACTION`] of each
/// shape's smallest half-length), so the kernels stay apart (the overlap lies in the margins) and
/// the erosion, exact where the surface's curvature radius exceeds the margin, errs only within a
/// margin of the sharp edges. `iterations`/`support_calls` of the output count only this stage.
pub fn eroded_gjk(a: &Placed, b: &Placed, c0: &Vec3) -> PcnOutput {
    let (pa0, pb0) = (a.support(c0), b.support(&-c0));
    let est = (pa0 - pb0).dot(c0);
    let start = PcnOutput { c: *c0, pa: pa0, pb: pb0, outcome: Outcome::Separated, iterations: 0, support_calls: 2 };
    if !(est > 0.0) {
        return start;
    }
    let da = (0.6 * est).min(MARGIN_FRACTION * a.min_size);
    let db = (0.6 * est).min(MARGIN_FRACTION * b.min_size);
    let sa = |n: &Vec3| a.support(n) - n * (da / n.norm());
    let sb = |n: &Vec3| b.support(n) - n * (db / n.norm());
    let set = GjkSettings { rel_tol: 1e-10, separation: da + db, abs_tol: 1e-12 * (da + db), max_iterations: 64 };
    let g = gjk_distance(sa, sb, &-c0, &set);
    let calls = 2 + 2 * g.iterations;
    let fallback = PcnOutput { outcome: Outcome::Slow, iterations: g.iterations, support_calls: calls, ..start };
    match g.status {
        GjkStatus::Separated => PcnOutput {
            c: -g.v.normalize(),
            pa: g.pa,
            pb: g.pb,
            outcome: Outcome::Separated,
            iterations: g.iterations,
            support_calls: calls,
        },
        GjkStatus::Intersecting => fallback,
        GjkStatus::Converged | GjkStatus::MaxIterations => {
            let c = -g.v.normalize();
            let out = PcnOutput {
                c,
                pa: a.support(&c),
                pb: b.support(&-c),
                outcome: if g.status == GjkStatus::Converged { Outcome::Touching } else { Outcome::Slow },
                iterations: g.iterations,
                support_calls: calls + 2,
            };
            let depth = out.depth();
            if !(depth > 0.0) {
                PcnOutput { outcome: Outcome::Separated, ..out }
            } else if !(depth <= est) {
                // Every normal's overlap bounds the depth from above: keep the better one.
                PcnOutput { iterations: out.iterations, support_calls: out.support_calls, ..fallback }
            } else {
                out
            }
        }
    }
}

/// Run the chosen algorithm from the normal guess `c0`.
pub fn run(a: &Placed, b: &Placed, c0: &Vec3, algo: Algorithm) -> (PcnOutput, bool) {
    match algo {
        Algorithm::Pcn => (pcn(a, b, c0, &PcnSettings::default()), false),
        Algorithm::Gjk => (eroded_gjk(a, b, c0), true),
        Algorithm::Hybrid => {
            let set = PcnSettings { max_iterations: HYBRID_SWITCH, ..PcnSettings::default() };
            let p = pcn(a, b, c0, &set);
            if p.outcome != Outcome::Slow {
                return (p, false);
            }
            let g = eroded_gjk(a, b, &p.c);
            let out = PcnOutput {
                iterations: p.iterations + g.iterations,
                support_calls: p.support_calls + g.support_calls,
                ..g
            };
            (out, true)
        }
    }
}

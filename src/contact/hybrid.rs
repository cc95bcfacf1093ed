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
//! The margin is [`HybridSettings::margin_fraction`] of each shape's smallest half-length, so that the kernels
//! stay apart for any overlap below half the smaller particle's smallest half-length.

use crate::contact::gjk::{gjk_distance, GjkSettings, GjkStatus};
use crate::contact::pcn::{pcn, pcn_from, tangents, Outcome, PcnOutput, PcnSettings};
use crate::contact::settings::{HybridSettings, NarrowPhaseSettings};
use crate::contact::support::Placed;
use crate::math::{Real, Vec3};
use crate::shape::ShapeGeometry;
use serde::{Deserialize, Serialize};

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
/// penetration depth: `δA = δB = 0.6 (pA − pB)·c0` ([`HybridSettings::depth_fraction`], capped
/// at [`HybridSettings::margin_fraction`] of each shape's smallest half-length), so the kernels stay apart (the overlap lies in the margins) and
/// the erosion, exact where the surface's curvature radius exceeds the margin, errs only within a
/// margin of the sharp edges. `iterations`/`support_calls` of the output count only this stage.
pub fn eroded_gjk(a: &Placed, b: &Placed, c0: &Vec3, set: &HybridSettings) -> PcnOutput {
    let (pa0, pb0) = (a.support(c0), b.support(&-c0));
    let est = (pa0 - pb0).dot(c0);
    let start = PcnOutput { c: *c0, pa: pa0, pb: pb0, outcome: Outcome::Separated, iterations: 0, support_calls: 2 };
    if !(est > 0.0) {
        return start;
    }
    let da = (set.depth_fraction * est).min(set.margin_fraction * a.shape.smallest_half_length());
    let db = (set.depth_fraction * est).min(set.margin_fraction * b.shape.smallest_half_length());
    let sa = |n: &Vec3| a.support(n) - n * (da / n.norm());
    let sb = |n: &Vec3| b.support(n) - n * (db / n.norm());
    let gs = GjkSettings {
        rel_tol: set.gjk_rel_tol,
        separation: da + db,
        abs_tol: set.gjk_abs_tol * (da + db),
        max_iterations: set.gjk_max_iterations,
    };
    let g = gjk_distance(sa, sb, &-c0, &gs);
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

/// Overlap `(pA − pB)·c` of the two shapes along the unit normal `c`: an upper bound of the
/// penetration depth for every `c`, equal to it at the minimising normal (Eq. 36).
#[inline]
fn eval(a: &Placed, b: &Placed, c: Vec3, outcome: Outcome) -> PcnOutput {
    PcnOutput { c, pa: a.support(&c), pb: b.support(&-c), outcome, iterations: 0, support_calls: 2 }
}

/// Tolerance on the overlap below which two normals count as equally good.
#[inline]
fn f_tol(a: &Placed, b: &Placed, set: &HybridSettings) -> Real {
    set.overlap_tol * (a.bound + b.bound)
}

/// Is `x` a local minimum of the overlap (to the probe resolution)? Evaluates the overlap at
/// four normals tilted by [`HybridSettings::probe_step`] and returns the best of them if it is lower (a direction
/// of descent), `None` when none is: `x` is then a minimum, possibly at a kink of the overlap
/// function (flat faces, pointy tips), where `d` is not parallel to `c` and the angle test of
/// Algorithm 1 can never pass.
fn probe(a: &Placed, b: &Placed, x: &PcnOutput, calls: &mut u32, set: &HybridSettings) -> Option<PcnOutput> {
    let (t1, t2) = tangents(&x.c);
    let f0 = x.depth();
    let tol = f_tol(a, b, set);
    let step = set.probe_step;
    let mut best: Option<PcnOutput> = None;
    for (u, v) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
        let c = (x.c + t1 * (u * step) + t2 * (v * step)).normalize();
        let e = eval(a, b, c, Outcome::Touching);
        *calls += 2;
        let f = e.depth();
        if f < f0 - tol && best.as_ref().is_none_or(|b| f < b.depth()) {
            best = Some(e);
        }
    }
    best
}

/// Direct minimisation of the overlap over the normal by the Nelder–Mead simplex method (the
/// derivative-free method of Section 4.3, ref. [35]) in a chart around `start.c`: robust where the
/// overlap is not smooth. Ends when the simplex has shrunk below 1e-7 rad and its values agree to
/// the overlap tolerance, after 200 evaluations, or as soon as a negative overlap proves the
/// shapes apart.
fn nelder_mead(
    a: &Placed,
    b: &Placed,
    start: &PcnOutput,
    step: Real,
    calls: &mut u32,
    iters: &mut u32,
    tol: Real,
) -> PcnOutput {
    let c0 = start.c;
    let (t1, t2) = tangents(&c0);
    let at = |u: Real, v: Real, calls: &mut u32| -> (PcnOutput, Real) {
        *calls += 2;
        let e = eval(a, b, (c0 + t1 * u + t2 * v).normalize(), Outcome::Touching);
        let f = e.depth();
        (e, f)
    };
    let mut pts: [([Real; 2], PcnOutput, Real); 3] = [
        ([0.0, 0.0], *start, start.depth()),
        ([step, 0.0], at(step, 0.0, calls).0, 0.0),
        ([0.0, step], at(0.0, step, calls).0, 0.0),
    ];
    for p in pts.iter_mut().skip(1) {
        p.2 = p.1.depth();
    }
    for _ in 0..100 {
        *iters += 1;
        pts.sort_by(|x, y| x.2.total_cmp(&y.2));
        if pts[0].2 <= 0.0 {
            return PcnOutput { outcome: Outcome::Separated, ..pts[0].1 };
        }
        let size = (0..3)
            .map(|i| {
                let (p, q) = (pts[i].0, pts[(i + 1) % 3].0);
                (p[0] - q[0]).hypot(p[1] - q[1])
            })
            .fold(0.0, Real::max);
        if size < 1e-7 && pts[2].2 - pts[0].2 <= tol || *calls > 400 {
            break;
        }
        let cen = [(pts[0].0[0] + pts[1].0[0]) * 0.5, (pts[0].0[1] + pts[1].0[1]) * 0.5];
        let w = pts[2].0;
        let lerp = |k: Real| [cen[0] + k * (w[0] - cen[0]), cen[1] + k * (w[1] - cen[1])];
        let xr = lerp(-1.0);
        let (er, fr) = at(xr[0], xr[1], calls);
        if fr < pts[0].2 {
            let xe = lerp(-2.0);
            let (ee, fe) = at(xe[0], xe[1], calls);
            pts[2] = if fe < fr { (xe, ee, fe) } else { (xr, er, fr) };
        } else if fr < pts[1].2 {
            pts[2] = (xr, er, fr);
        } else {
            let xc = if fr < pts[2].2 { lerp(-0.5) } else { lerp(0.5) };
            let (ec, fc) = at(xc[0], xc[1], calls);
            if fc < pts[2].2.min(fr) {
                pts[2] = (xc, ec, fc);
            } else {
                // Shrink towards the best vertex.
                for i in 1..3 {
                    let x = [(pts[i].0[0] + pts[0].0[0]) * 0.5, (pts[i].0[1] + pts[0].0[1]) * 0.5];
                    let (e, f) = at(x[0], x[1], calls);
                    pts[i] = (x, e, f);
                }
            }
        }
    }
    pts.sort_by(|x, y| x.2.total_cmp(&y.2));
    PcnOutput { outcome: Outcome::Touching, ..pts[0].1 }
}

/// Make sure a touching estimate is a local minimum of the overlap: accept it when `d` is along
/// `c` (Algorithm 1's criterion) or when no probe lowers the overlap; otherwise minimise the
/// overlap directly ([`nelder_mead`]) from the best probe.
fn settle(a: &Placed, b: &Placed, x: PcnOutput, set: &NarrowPhaseSettings) -> PcnOutput {
    if x.outcome == Outcome::Separated {
        return x;
    }
    let mut calls = x.support_calls;
    let mut iters = x.iterations;
    let done = |y: PcnOutput, calls: u32, iters: u32| PcnOutput { support_calls: calls, iterations: iters, ..y };
    let d = x.pb - x.pa;
    let dn = d.norm();
    if -d.dot(&x.c) >= dn * set.pcn.angle_tol.cos() {
        return done(PcnOutput { outcome: Outcome::Touching, ..x }, calls, iters);
    }
    match probe(a, b, &x, &mut calls, &set.hybrid) {
        None => done(PcnOutput { outcome: Outcome::Kink, ..x }, calls, iters),
        Some(better) => {
            let step = (x.c - better.c).norm().max(1e-3);
            let y = nelder_mead(a, b, &better, step, &mut calls, &mut iters, f_tol(a, b, &set.hybrid));
            let kink = if y.outcome == Outcome::Separated { Outcome::Separated } else { Outcome::Kink };
            done(PcnOutput { outcome: kink, ..y }, calls, iters)
        }
    }
}

/// Run the chosen algorithm from the normal guess `c0`; `warm_kink` says that `c0` is the normal
/// of the previous step, found at a kink minimum ([`Outcome::Kink`]), where the hybrid first
/// checks whether it still is one. Returns the result and whether GJK ran.
pub fn run(
    a: &Placed,
    b: &Placed,
    c0: &Vec3,
    algo: Algorithm,
    warm_kink: bool,
    all: &NarrowPhaseSettings,
) -> (PcnOutput, bool) {
    match algo {
        Algorithm::Pcn => (pcn(a, b, c0, &all.pcn), false),
        Algorithm::Gjk => (settle(a, b, eroded_gjk(a, b, c0, &all.hybrid), all), true),
        Algorithm::Hybrid => {
            let set = PcnSettings { max_iterations: all.hybrid.switch_iterations, ..all.pcn };
            if warm_kink {
                // A contact that was at a kink minimum stays there: accept it if still minimal.
                let x = eval(a, b, *c0, Outcome::Touching);
                let d = x.pb - x.pa;
                if d.dot(c0) > 0.0 {
                    return (PcnOutput { outcome: Outcome::Separated, ..x }, false);
                }
                let mut calls = 2;
                if -d.dot(c0) < d.norm() * set.angle_tol.cos() && probe(a, b, &x, &mut calls, &all.hybrid).is_none() {
                    return (PcnOutput { support_calls: calls, outcome: Outcome::Kink, ..x }, false);
                }
                let p = pcn_from(a, b, c0, Some((x.pa, x.pb)), &set);
                let p = PcnOutput { support_calls: p.support_calls + calls, ..p };
                return finish_hybrid(a, b, p, all);
            }
            let p = pcn(a, b, c0, &set);
            finish_hybrid(a, b, p, all)
        }
    }
}

/// The hybrid after its PCN stage `p`: done unless PCN converged slowly, else GJK on the eroded
/// shapes from PCN's normal and the check of [`settle`].
fn finish_hybrid(a: &Placed, b: &Placed, p: PcnOutput, all: &NarrowPhaseSettings) -> (PcnOutput, bool) {
    if p.outcome != Outcome::Slow {
        return (p, false);
    }
    let g = eroded_gjk(a, b, &p.c, &all.hybrid);
    // Every normal's overlap bounds the depth from above: continue from the better one.
    let best = if g.outcome == Outcome::Separated || g.depth() < p.depth() { g } else { p };
    let best =
        PcnOutput { iterations: p.iterations + g.iterations, support_calls: p.support_calls + g.support_calls, ..best };
    (settle(a, b, best, all), true)
}

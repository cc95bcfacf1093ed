//! Contacts of sphero-shapes (Section 5 of the paper): GJK particles (polyhedra, cones,
//! cylinders, cuboids, balls, each a kernel swept by a margin sphere), with each other, with
//! spheres, superellipsoids and poly-superellipsoids (kernels without margin), and with facets.
//!
//! GJK (Algorithm 2) gives the distance `d_AB` of the kernels, warm-started from the previous
//! contact normal; the shapes touch when `d_AB < δA + δB`, with depth `δA + δB − d_AB` (Eq. 30)
//! and normal along the kernels' closest points. When the kernels themselves overlap (heavy
//! loading, or a kernel without margin), GJK cannot give a depth: the expanding polytope
//! algorithm ([`epa`](super::epa)) finds the kernels' penetration depth and normal instead, and
//! the depth is that plus `δA + δB`. A facet is two-sided and has no volume: a kernel through its
//! plane is pushed back to the side of the particle's centre, along the facet normal.

use super::epa::{epa_penetration, EpaSettings};
use super::gjk::{gjk_distance, GjkSettings, GjkStatus};
use super::settings::SweptSettings;
use super::support::{HintTest, Placed};
use super::{QueryStats, Touch};
use crate::math::{Vec3, D3};
use crate::shape::ShapeGeometry;

/// Centre of pressure of the kernel of `b` pushed along `-c` against the plane through `on`
/// (normal `c`, pointing to `b`): the kernel's boundary samples weighted by their reach
/// `δ − (x − on)·c` into the margin zone; `None` when no sample reaches it.
pub(crate) fn pressure_centre(b: &Placed, c: &Vec3, on: &Vec3) -> Option<Vec3> {
    let (mut sum, mut wsum) = (Vec3::zeros(), 0.0);
    b.for_each_face_sample(|x| {
        let w = b.margin - (x - on).dot(c);
        if w > 0.0 {
            sum += x * w;
            wsum += w;
        }
    });
    (wsum > 0.0).then(|| sum / wsum)
}

/// Contact of two placed sphero-shapes (A is body 1; a facet is always A). `warm` is the normal
/// of the previous step (from A to B); without it GJK starts from the line of centres.
pub fn sphero_pair(
    a: &Placed,
    b: &Placed,
    warm: Option<&Vec3>,
    hint: u16,
    set: &SweptSettings,
) -> (Option<Touch<D3>>, QueryStats) {
    let (ma, mb) = (a.margin, b.margin);
    // A pair proved apart at the last step along `hint`: try that direction first; if it no
    // longer separates the swept shapes, the search starts as without it.
    let hint_calls = match a.test_hint(b, warm, hint, ma + mb, true) {
        HintTest::Apart => return (None, QueryStats::apart_by_hint(hint, true)),
        HintTest::Spent(n) => n,
    };
    let c0 = a.start_normal(b, warm);
    let scale = a.bound + b.bound;
    let gs = GjkSettings {
        rel_tol: set.gjk_rel_tol,
        separation: ma + mb,
        abs_tol: set.gjk_abs_tol * scale,
        max_iterations: set.gjk_max_iterations,
    };
    let sa = |n: &Vec3| a.kernel_support(n);
    let sb = |n: &Vec3| b.kernel_support(n);
    let g = gjk_distance(sa, sb, &-c0, &gs);
    let mut stats = QueryStats {
        iterations: g.iterations,
        support_calls: 2 * g.iterations + hint_calls,
        used_gjk: true,
        used_epa: false,
        converged: g.status != GjkStatus::MaxIterations,
        kink: false,
        separation_hint: 0,
    };
    // (apart: the direction from A to B along which the kernels were found apart)
    let apart = |mut stats: QueryStats| {
        stats.separation_hint = super::encode_direction(&-g.v);
        (None, stats)
    };
    let touch = |c: Vec3, point1: Vec3, point2: Vec3| -> Option<Touch<D3>> {
        let depth = (point1 - point2).dot(&c);
        if !(depth > 0.0) || !c.iter().all(|x| x.is_finite()) || !depth.is_finite() {
            return None;
        }
        Some(Touch {
            normal: c,
            depth,
            point1,
            point2,
            contact_point: (point1 + point2) * 0.5,
            // A facet, like a wall, takes the particle's radius (its own size is that of a mesh
            // triangle, which must not change the contact stiffness or the rolling radius).
            radii: if a.shape.kind().is_boundary() { [b.radius, b.radius] } else { [a.radius, b.radius] },
        })
    };
    match g.status {
        GjkStatus::Separated => apart(stats),
        GjkStatus::Converged | GjkStatus::MaxIterations if g.distance > gs.abs_tol => {
            if g.distance >= ma + mb {
                return apart(stats);
            }
            let c = -g.v / g.v.norm();
            let (mut p1, mut p2) = (g.pa + c * ma, g.pb - c * mb);
            if let Some(f) = a.shape.facet_geometry() {
                // A flat face of the particle on the facet: GJK's witness points are any pair of
                // the two parallel faces; act at the centre of pressure instead (the kernel's
                // boundary points weighted by how far they reach into the margin zone), which
                // keeps a particle resting on its face from being tipped.
                if (a.rot * f.normal()).dot(&c).abs() > 1.0 - set.face_parallel_tol {
                    if let Some(cp) = pressure_centre(b, &c, &g.pa) {
                        p2 = cp - c * (c.dot(&(cp - g.pb)) + mb);
                        p1 = p2 + c * (ma + mb - g.distance);
                    }
                }
            }
            (touch(c, p1, p2), stats)
        }
        _ => {
            // The kernels overlap.
            if let Some(f) = a.shape.facet_geometry() {
                let nf = a.rot * f.normal();
                let c = if (b.centre - a.origin).dot(&nf) >= 0.0 { nf } else { -nf };
                stats.support_calls += 1;
                let pk = b.kernel_support(&-c);
                let point2 = pk - c * mb;
                let depth = (a.origin - pk).dot(&c) + mb + ma;
                return (touch(c, point2 + c * depth, point2), stats);
            }
            stats.used_epa = true;
            let es = EpaSettings {
                rel_tol: set.epa_rel_tol,
                abs_tol: set.epa_abs_tol * scale,
                max_iterations: set.epa_max_iterations,
                max_faces: set.epa_max_faces,
            };
            let c = match epa_penetration(sa, sb, &c0, &es) {
                Some(e) => {
                    stats.iterations += e.iterations;
                    stats.support_calls += e.support_calls;
                    stats.converged &= e.converged;
                    e.normal
                }
                // Round-off: the kernels touch at a point; the previous normal is as good as any.
                None => c0,
            };
            stats.support_calls += 2;
            (touch(c, sa(&c) + c * ma, sb(&-c) - c * mb), stats)
        }
    }
}

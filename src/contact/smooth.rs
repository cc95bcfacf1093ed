//! Contacts of smooth convex shapes with a support map — superellipsoids, poly-superellipsoids
//! and spheres, in any pairing — by PCN, GJK or the hybrid (Sections 4–6), and of such shapes
//! with infinite walls (exact, through the support point along the wall normal).

use super::hybrid::{self, Algorithm};
use super::pcn::Outcome;
use super::support::{usable_warm, HintTest, Placed};
use super::{QueryStats, Touch};
use crate::math::{Linear, Real, Vec3, D3};
use crate::shape::Wall;

/// Contact of two placed smooth shapes (A is body 1). `warm` is the normal of the previous step
/// (Algorithm 1's cached angles); without it the search starts from the line of mass centres.
pub fn smooth_pair(
    a: &Placed,
    b: &Placed,
    warm: Option<&Vec3>,
    warm_kink: bool,
    hint: u16,
    algo: Algorithm,
    settings: &super::NarrowPhaseSettings,
) -> (Option<Touch<D3>>, QueryStats) {
    let is_warm = usable_warm(warm);
    // A pair proved apart at the last step along `hint`: try that direction first (Eq. 21); if it
    // no longer separates, the search starts as without it (the hint changes the work, never
    // the answer).
    let hint_calls = match a.test_hint(b, warm, hint, 0.0, false) {
        HintTest::Apart => return (None, QueryStats::apart_by_hint(hint, false)),
        HintTest::Spent(n) => n,
    };
    let c0 = a.start_normal(b, warm);
    let (out, used_gjk) = hybrid::run(a, b, &c0, algo, is_warm && warm_kink, settings);
    let mut stats = QueryStats {
        iterations: out.iterations,
        support_calls: out.support_calls + hint_calls,
        used_gjk,
        used_epa: false,
        converged: out.outcome != Outcome::Slow,
        kink: out.outcome == Outcome::Kink,
        separation_hint: 0,
    };
    let depth = out.depth();
    if out.outcome == Outcome::Separated || !(depth > 0.0) || !out.c.is_finite() || !depth.is_finite() {
        if out.outcome == Outcome::Separated {
            stats.separation_hint = super::encode_direction(&out.c);
        }
        return (None, stats);
    }
    let touch = Touch {
        normal: out.c,
        depth,
        point1: out.pa,
        point2: out.pb,
        contact_point: (out.pa + out.pb) * 0.5,
        radii: [a.radius, b.radius],
    };
    (Some(touch), stats)
}

/// Contact of an infinite wall (body 1, plane position `pw`) with a placed smooth shape: the
/// normal is the wall's `sense` (for `sense = 0` the side of the shape's mass centre), the deepest
/// point of the shape is its support point along the inward normal.
pub fn wall_smooth(w: &Wall, pw: &Vec3, b: &Placed) -> Option<Touch<D3>> {
    let k = w.axis;
    let side: Real = match w.sense {
        0 => {
            if b.centre[k] >= pw[k] {
                1.0
            } else {
                -1.0
            }
        }
        s => s as Real,
    };
    let normal = <D3 as crate::math::Dim>::unit(k) * side;
    let p = b.support(&-normal);
    let depth = (pw[k] - p[k]) * side;
    if !(depth > 0.0) {
        return None;
    }
    let mut p = p;
    // A flat face pressed on the wall: act at the centre of pressure, not at whichever corner
    // the support map picked (which would tip a cube resting on its face). Shapes without face
    // samples (smooth ones) keep the support point.
    if let Some(c) = super::sphero::pressure_centre(b, &normal, pw) {
        // Keep the depth; move the point within the wall's plane.
        p = c - normal * (normal.dot(&(c - p)));
    }
    let point1 = p + normal * depth;
    Some(Touch { normal, depth, point1, point2: p, contact_point: (point1 + p) * 0.5, radii: [b.radius, b.radius] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::query;
    use crate::math::Quat;
    use crate::shape::{PolySuperellipsoid, Shape3, Sphere, Superellipsoid};

    const ALGOS: [Algorithm; 3] = [Algorithm::Pcn, Algorithm::Gjk, Algorithm::Hybrid];

    #[test]
    fn round_superellipsoids_are_spheres() {
        let a = Shape3::from(Superellipsoid::new(1.0, 1.0, 1.0, 1.0, 1.0).unwrap());
        let b = Shape3::Sphere(Sphere::new(0.5).unwrap());
        let dir = Vec3::new(0.3, -0.5, 0.8).normalize();
        let qa = Quat::from_euler_angles(0.3, 0.2, 1.0);
        for algo in ALGOS {
            let (t, s) = query(&a, &Vec3::zeros(), &qa, &b, &(dir * 1.42), &Quat::identity(), algo, None);
            let t = t.unwrap_or_else(|| panic!("{algo:?} {s:?}"));
            assert!((t.depth - 0.08).abs() < 1e-9, "{algo:?} {t:?} {s:?}");
            assert!((t.normal - dir).norm() < 1e-6, "{algo:?}");
            let (t, _) = query(&a, &Vec3::zeros(), &qa, &b, &(dir * 1.52), &Quat::identity(), algo, None);
            assert!(t.is_none(), "{algo:?}");
        }
    }

    #[test]
    fn blocky_face_to_face() {
        // Two near-boxes (eps = 0.2, half-size 1) face to face, 1.95 apart with b turned by 0.002
        // rad about z: the contact is between b's -x face (normal (cos θ, sin θ, 0), θ = 0.002)
        // and a's +x side. Bounds: the sharp boxes would give 1 − 0.95 cos θ + 0.7 sin θ
        // = 0.05140 (a's support reaching the corner y = 1); a's rounded edges give less, and
        // at least the face-to-face 2 − 1.95 = 0.05. PCN and GJK are independent algorithms:
        // they must agree.
        let a = Shape3::from(Superellipsoid::new(1.0, 1.0, 1.0, 0.2, 0.2).unwrap());
        let b = Shape3::from(PolySuperellipsoid::new([1.0, 1.0], [1.0, 1.0], [1.0, 1.0], 0.2, 0.2).unwrap());
        let th: Real = 0.002;
        let face_normal = Vec3::new(th.cos(), th.sin(), 0.0);
        let mut found = vec![];
        for algo in ALGOS {
            let (t, s) = query(
                &a,
                &Vec3::zeros(),
                &Quat::identity(),
                &b,
                &Vec3::new(1.95, 0.3, -0.2),
                &Quat::from_euler_angles(0.001, 0.0, 0.002),
                algo,
                None,
            );
            let t = t.unwrap_or_else(|| panic!("{algo:?} {s:?}"));
            assert!(t.depth > 0.05 && t.depth < 1.0 - 0.95 * th.cos() + 0.7 * th.sin(), "{algo:?} depth {}", t.depth);
            assert!(t.normal.angle(&face_normal) < 1e-4, "{algo:?} normal {:?}", t.normal);
            found.push(t);
        }
        for t in &found[1..] {
            assert!((t.depth - found[0].depth).abs() < 1e-9, "depths {} vs {}", t.depth, found[0].depth);
            assert!(t.normal.angle(&found[0].normal) < 1e-6);
        }
    }
}

//! Narrow phase: exact contact geometry of a pair of shapes, dispatched by `match` on the
//! shape pair. One file per pair kind or algorithm; all computed with the normal from body 1 to
//! body 2.
//!
//! - spheres, disks, walls: analytic ([`sphere_sphere`], [`wall_sphere`]);
//! - superellipsoids, poly-superellipsoids and spheres among each other: PCN (Algorithm 1,
//!   [`pcn`]), GJK on eroded shapes (Algorithm 2, [`gjk`]) or the hybrid (Algorithm 3,
//!   [`hybrid`]), on the support maps of [`support`];
//! - those shapes with walls: exact through the support point ([`smooth::wall_smooth`]);
//! - GJK particles (kernel + margin) with any support-map shape and facets: GJK on the kernels,
//!   Eq. (30), EPA when the kernels overlap ([`sphero`], [`epa`]).

pub mod curvature;
mod dispatch;
pub mod epa;
pub mod gjk;
pub mod hybrid;
pub mod pcn;
pub mod pcn2d;
pub mod settings;
pub mod smooth;
mod sphere_sphere;
pub mod sphero;
mod stats;
pub mod support;
mod wall_sphere;

pub use dispatch::{pair_algorithm, PairAlgorithm};
pub use hybrid::Algorithm;
pub use settings::{HybridSettings, NarrowPhaseSettings, SweptSettings};
pub use sphere_sphere::sphere_sphere;
pub use stats::{ContactStats, StatsSink};
pub use wall_sphere::wall_sphere;

use crate::math::{Dim, Quat, Real, Vec2, Vec3, D2, D3};
use crate::shape::{Shape2, Shape3, ShapeGeometry};
use crate::state::State;
use support::{Placed, Pose};

/// A unit direction packed into 16 bits (octahedral map, 255 levels per coordinate: within 1°
/// resolution), 0 meaning none: the separating direction a non-touching pair of support-map
/// shapes was last proved apart along, kept in the 2 spare bytes of an [`crate::interaction::Interaction`] so that
/// the next step's query starts from it.
pub fn encode_direction(n: &Vec3) -> u16 {
    let s = n.x.abs() + n.y.abs() + n.z.abs();
    if !(s > 0.0) || !s.is_finite() {
        return 0;
    }
    let (mut u, mut v) = (n.x / s, n.y / s);
    if n.z < 0.0 {
        let (au, av) = (u.abs(), v.abs());
        u = (1.0 - av).copysign(u);
        v = (1.0 - au).copysign(v);
    }
    let q = |x: Real| ((x.clamp(-1.0, 1.0) + 1.0) * 127.0).round() as u16;
    q(u) * 255 + q(v) + 1
}

/// The direction of [`encode_direction`] (unit), `None` for 0.
pub fn decode_direction(code: u16) -> Option<Vec3> {
    if code == 0 {
        return None;
    }
    let k = code - 1;
    let (u, v) = ((k / 255) as Real / 127.0 - 1.0, (k % 255) as Real / 127.0 - 1.0);
    let z = 1.0 - u.abs() - v.abs();
    let (x, y) = if z < 0.0 { ((1.0 - v.abs()).copysign(u), (1.0 - u.abs()).copysign(v)) } else { (u, v) };
    let d = Vec3::new(x, y, z);
    let l = d.norm();
    (l > 0.0).then(|| d / l)
}

/// Result of a narrow-phase query on a touching pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch<D: Dim> {
    /// Unit normal from body 1 to body 2.
    pub normal: D::V,
    /// Penetration depth (> 0).
    pub depth: Real,
    /// Point of body 1's surface deepest inside body 2.
    pub point1: D::V,
    /// Point of body 2's surface deepest inside body 1.
    pub point2: D::V,
    /// Contact point (midway between point1 and point2).
    pub contact_point: D::V,
    /// Radii of the two bodies as seen by the rolling law.
    pub radii: [Real; 2],
}

/// Work done by one iterative narrow-phase query (PCN/GJK/hybrid).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QueryStats {
    /// Iterations (LM iterations plus GJK iterations).
    pub iterations: u32,
    /// Evaluations of a support function.
    pub support_calls: u32,
    /// Whether GJK ran (the GJK algorithm, or the hybrid's fallback).
    pub used_gjk: bool,
    /// Whether the kernels overlapped and EPA gave the depth (GJK particles).
    pub used_epa: bool,
    /// Whether the search converged (false: the best estimate was used).
    pub converged: bool,
    /// Whether the normal was accepted at a kink minimum of the overlap (see
    /// [`pcn::Outcome::Kink`]); the next step's warm start checks it first.
    pub kink: bool,
    /// For a pair found apart: the direction (A to B) that proved it, packed by
    /// [`encode_direction`] (0: none), for the next query's start ([`PairQuery::hint`]).
    pub separation_hint: u16,
}

impl QueryStats {
    /// A query that the separation hint alone proved apart (two support calls).
    pub fn apart_by_hint(hint: u16, used_gjk: bool) -> Self {
        QueryStats { support_calls: 2, used_gjk, converged: true, separation_hint: hint, ..Default::default() }
    }
}

/// What a query knows besides the two shapes.
#[derive(Clone, Copy, Debug)]
pub struct PairQuery<'a, D: Dim> {
    /// Normal of the previous step (warm start), if the pair was touching.
    pub warm: Option<&'a D::V>,
    /// The previous normal was a kink minimum ([`QueryStats::kink`]).
    pub warm_kink: bool,
    /// Without `warm`: the direction the pair was last proved apart along
    /// ([`QueryStats::separation_hint`]; 0: none), where the search starts instead of the line
    /// of centres.
    pub hint: u16,
    /// Algorithm for the iterative pairs.
    pub algo: Algorithm,
    /// Tolerances of the iterative pairs.
    pub settings: &'a NarrowPhaseSettings,
}

/// Contact detection between two shapes of a dimension.
pub trait NarrowPhase<D: Dim> {
    /// Whether the shape has a per-step [`NarrowPhase::pose`] (support-map shapes).
    fn needs_pose(shape: &Self) -> bool;
    /// World placement of the shape frame, computed once per body and step before the pair
    /// queries, so that a body in many pairs is placed once.
    fn pose(shape: &Self, state: &State<D>) -> support::Pose;
    /// Geometry of the pair (`a` is body 1), or `None` when not touching; plus the work done
    /// when the pair is solved iteratively. `pa`, `pb` are the bodies' [`NarrowPhase::pose`]s.
    /// Pairs no functor can handle also give `None` (the interaction loop reports them first).
    #[allow(clippy::too_many_arguments)]
    fn collide(
        a: &Self,
        sa: &State<D>,
        pa: &support::Pose,
        b: &Self,
        sb: &State<D>,
        pb: &support::Pose,
        q: &PairQuery<D>,
    ) -> (Option<Touch<D>>, Option<QueryStats>);
    /// Relative curvatures `(A, B)`, `A ≤ B`, of the two surfaces at a contact of `a` (body 1) and
    /// `b` with unit normal `normal` and surface points `p1`, `p2` ([`curvature`]).
    #[allow(clippy::too_many_arguments)]
    fn relative_curvatures(
        a: &Self,
        sa: &State<D>,
        pa: &Pose,
        p1: &D::V,
        b: &Self,
        sb: &State<D>,
        pb: &Pose,
        p2: &D::V,
        normal: &D::V,
    ) -> (Real, Real);
    /// Whether those curvatures depend on where the surfaces touch (superquadrics).
    fn curvature_varies(a: &Self, b: &Self) -> bool;
}

impl NarrowPhase<D3> for Shape3 {
    fn relative_curvatures(
        a: &Self,
        _: &State<D3>,
        pa: &Pose,
        p1: &Vec3,
        b: &Self,
        _: &State<D3>,
        pb: &Pose,
        p2: &Vec3,
        normal: &Vec3,
    ) -> (Real, Real) {
        let c1 = curvature::surface_curvature(a, pa, p1);
        let c2 = curvature::surface_curvature(b, pb, p2);
        curvature::relative_curvatures(&c1, &c2, normal)
    }
    fn curvature_varies(a: &Self, b: &Self) -> bool {
        curvature::varies(a) || curvature::varies(b)
    }
    #[inline]
    fn needs_pose(shape: &Self) -> bool {
        Pose::needed(shape)
    }
    #[inline]
    fn pose(shape: &Self, state: &State<D3>) -> support::Pose {
        support::Pose::of(shape, &state.pos, &state.ori)
    }
    #[inline]
    fn collide(
        a: &Self,
        sa: &State<D3>,
        pose_a: &support::Pose,
        b: &Self,
        sb: &State<D3>,
        pose_b: &support::Pose,
        q: &PairQuery<D3>,
    ) -> (Option<Touch<D3>>, Option<QueryStats>) {
        let Some(algo) = pair_algorithm(a.contact_class(), b.contact_class()) else { return (None, None) };
        match (algo, a, b) {
            (PairAlgorithm::SphereSphere, Shape3::Sphere(s1), Shape3::Sphere(s2)) => {
                (sphere_sphere::<D3>(s1.radius, &sa.pos, s2.radius, &sb.pos), None)
            }
            (PairAlgorithm::WallSphere, Shape3::Wall(w), Shape3::Sphere(s)) => {
                (wall_sphere::<D3>(w, &sa.pos, s.radius, &sb.pos), None)
            }
            (PairAlgorithm::WallSupport, Shape3::Wall(w), _) => match Placed::with_pose(b, &sb.pos, pose_b) {
                Some(pb) => (smooth::wall_smooth(w, &sa.pos, &pb), None),
                None => (None, None),
            },
            (PairAlgorithm::SweptKernels | PairAlgorithm::Smooth, _, _) => {
                match (Placed::with_pose(a, &sa.pos, pose_a), Placed::with_pose(b, &sb.pos, pose_b)) {
                    (Some(pa), Some(pb)) => {
                        let (t, s) = if algo == PairAlgorithm::SweptKernels {
                            sphero::sphero_pair(&pa, &pb, q.warm, q.hint, &q.settings.swept)
                        } else {
                            smooth::smooth_pair(&pa, &pb, q.warm, q.warm_kink, q.hint, q.algo, q.settings)
                        };
                        (t, Some(s))
                    }
                    _ => (None, None),
                }
            }
            // The classes of the table are those of the variants matched above.
            _ => (None, None),
        }
    }
}

impl NarrowPhase<D2> for Shape2 {
    /// Disks contact as spheres of their radius (the 2D Hertz law is the 3D sphere law, see
    /// [`crate::law::hertz`]); a superellipse as the sphere of its boundary's radius of curvature at
    /// the contact point, clamped to [r_eq/CLAMP, CLAMP·r_eq] as in 3D ([`curvature::CLAMP`]);
    /// walls are flat.
    fn relative_curvatures(
        a: &Self,
        sa: &State<D2>,
        _: &Pose,
        p1: &Vec2,
        b: &Self,
        sb: &State<D2>,
        _: &Pose,
        p2: &Vec2,
        _: &Vec2,
    ) -> (Real, Real) {
        let k = |s: &Shape2, st: &State<D2>, p: &Vec2| match s {
            Shape2::Disk(d) => 1.0 / d.radius,
            Shape2::Superellipse(e) => {
                let x = st.ori.inverse() * (p - e.shape_origin(&st.pos, &st.ori));
                let r_eq = e.equivalent_radius().unwrap_or(1.0);
                let k = e.curvature(&x);
                let (lo, hi) = (1.0 / (curvature::CLAMP * r_eq), curvature::CLAMP / r_eq);
                if k.is_nan() {
                    lo
                } else {
                    k.clamp(lo, hi)
                }
            }
            Shape2::Wall(_) | Shape2::Fwall(_) | Shape2::Clump(_) => 0.0,
        };
        let h = 0.5 * (k(a, sa, p1) + k(b, sb, p2));
        (h, h)
    }
    fn curvature_varies(a: &Self, b: &Self) -> bool {
        matches!(a, Shape2::Superellipse(_)) || matches!(b, Shape2::Superellipse(_))
    }
    #[inline]
    fn needs_pose(_: &Self) -> bool {
        false
    }
    #[inline]
    fn pose(_: &Self, _: &State<D2>) -> support::Pose {
        support::Pose::default()
    }
    #[inline]
    fn collide(
        a: &Self,
        sa: &State<D2>,
        _: &support::Pose,
        b: &Self,
        sb: &State<D2>,
        _: &support::Pose,
        q: &PairQuery<D2>,
    ) -> (Option<Touch<D2>>, Option<QueryStats>) {
        let place = pcn2d::Placed2::of;
        match (a, b) {
            (Shape2::Disk(s1), Shape2::Disk(s2)) => (sphere_sphere::<D2>(s1.radius, &sa.pos, s2.radius, &sb.pos), None),
            (Shape2::Wall(w), Shape2::Disk(s)) => (wall_sphere::<D2>(w, &sa.pos, s.radius, &sb.pos), None),
            (Shape2::Fwall(f), Shape2::Disk(d)) => {
                let [v1, v2] = f.vertices(&sa.pos, &sa.ori);
                (pcn2d::segment_disk(&v1, &v2, &sb.pos, d.radius), None)
            }
            (Shape2::Wall(w), Shape2::Superellipse(_)) => match place(b, sb) {
                Some(pb) => (pcn2d::wall_pair(w, &sa.pos, &pb), None),
                None => (None, None),
            },
            (Shape2::Superellipse(_), _) | (_, Shape2::Superellipse(_)) => match (place(a, sa), place(b, sb)) {
                (Some(pa), Some(pb)) => {
                    let (t, evals) = pcn2d::pair(&pa, &pb, q.warm);
                    let stats = QueryStats {
                        iterations: evals,
                        support_calls: 2 * evals,
                        converged: true,
                        ..Default::default()
                    };
                    (t, Some(stats))
                }
                _ => (None, None),
            },
            _ => (None, None),
        }
    }
}

/// Scene-free pair query of two 3D shapes with body states `(pos, ori)` (mass centre and
/// principal axes, as in [`State`]): the contact geometry with the normal from `a` to `b`, or
/// `None` when they do not touch, and the work of the iterative search (zero for analytic pairs).
/// `warm` is an optional initial normal guess (from `a` to `b`).
#[allow(clippy::too_many_arguments)]
pub fn query(
    a: &Shape3,
    pos_a: &Vec3,
    ori_a: &Quat,
    b: &Shape3,
    pos_b: &Vec3,
    ori_b: &Quat,
    algo: Algorithm,
    warm: Option<&Vec3>,
) -> (Option<Touch<D3>>, QueryStats) {
    query_with(a, pos_a, ori_a, b, pos_b, ori_b, algo, warm, &NarrowPhaseSettings::default())
}

/// [`query`] with the given tolerances.
#[allow(clippy::too_many_arguments)]
pub fn query_with(
    a: &Shape3,
    pos_a: &Vec3,
    ori_a: &Quat,
    b: &Shape3,
    pos_b: &Vec3,
    ori_b: &Quat,
    algo: Algorithm,
    warm: Option<&Vec3>,
    settings: &NarrowPhaseSettings,
) -> (Option<Touch<D3>>, QueryStats) {
    let sa = State::<D3> { pos: *pos_a, ori: *ori_a, ..Default::default() };
    let sb = State::<D3> { pos: *pos_b, ori: *ori_b, ..Default::default() };
    if b.kind().first_rank() < a.kind().first_rank() {
        // The functors take walls first: swap, then express the result from a to b again.
        let w = warm.map(|n| -n);
        let (pa, pb) = (Shape3::pose(a, &sa), Shape3::pose(b, &sb));
        let (t, s) = Shape3::collide(
            b,
            &sb,
            &pb,
            a,
            &sa,
            &pa,
            &PairQuery { warm: w.as_ref(), warm_kink: false, hint: 0, algo, settings },
        );
        let t = t.map(|t| Touch {
            normal: -t.normal,
            point1: t.point2,
            point2: t.point1,
            radii: [t.radii[1], t.radii[0]],
            ..t
        });
        return (t, s.unwrap_or_default());
    }
    let (pa, pb) = (Shape3::pose(a, &sa), Shape3::pose(b, &sb));
    let (t, s) =
        Shape3::collide(a, &sa, &pa, b, &sb, &pb, &PairQuery { warm, warm_kink: false, hint: 0, algo, settings });
    (t, s.unwrap_or_default())
}

#[cfg(test)]
mod direction_tests {
    use super::{decode_direction, encode_direction};
    use crate::math::Vec3;

    #[test]
    fn packed_directions_come_back_within_a_degree() {
        assert_eq!(decode_direction(0), None);
        assert_eq!(encode_direction(&Vec3::zeros()), 0);
        assert_eq!(encode_direction(&Vec3::new(f64::NAN, 0.0, 1.0)), 0);
        let mut worst: f64 = 0.0;
        // axes, diagonals and a spiral over the whole sphere (both hemispheres)
        let mut dirs: Vec<Vec3> = (0..3)
            .flat_map(|k| [1.0, -1.0].map(|s| Vec3::ith(k, s)))
            .chain([Vec3::new(1.0, 1.0, 1.0), Vec3::new(-1.0, 1.0, -1.0), Vec3::new(1.0, -1.0, -1.0)])
            .collect();
        let n = 20_000;
        for k in 0..n {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = k as f64 * 2.399_963_229_728_653;
            dirs.push(Vec3::new(r * phi.cos(), r * phi.sin(), z));
        }
        for d in dirs {
            let d = d.normalize();
            let code = encode_direction(&d);
            assert_ne!(code, 0);
            let e = decode_direction(code).unwrap();
            assert!((e.norm() - 1.0).abs() < 1e-12);
            worst = worst.max(d.dot(&e).clamp(-1.0, 1.0).acos());
        }
        assert!(worst < 1.0_f64.to_radians(), "worst angle {worst} rad");
        assert!(worst > 0.05_f64.to_radians(), "worst angle {worst} rad: the packing cannot be that fine");
    }
}

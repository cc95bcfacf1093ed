//! Clumps (SudoDEM/YADE's `O.bodies.appendClumped`, `O.bodies.clump`): rigid unions of member
//! bodies of any prime shape.
//!
//! **Mass properties** of the union, overlaps counted once:
//! - members that do not overlap (spheres and disks tested exactly, other shapes by their
//!   bounding spheres): the sum of the members' exact properties (parallel-axis theorem), exact to
//!   round-off;
//! - overlapping members: a quadrature. Along lines parallel to x through the midpoints of a
//!   regular grid over the union's (y, z) extent (y in 2D) each member's chord is found — in
//!   closed form for spheres and disks, by bisection of the shape's inside test for the others —
//!   and the union of the chords integrated exactly for 1, x, x² (a point inside several members
//!   takes the density of the first). The grid has `discretization` lines along the smallest
//!   extent (60 when 0 is given): the error comes from the silhouette (the chord's square-root
//!   edge) and falls roughly as h^1.5; two overlapping spheres (tests/clump.rs): mass within
//!   6e-4 and principal moments within 1.3e-3 at 60 lines, 6e-6 and 4e-5 at 200.
//!
//! **Motion.** The clump body (shape [`crate::shape::Clump`]) sits at the union's mass centre
//! with its principal axes; it is integrated as one rigid aspherical body from the sum of its
//! members' forces and of their torques about its centre (in member order: deterministic). Its
//! members are not integrated: after each step they take their poses in the clump frame and the
//! rigid-body velocity v + ω × r. Members of one clump never interact.

use crate::body::{Body, BodyId};
use crate::error::SimError;
use crate::math::{Linear, Quat, Real, Vec3};
use crate::scene::Scene;
use crate::shape::{Clump, ShapeGeometry, ShapeKind, ShapeSet};
use crate::space::Space;
use nalgebra::{Matrix3, SymmetricEigen, UnitQuaternion};

/// Lines along the smallest extent of the quadrature when the caller gives 0.
pub const DEFAULT_DISCRETIZATION: usize = 60;

/// A member as the mass computation sees it, embedded in 3D (z = 0 in 2D).
pub struct MemberMass<'a> {
    /// Mass.
    pub mass: Real,
    /// Mass centre.
    pub centre: Vec3,
    /// Inertia tensor about the mass centre (world axes; in 2D only the zz entry is meaningful).
    pub inertia: Matrix3<Real>,
    /// Ball enclosing the member: centre and radius.
    pub ball: (Vec3, Real),
    /// A sphere or disk: its exact chord along x.
    pub is_ball: bool,
    /// World box.
    pub lo: Vec3,
    /// World box.
    pub hi: Vec3,
    /// Point inside test.
    pub inside: crate::space::InsideTest<'a>,
    /// Density (mass over volume, area in 2D).
    pub density: Real,
}

/// Mass, mass centre and inertia tensor (about the centre, world axes) of a union.
#[derive(Clone, Debug)]
pub struct UnionMass {
    /// Mass.
    pub mass: Real,
    /// Mass centre.
    pub centre: Vec3,
    /// Inertia tensor about the centre.
    pub inertia: Matrix3<Real>,
    /// Whether the members overlapped (the quadrature was used).
    pub overlapping: bool,
}

fn parallel_axis(m: Real, d: &Vec3) -> Matrix3<Real> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

/// The chord of member `m` on the line (·, y, z): its x-interval, if the line meets it.
fn chord(m: &MemberMass<'_>, y: Real, z: Real, dim: usize) -> Option<(Real, Real)> {
    if m.is_ball {
        let (c, r) = m.ball;
        let d2 = (y - c.y).powi(2) + if dim == 3 { (z - c.z).powi(2) } else { 0.0 };
        let h2 = r * r - d2;
        return (h2 > 0.0).then(|| (c.x - h2.sqrt(), c.x + h2.sqrt()));
    }
    if y < m.lo.y || y > m.hi.y || (dim == 3 && (z < m.lo.z || z > m.hi.z)) {
        return None;
    }
    let p = |x: Real| Vec3::new(x, y, z);
    let (a, b) = (m.lo.x, m.hi.x);
    // an inside point (convex members: the chord is one interval)
    const SCAN: usize = 48;
    let xin = (0..SCAN).map(|k| a + (b - a) * (k as Real + 0.5) / SCAN as Real).find(|&x| (m.inside)(&p(x)))?;
    let bisect = |mut i: Real, mut o: Real| {
        for _ in 0..52 {
            let mid = 0.5 * (i + o);
            if (m.inside)(&p(mid)) {
                i = mid;
            } else {
                o = mid;
            }
        }
        0.5 * (i + o)
    };
    Some((bisect(xin, a - 1e-12 * (b - a)), bisect(xin, b + 1e-12 * (b - a))))
}

/// Mass properties of the union of `members` (module docs); `dim` is 2 or 3.
pub fn union_mass(members: &[MemberMass<'_>], discretization: usize, dim: usize) -> UnionMass {
    let overlapping = members
        .iter()
        .enumerate()
        .any(|(i, a)| members[i + 1..].iter().any(|b| (a.ball.0 - b.ball.0).norm() < a.ball.1 + b.ball.1));
    if !overlapping {
        let mass: Real = members.iter().map(|m| m.mass).sum();
        let centre = members.iter().map(|m| m.centre * m.mass).sum::<Vec3>() / mass;
        let inertia = members.iter().map(|m| m.inertia + parallel_axis(m.mass, &(m.centre - centre))).sum();
        return UnionMass { mass, centre, inertia, overlapping };
    }
    let lo = members.iter().fold(Vec3::repeat(Real::INFINITY), |a, m| a.inf(&m.lo));
    let hi = members.iter().fold(Vec3::repeat(Real::NEG_INFINITY), |a, m| a.sup(&m.hi));
    let ext = hi - lo;
    let n = if discretization > 0 { discretization } else { DEFAULT_DISCRETIZATION };
    let smallest = if dim == 3 { ext.y.min(ext.z) } else { ext.y };
    let h = smallest / n as Real;
    let ny = ((ext.y / h).ceil() as usize).max(1);
    let nz = if dim == 3 { ((ext.z / h).ceil() as usize).max(1) } else { 1 };
    let (hy, hz) = (ext.y / ny as Real, if dim == 3 { ext.z / nz as Real } else { 1.0 });
    // ∫ρ, ∫ρx, ∫ρ x xᵀ
    let (mut m0, mut m1, mut m2) = (0.0, Vec3::zeros(), Matrix3::zeros());
    let mut covered: Vec<(Real, Real)> = vec![];
    for j in 0..ny {
        let y = lo.y + (j as Real + 0.5) * hy;
        for k in 0..nz {
            let z = if dim == 3 { lo.z + (k as Real + 0.5) * hz } else { 0.0 };
            let w = hy * hz;
            covered.clear();
            for m in members {
                let Some((a, b)) = chord(m, y, z, dim) else { continue };
                // the parts of [a, b] no earlier member covers
                let mut parts = vec![(a, b)];
                for &(ca, cb) in &covered {
                    parts = parts
                        .into_iter()
                        .flat_map(|(pa, pb)| {
                            let mut o = vec![];
                            if pa < ca.min(pb) {
                                o.push((pa, ca.min(pb)));
                            }
                            if pb > cb.max(pa) {
                                o.push((cb.max(pa), pb));
                            }
                            o
                        })
                        .collect();
                }
                for (pa, pb) in parts {
                    let rw = m.density * w;
                    let (i0, i1, i2) = (pb - pa, 0.5 * (pb * pb - pa * pa), (pb.powi(3) - pa.powi(3)) / 3.0);
                    m0 += rw * i0;
                    m1 += Vec3::new(i1, y * i0, z * i0) * rw;
                    let (xx, yy, zz) = (i2, y * y * i0, z * z * i0);
                    let (xy, xz, yz) = (y * i1, z * i1, y * z * i0);
                    m2 += Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) * rw;
                }
                covered.push((a, b));
            }
        }
    }
    let centre = m1 / m0;
    let jc = m2 - centre * centre.transpose() * m0;
    let inertia = Matrix3::identity() * jc.trace() - jc;
    UnionMass { mass: m0, centre, inertia, overlapping }
}

/// The principal frame of an inertia tensor: moments and the rotation principal → world (a
/// proper rotation).
pub fn principal(inertia: &Matrix3<Real>) -> (Vec3, Quat) {
    let e = SymmetricEigen::new(*inertia);
    let mut r = e.eigenvectors;
    if r.determinant() < 0.0 {
        let c = -r.column(2);
        r.set_column(2, &c);
    }
    let q = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(r));
    (e.eigenvalues, q)
}

impl<D: Space> Scene<D> {
    /// `O.bodies.clump(ids)` / `appendClumped`: make the bodies `ids` one rigid clump (module
    /// docs) with `discretization` lines of the overlap quadrature (0: the default); returns the
    /// clump's id. The clump takes the rigid motion of its members' momenta (members moving
    /// rigidly keep their motion).
    pub fn clump_bodies(&mut self, ids: &[usize], discretization: usize) -> Result<BodyId, SimError> {
        self.clump_into(ids, discretization, None)
    }

    /// Make `ids` a clump: a new clump body, or the existing clump body `reuse` (dissolved before)
    /// refilled.
    fn clump_into(&mut self, ids: &[usize], discretization: usize, reuse: Option<usize>) -> Result<BodyId, SimError> {
        if ids.is_empty() {
            return Err(SimError::Invalid("a clump needs at least one member".into()));
        }
        for (k, &id) in ids.iter().enumerate() {
            let Some(b) = self.bodies.get(id) else {
                return Err(SimError::range("id", id, &format!("must be a body id (0..{})", self.bodies.len())));
            };
            if ids[..k].contains(&id) {
                return Err(SimError::Invalid(format!("body #{id} is listed twice for the clump")));
            }
            if b.erased {
                return Err(SimError::Invalid(format!("body #{id} is erased: it cannot join a clump")));
            }
            if let Some(c) = b.clump {
                return Err(SimError::Invalid(format!("body #{id} is already a member of clump #{c}")));
            }
            let kind = b.shape.kind();
            if kind.is_boundary() || kind == ShapeKind::Clump {
                return Err(SimError::Invalid(format!(
                    "body #{id} is a {}: clumps are made of particles (spheres, superellipsoids, poly-superellipsoids, GJK particles, capsules; disks and superellipses in 2D)",
                    kind.name()
                )));
            }
            if !b.dynamic || !(b.state.mass > 0.0) {
                return Err(SimError::Invalid(format!(
                    "body #{id} is not dynamic or has no mass: a clump's members must be free particles"
                )));
            }
        }
        let dim = D::N;
        let members: Vec<MemberMass<'_>> = ids
            .iter()
            .map(|&id| {
                let b = &self.bodies[id];
                let st = &b.state;
                let q = D::rot_to_quat(&st.ori);
                let r = q.to_rotation_matrix();
                let moments = D::moments_to3(&st.inertia);
                let inertia = r.matrix() * Matrix3::from_diagonal(&moments) * r.matrix().transpose();
                let bb = b.shape.aabb(&st.pos, &st.ori);
                let (mut lo, mut hi) = (Vec3::zeros(), Vec3::zeros());
                for k in 0..dim {
                    lo[k] = bb.min.get(k);
                    hi[k] = bb.max.get(k);
                }
                let centre = crate::cell::to3(&st.pos);
                let radius = b.shape.bounding_radius().unwrap_or(0.0);
                let volume = crate::shape::ParticleVolume::particle_volume(&b.shape);
                MemberMass {
                    mass: st.mass,
                    centre,
                    inertia,
                    ball: (centre, radius),
                    is_ball: matches!(b.shape.kind(), ShapeKind::Sphere | ShapeKind::Disk),
                    lo,
                    hi,
                    inside: D::point_inside(b),
                    density: st.mass / volume,
                }
            })
            .collect();
        let u = union_mass(&members, discretization, dim);
        drop(members);
        if !(u.mass > 0.0 && u.centre.iter().all(|x| x.is_finite())) {
            return Err(SimError::Invalid("the clump's mass could not be computed (no member volume found)".into()));
        }
        let (moments, q) =
            if dim == 3 { principal(&u.inertia) } else { (Vec3::new(0.0, 0.0, u.inertia[(2, 2)]), Quat::identity()) };
        // The rigid motion that best carries the members' momenta: v = Σ mᵢvᵢ / Σ mᵢ and
        // ω = I⁻¹ L with L and I the members' angular momentum and inertia about the centre (the
        // members' own masses, so that overlaps do not inflate the velocities; members already
        // moving rigidly keep exactly their motion).
        // (about the members' own mass centre cm, then carried to the union's centre)
        let msum: Real = ids.iter().map(|&id| self.bodies[id].state.mass).sum();
        let cm = ids
            .iter()
            .map(|&id| crate::cell::to3(&self.bodies[id].state.pos) * self.bodies[id].state.mass)
            .sum::<Vec3>()
            / msum;
        let (mut p, mut l, mut isum) = (Vec3::zeros(), Vec3::zeros(), Matrix3::zeros());
        for &id in ids {
            let st = &self.bodies[id].state;
            let v = crate::cell::to3(&st.vel);
            let d = crate::cell::to3(&st.pos) - cm;
            p += v * st.mass;
            let qm = D::rot_to_quat(&st.ori);
            let w = D::ang_to3(&st.ang_vel);
            let wl = qm.inverse_transform_vector(&w);
            let mom = D::moments_to3(&st.inertia);
            l += d.cross(&v) * st.mass + qm.transform_vector(&wl.component_mul(&mom));
            let r = qm.to_rotation_matrix();
            isum += r.matrix() * Matrix3::from_diagonal(&mom) * r.matrix().transpose() + parallel_axis(st.mass, &d);
        }
        let w = if dim == 3 {
            isum.try_inverse().map(|inv| inv * l).unwrap_or_else(Vec3::zeros)
        } else if isum[(2, 2)] > 0.0 {
            Vec3::new(0.0, 0.0, l.z / isum[(2, 2)])
        } else {
            Vec3::zeros()
        };
        let v = p / msum + w.cross(&(u.centre - cm));
        let ori = D::quat_to_rot(&q);
        let pos: D::V = crate::cell::from3(&u.centre);
        let mut shape = Clump::<D>::default();
        for &id in ids {
            let st = &self.bodies[id].state;
            shape.members.push(id as u32);
            shape.rel_pos.push(D::inv_rotate(&ori, &(st.pos - pos)));
            shape.rel_ori.push(D::quat_to_rot(&(q.inverse() * D::rot_to_quat(&st.ori))));
        }
        let first = &self.bodies[ids[0]];
        let state = crate::state::State::<D> {
            pos,
            ori,
            vel: crate::cell::from3(&v),
            ang_vel: D::ang_from3(&w),
            mass: u.mass,
            inertia: D::moments_from3(&moments),
            ref_pos: pos,
            ref_ori: ori,
            ..Default::default()
        };
        let mut body = Body::new(D::Shape::from_clump(shape), first.material, state);
        body.bounded = false;
        body.aspherical = dim == 3;
        body.mask = first.mask;
        let cid = match reuse {
            Some(c) => {
                // the clump keeps what the user set on it: fixed or not, blocked degrees of
                // freedom, damping, reference pose, mask, material, display
                let old = &self.bodies[c];
                body.id = c;
                body.dynamic = old.dynamic;
                body.mask = old.mask;
                body.material = old.material;
                body.wire = old.wire;
                body.highlight = old.highlight;
                body.state.blocked = old.state.blocked;
                body.state.is_damped = old.state.is_damped;
                body.state.ref_pos = old.state.ref_pos;
                body.state.ref_ori = old.state.ref_ori;
                body.shape.set_color(old.shape.color());
                if !old.dynamic {
                    body.state.vel = old.state.vel;
                    body.state.ang_vel = old.state.ang_vel;
                }
                self.bodies[c] = body;
                BodyId(c)
            }
            None => self.add_body(body)?,
        };
        for &id in ids {
            self.bodies[id].clump = Some(cid.0 as u32);
            for &other in ids {
                if other != id {
                    self.interactions.erase(id as u32, other as u32);
                }
            }
        }
        if !self.clumps.contains(&(cid.0 as u32)) {
            self.clumps.push(cid.0 as u32);
        }
        update_members(&mut self.bodies, &self.clumps);
        self.bodies_version += 1;
        Ok(cid)
    }

    /// The member ids of clump `clump` (an error naming it when it is not a clump).
    pub fn clump_members(&self, clump: usize) -> Result<Vec<usize>, SimError> {
        match self.bodies.get(clump).filter(|b| !b.erased).and_then(|b| b.shape.as_clump()) {
            Some(c) => Ok(c.members.iter().map(|&m| m as usize).collect()),
            None => Err(SimError::Invalid(format!("body #{clump} is not a clump"))),
        }
    }

    /// Whether body `id` may become a clump member (the checks of [`Self::clump_into`]).
    fn check_member(&self, id: usize) -> Result<(), SimError> {
        let Some(b) = self.bodies.get(id) else {
            return Err(SimError::range("id", id, &format!("must be a body id (0..{})", self.bodies.len())));
        };
        let kind = b.shape.kind();
        if b.erased {
            Err(SimError::Invalid(format!("body #{id} is erased: it cannot join a clump")))
        } else if kind.is_boundary() || kind == ShapeKind::Clump {
            Err(SimError::Invalid(format!("body #{id} is a {}: clumps are made of particles", kind.name())))
        } else if !b.dynamic || !(b.state.mass > 0.0) {
            Err(SimError::Invalid(format!(
                "body #{id} is not dynamic or has no mass: a clump's members must be free particles"
            )))
        } else {
            Ok(())
        }
    }

    /// Free the members of clump `clump` (they keep their rigid-body velocities); the clump body
    /// stays, empty, for [`Self::clump_into`] to refill.
    fn dissolve(&mut self, clump: usize) -> Result<Vec<usize>, SimError> {
        let members = self.clump_members(clump)?;
        update_members(&mut self.bodies, &[clump as u32]);
        for &m in &members {
            self.bodies[m].clump = None;
        }
        Ok(members)
    }

    /// `O.bodies.releaseFromClump(id, clumpId)`: member `id` leaves the clump, whose mass
    /// properties are those of the remaining members (a clump left empty is erased).
    pub fn release_from_clump(&mut self, id: usize, clump: usize, discretization: usize) -> Result<(), SimError> {
        let members = self.clump_members(clump)?;
        if !members.contains(&id) {
            return Err(SimError::Invalid(format!("body #{id} is not a member of clump #{clump}")));
        }
        self.dissolve(clump)?;
        let rest: Vec<usize> = members.into_iter().filter(|&m| m != id).collect();
        if rest.is_empty() {
            self.clumps.retain(|&c| c as usize != clump);
            if let Some(c) = self.bodies[clump].shape.as_clump_mut() {
                c.members.clear(); // (erasing a clump erases its members: it has none left)
            }
            return self.erase_body(BodyId(clump));
        }
        self.clump_into(&rest, discretization, Some(clump)).map(|_| ())
    }

    /// `O.bodies.addToClump(ids, clumpId)`: the bodies `ids` (standalone bodies, or clumps, whose
    /// members are taken over and which are erased) join clump `clump`, whose mass properties are
    /// recomputed.
    pub fn add_to_clump(&mut self, ids: &[usize], clump: usize, discretization: usize) -> Result<(), SimError> {
        let mut members = self.clump_members(clump)?;
        let mut others = vec![];
        // everything is checked before the clump is touched
        for (k, &id) in ids.iter().enumerate() {
            if ids[..k].contains(&id) {
                return Err(SimError::Invalid(format!("body #{id} is listed twice")));
            }
            if id == clump || members.contains(&id) {
                return Err(SimError::Invalid(format!("body #{id} is already in clump #{clump}")));
            }
            let Some(b) = self.bodies.get(id).filter(|b| !b.erased) else {
                return Err(SimError::range("id", id, "must be the id of a body in the scene"));
            };
            if let Some(c) = b.shape.as_clump() {
                others.push((id, c.members.iter().map(|&m| m as usize).collect::<Vec<_>>()));
            } else if let Some(c) = b.clump {
                return Err(SimError::Invalid(format!("body #{id} is a member of clump #{c}: add the clump instead")));
            } else {
                self.check_member(id)?;
            }
        }
        for m in members.iter().chain(others.iter().flat_map(|o| o.1.iter())) {
            if !(self.bodies[*m].state.mass > 0.0) {
                return Err(SimError::Invalid(format!("member #{m} has no mass: the clump cannot be recomputed")));
            }
        }
        self.dissolve(clump)?;
        for &id in ids {
            match others.iter().find(|o| o.0 == id) {
                Some((c, ms)) => {
                    let c = *c;
                    self.dissolve(c)?;
                    members.extend(ms);
                    self.clumps.retain(|&x| x as usize != c);
                    let b = &mut self.bodies[c];
                    b.erased = true;
                    b.dynamic = false;
                }
                None => members.push(id),
            }
        }
        self.clump_into(&members, discretization, Some(clump)).map(|_| ())
    }

    /// `O.bodies.updateClumpProperties(excludeList, discretization)`: recompute the mass
    /// properties of every clump (but those listed) from its members' current shapes and
    /// masses (e.g. after the members were grown or their density changed).
    pub fn update_clump_properties(&mut self, exclude: &[usize], discretization: usize) -> Result<(), SimError> {
        // checked before any clump is touched
        for &c in &self.clumps {
            if exclude.contains(&(c as usize)) {
                continue;
            }
            for m in self.clump_members(c as usize)? {
                if !(self.bodies[m].state.mass > 0.0) {
                    return Err(SimError::Invalid(format!("member #{m} of clump #{c} has no mass")));
                }
            }
        }
        for c in self.clumps.clone() {
            let c = c as usize;
            if exclude.contains(&c) {
                continue;
            }
            let members = self.dissolve(c)?;
            self.clump_into(&members, discretization, Some(c))?;
        }
        Ok(())
    }
}

/// The members' forces and torques (about the clump's centre) summed per clump in member order,
/// added to each clump's own entry (which holds the forces applied to the clump itself); returns
/// the sums, for [`release_forces`] to take back after the integration.
pub fn gather_forces<D: Space>(bodies: &[Body<D>], clumps: &[u32], fb: &mut [(D::V, D::A)]) -> Vec<(D::V, D::A)> {
    let mut out = Vec::with_capacity(clumps.len());
    for &c in clumps {
        let cb = &bodies[c as usize];
        let (mut f, mut t) = (D::V::zero(), D::A::zero());
        if let Some(cl) = cb.shape.as_clump() {
            for &m in &cl.members {
                let (fm, tm) = fb[m as usize];
                f += fm;
                t += tm + D::cross(&(bodies[m as usize].state.pos - cb.state.pos), &fm);
            }
        }
        fb[c as usize].0 += f;
        fb[c as usize].1 += t;
        out.push((f, t));
    }
    out
}

/// Take the members' sums of [`gather_forces`] out of the clumps' entries again: outside the
/// integrator a clump's entry holds only the forces applied to the clump itself (what
/// `O.forces.f(clumpId)` and the unbalanced force read, adding the members').
pub fn release_forces<D: Space>(clumps: &[u32], gathered: &[(D::V, D::A)], fb: &mut [(D::V, D::A)]) {
    for (&c, (f, t)) in clumps.iter().zip(gathered) {
        fb[c as usize].0 -= *f;
        fb[c as usize].1 -= *t;
    }
}

/// Place the members of every clump at their poses in its frame, with the rigid-body velocity.
pub fn update_members<D: Space>(bodies: &mut [Body<D>], clumps: &[u32]) {
    // (no allocation in the step: each member's pose is read from its clump by index)
    for &c in clumps {
        let c = c as usize;
        let n = bodies[c].shape.as_clump().map_or(0, |cl| cl.members.len());
        let st = bodies[c].state.clone();
        let q = D::rot_to_quat(&st.ori);
        for k in 0..n {
            let Some(cl) = bodies[c].shape.as_clump() else { break };
            let (m, rp, ro) = (cl.members[k] as usize, cl.rel_pos[k], cl.rel_ori[k]);
            let ms = &mut bodies[m].state;
            let r = D::rotate(&st.ori, &rp);
            ms.pos = st.pos + r;
            ms.ori = D::quat_to_rot(&(q * D::rot_to_quat(&ro)));
            ms.vel = st.vel + D::ang_cross(&st.ang_vel, &r);
            ms.ang_vel = st.ang_vel;
        }
    }
}

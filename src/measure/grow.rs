//! Growing particles in place (YADE's `utils.growParticles`, `growParticle`): the shape is scaled
//! by a multiplier `k` about the body's mass centre and, optionally, the mass and inertia follow
//! from the exact properties of the scaled shape.
//!
//! - Shapes ([`Shape3::scaled`], [`Shape2::scaled`]): spheres and disks (radius × k),
//!   superellipsoids and poly-superellipsoids (every half-length × k), GJK particles (the given
//!   shape and the margin × k), capsules (radius and half-length × k). Walls and facets cannot be
//!   scaled (an error names the kind).
//! - Placement: the mass centre (`State::pos`) stays where it is and the shape's frame keeps its
//!   orientation in the world (the principal frame of the scaled shape is that of the original one
//!   up to round-off; `State::ori` follows it).
//! - Mass (`update_mass`): the body's own density `ρ = m / V` (so a mass set by hand scales with
//!   the body) times the scaled shape's exact volume, and the inertia `ρ` times its exact principal
//!   moments (a sphere's `2/5 m r²`, a disk's `1/2 m r²`): `k³` and `k⁵` in 3D (`k²`, `k⁴` in
//!   2D). An inertia scaled by hand (`inertiaScale`) is not kept. Without `update_mass` the mass
//!   and inertia stay as they were.
//! - Contacts: the existing contacts keep the stiffness and radii they were made with (as the
//!   linear law's physics is computed once per contact); their geometry (depth, point) follows the
//!   new shapes at the next step. The collider is told the bodies changed.

use super::ParticleVolume;
use crate::body::{Body, State};
use crate::error::{check_positive, SimError};
use crate::math::{Dim, Linear, Real, Vec3, D2, D3};
use crate::scene::Scene;
use crate::shape::{Shape2, Shape3, ShapeGeometry};
use crate::space::Space;

/// The shapes of a dimension that particles can be grown with.
pub trait Growable<D: Dim>: Sized + ParticleVolume {
    /// The shape scaled by `k` about the origin of its frame (errors: `multiplier`, or a shape
    /// that cannot be scaled).
    fn scaled_by(&self, k: Real) -> Result<Self, SimError>;
    /// Update the state of a body whose shape `self` becomes `grown` (`self` scaled by `k`):
    /// placement, and mass and inertia when `update_mass` (module docs).
    fn regrow_state(&self, grown: &Self, k: Real, st: &mut State<D>, update_mass: bool);
}

impl Growable<D3> for Shape3 {
    fn scaled_by(&self, k: Real) -> Result<Self, SimError> {
        self.scaled(k)
    }
    fn regrow_state(&self, grown: &Self, k: Real, st: &mut State<D3>, update_mass: bool) {
        match (self.mass_properties(), grown.mass_properties()) {
            (Some(a), Some(b)) => {
                // The shape frame keeps its world orientation; its origin moves so that the mass
                // centre stays (it is at `pos − R c` before and `pos − R k c` after the scaling).
                let shape_ori = st.ori * a.rotation.inverse();
                st.pos += shape_ori * (b.centre - a.centre * k);
                st.ori = shape_ori * b.rotation;
                if update_mass {
                    let rho = st.mass / a.volume;
                    st.mass = rho * b.volume;
                    st.inertia = b.principal_moments * rho;
                }
            }
            _ => {
                if let (true, Shape3::Sphere(s)) = (update_mass, grown) {
                    let rho = st.mass / self.particle_volume();
                    st.mass = rho * s.volume();
                    st.inertia = Vec3::repeat(s.sphere_inertia(st.mass));
                }
            }
        }
    }
}

impl Growable<D2> for Shape2 {
    fn scaled_by(&self, k: Real) -> Result<Self, SimError> {
        self.scaled(k)
    }
    fn regrow_state(&self, grown: &Self, _k: Real, st: &mut State<D2>, update_mass: bool) {
        match (self, grown) {
            // The body frame is the shape frame placed at the mass centre: the mass centre stays
            // and the frame's origin follows (`pos − R c`).
            (Shape2::Superellipse(a), Shape2::Superellipse(b)) if update_mass => {
                let rho = st.mass / a.area();
                st.mass = rho * b.area();
                st.inertia = rho * b.polar_moment();
            }
            (_, Shape2::Disk(s)) if update_mass => {
                let rho = st.mass / self.particle_volume();
                st.mass = rho * s.area();
                st.inertia = s.disk_inertia(st.mass);
            }
            _ => {}
        }
    }
}

/// The body `b` grown by `k` (not yet in the scene), or the error (a dynamic body must keep a
/// finite mass and inertia > 0).
fn grown_body<D: Space>(b: &Body<D>, k: Real, update_mass: bool) -> Result<Body<D>, SimError>
where
    D::Shape: Growable<D>,
{
    let shape = b.shape.scaled_by(k)?;
    let mut g = b.clone();
    b.shape.regrow_state(&shape, k, &mut g.state, update_mass);
    g.shape = shape;
    let st = &g.state;
    let inertia_ok = (0..<D::A as Linear>::LEN).all(|i| st.inertia.get(i).is_finite() && st.inertia.get(i) > 0.0);
    if b.dynamic && !(st.mass.is_finite() && st.mass > 0.0 && inertia_ok && st.pos.is_finite()) {
        return Err(SimError::range(
            "multiplier",
            k,
            &format!("body #{} would get a mass or inertia that is zero or not finite", b.id),
        ));
    }
    Ok(g)
}

/// Grow body `id` by `multiplier` (module docs; YADE's `growParticle`). Errors name `multiplier`
/// (not finite and > 0, or a mass that under- or overflows), `id` (not a body, erased), or the
/// shape when it cannot be scaled (walls, facets).
pub fn grow_body<D: Space>(scene: &mut Scene<D>, id: usize, multiplier: Real, update_mass: bool) -> Result<(), SimError>
where
    D::Shape: Growable<D>,
{
    check_positive("multiplier", multiplier)?;
    let n = scene.bodies.len();
    let b = scene.bodies.get(id).ok_or_else(|| {
        SimError::range("id", id, &format!("must be the id of a body of the scene (0..{})", n as i64 - 1))
    })?;
    if b.erased {
        return Err(SimError::range("id", id, &format!("body #{id} was erased")));
    }
    let kind = b.shape.kind();
    let g = grown_body(b, multiplier, update_mass).map_err(|e| match e {
        SimError::Invalid(m) => SimError::Invalid(format!("body #{id} ({}): {m}", kind.name())),
        e => e,
    })?;
    scene.bodies[id] = g;
    scene.bodies_changed();
    Ok(())
}

/// Grow every particle (not a wall or facet, not erased; only the dynamic ones with
/// `dynamic_only`) by `multiplier` (module docs; YADE's `growParticles`). All or nothing: on an
/// error no body has changed. Returns the number of bodies grown. Errors name `multiplier`.
pub fn grow_particles<D: Space>(
    scene: &mut Scene<D>,
    multiplier: Real,
    update_mass: bool,
    dynamic_only: bool,
) -> Result<usize, SimError>
where
    D::Shape: Growable<D>,
{
    check_positive("multiplier", multiplier)?;
    let grown: Vec<Body<D>> = scene
        .bodies
        .iter()
        .filter(|b| super::is_particle(b) && (b.dynamic || !dynamic_only))
        .map(|b| grown_body(b, multiplier, update_mass))
        .collect::<Result<_, _>>()?;
    let count = grown.len();
    for g in grown {
        let id = g.id;
        scene.bodies[id] = g;
    }
    if count > 0 {
        scene.bodies_changed();
    }
    Ok(count)
}

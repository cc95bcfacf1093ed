//! One row of numbers per real contact, for post-processing (`O.interactions.toArrays()`).

use crate::math::Real;
use crate::scene::Scene;
use crate::space::Space;

/// A real contact's numbers, in the quantities `O.interactions[id1, id2]` shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRow<D: Space> {
    /// First body (the wall or facet of a boundary contact).
    pub id1: u32,
    /// Second body.
    pub id2: u32,
    /// Contact point (`i.geom.contactPoint`).
    pub point: D::V,
    /// Unit normal from body 1 to body 2 (`i.geom.normal`).
    pub normal: D::V,
    /// Penetration depth, > 0 when overlapping (`i.geom.penetrationDepth`).
    pub depth: Real,
    /// Elastic normal force on body 2, `kn · depth · n` (`i.phys.normalForce`).
    pub normal_force: D::V,
    /// Elastic (Coulomb-capped) shear force on body 2 (`i.phys.shearForce`).
    pub shear_force: D::V,
    /// Total force on body 2, viscous parts included (what the bodies get and the stresses use).
    pub force: D::V,
    /// Branch vector from body 1's mass centre (position) to body 2's: `x2 − x1` (for a wall, its
    /// position is a point of its plane).
    pub branch: D::V,
}

/// The rows of the real contacts in the order in which `O.interactions` iterates them (the
/// interaction list's).
pub fn contact_rows<D: Space>(scene: &Scene<D>) -> Vec<ContactRow<D>> {
    scene
        .interactions
        .list
        .iter()
        .filter_map(|i| {
            let c = i.contact.as_deref()?;
            let (g, p) = (&c.geom, &c.phys);
            Some(ContactRow {
                id1: i.id1,
                id2: i.id2,
                point: g.contact_point,
                normal: g.normal,
                depth: g.depth,
                normal_force: g.normal * (p.kn * g.depth),
                shear_force: p.shear_force,
                force: c.force_on_2(),
                branch: scene.bodies[i.id2 as usize].state.pos + scene.image_shift(i)
                    - scene.bodies[i.id1 as usize].state.pos,
            })
        })
        .collect()
}

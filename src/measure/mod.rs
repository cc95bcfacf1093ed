//! Measurements of a granular assembly (SudoDEM's and YADE's `utils`): stresses, fabric,
//! coordination, porosity and void ratio, resultant forces and momenta, the particle size
//! distribution, and the growth of particles. Tensors are 3×3 (`[[Real; 3]; 3]`, row `i`,
//! column `j`); in 2D the upper-left 2×2 block is filled.
//!
//! "Particles" are the bodies that are not boundaries (walls, facets) and not erased;
//! "contacts" are the real interactions. Every contact applies `f` (its
//! [`crate::interaction::Contact::force_on_2`]: elastic and viscous, normal and shear) to body 2
//! and `−f` to body 1; the normal `n` points from body 1 to body 2.
//!
//! **Sign convention** (SudoDEM's and YADE's): the stresses are `σ = −(1/V) Σ f ⊗ l` so that
//! **compression is negative**; the branch vector `l` of a contact goes from body 1's mass
//! centre to body 2's, from the contact point when body 1 is a boundary.
//!
//! - [`stress`]: the Love–Weber stress, its normal and shear parts, per-body stresses;
//! - [`fabric`]: fabric tensors and coordination numbers;
//! - [`resultants`]: forces and torques summed over bodies or across a plane, momenta;
//! - [`mod@psd`]: the particle size distribution;
//! - [`grow`]: scaling particles in place (mass and inertia updated);
//! - [`contacts`]: one row of numbers per contact, for post-processing;
//! - here: particle volumes, the particles' box, porosity and void ratio.

pub mod contacts;
pub mod fabric;
pub mod grow;
pub mod psd;
pub mod resultants;
pub mod stress;

pub use contacts::{contact_rows, ContactRow};
pub use fabric::{coordination_number, coordination_number_of, fabric_tensors};
pub use grow::{grow_body, grow_particles};
pub use psd::{psd, Psd};
pub use resultants::{angular_momentum, forces_on_plane, momentum, sum_forces, sum_torques};
pub use stress::{body_stress_tensors, love_weber_stress, normal_shear_stress, NormalShearStress};

use crate::body::Body;
use crate::math::{Linear, Real};
use crate::scene::Scene;
pub use crate::shape::ParticleVolume;
use crate::shape::ShapeGeometry;
use crate::space::Space;

/// A 3×3 tensor (row, column).
pub type Tensor = [[Real; 3]; 3];

/// A particle: not a boundary (wall, facet), not erased.
pub(crate) fn is_particle<D: Space>(b: &Body<D>) -> bool {
    !b.erased && !b.shape.kind().is_boundary() && b.shape.kind() != crate::shape::ShapeKind::Clump
}

/// `t += s · a ⊗ b` on the `D::N × D::N` block (`t_ij += s a_i b_j`).
pub(crate) fn add_outer<D: Space>(t: &mut Tensor, a: &D::V, b: &D::V, s: Real) {
    for (i, row) in t.iter_mut().enumerate().take(D::N) {
        for (j, x) in row.iter_mut().enumerate().take(D::N) {
            *x += s * a.get(i) * b.get(j);
        }
    }
}

/// Sum of the particles' volumes (areas in 2D).
pub fn particles_volume<D: Space>(scene: &Scene<D>) -> Real
where
    D::Shape: ParticleVolume,
{
    scene.bodies.iter().filter(|b| is_particle(b)).map(|b| b.shape.particle_volume()).sum()
}

/// The axis-aligned box `(min, max)` enclosing every particle's shape (exact boxes of the shapes,
/// 3 components with zeros beyond `D::N`); `None` without particles.
pub fn particles_box<D: Space>(scene: &Scene<D>) -> Option<([Real; 3], [Real; 3])> {
    let mut lo: [Real; 3] = [0.0; 3];
    let mut hi: [Real; 3] = [0.0; 3];
    let mut any = false;
    for b in scene.bodies.iter().filter(|b| is_particle(b)) {
        let bb = b.shape.aabb(&b.state.pos, &b.state.ori);
        for i in 0..D::N {
            let (a, z) = (bb.min.get(i), bb.max.get(i));
            lo[i] = if any { lo[i].min(a) } else { a };
            hi[i] = if any { hi[i].max(z) } else { z };
        }
        any = true;
    }
    any.then_some((lo, hi))
}

/// Volume (area in 2D) of [`particles_box`] (`None` without particles): the default volume of
/// [`love_weber_stress`] and [`porosity`].
pub fn particles_box_volume<D: Space>(scene: &Scene<D>) -> Option<Real> {
    particles_box(scene).map(|(lo, hi)| (0..D::N).map(|i| hi[i] - lo[i]).product())
}

/// `volume` when it is given and > 0, else the periodic cell's volume (area in 2D) in a periodic
/// scene, else [`particles_box_volume`].
pub(crate) fn volume_or_box<D: Space>(scene: &Scene<D>, volume: Option<Real>) -> Option<Real> {
    match volume {
        Some(v) if v > 0.0 => Some(v),
        _ if scene.periodic => Some(scene.cell.volume()),
        _ => particles_box_volume(scene),
    }
}

/// Porosity `n = 1 − V_particles / V` of the volume `V` (`None` or ≤ 0: [`particles_box_volume`];
/// `V_particles` the exact volumes, [`ParticleVolume`]). `None` without a volume.
pub fn porosity<D: Space>(scene: &Scene<D>, volume: Option<Real>) -> Option<Real>
where
    D::Shape: ParticleVolume,
{
    let v = volume_or_box(scene, volume)?;
    Some(1.0 - particles_volume(scene) / v)
}

/// Void ratio `e = (V − V_particles) / V_particles = n / (1 − n)` of the volume `V`, with the
/// conventions of [`porosity`] (2D: areas). `None` without a volume or without particles
/// (`V_particles = 0`).
pub fn void_ratio<D: Space>(scene: &Scene<D>, volume: Option<Real>) -> Option<Real>
where
    D::Shape: ParticleVolume,
{
    let v = volume_or_box(scene, volume)?;
    let vp = particles_volume(scene);
    (vp > 0.0).then(|| (v - vp) / vp)
}

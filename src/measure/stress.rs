//! Stresses from the contact forces: the Love–Weber stress of Eq. (38) (SudoDEM's
//! `utils.getStress`), its normal and shear parts (YADE's `normalShearStressTensors`) and the
//! stress of each body (YADE's `bodyStressTensors`). Compression is negative in all three
//! (module docs of [`crate::measure`]).

use super::{add_outer, is_particle, volume_or_box, ParticleVolume, Tensor};
use crate::body::Body;
use crate::interaction::{Contact, Interaction};
use crate::math::{Linear, Real};
use crate::scene::Scene;
use crate::shape::ShapeGeometry;
use crate::space::Space;

/// The real contacts with their force on body 2 and branch vector `l` (body 1's mass centre, or
/// the contact point when body 1 is a boundary, to body 2's mass centre — its periodic image's in
/// a periodic scene).
pub(crate) fn contacts_with_branch<'a, D: Space>(
    scene: &'a Scene<D>,
) -> impl Iterator<Item = (&'a Interaction<D>, &'a Contact<D>, D::V)> + 'a {
    scene.interactions.list.iter().filter_map(move |i| {
        let c = i.contact.as_deref()?;
        let (b1, b2) = (&scene.bodies[i.id1 as usize], &scene.bodies[i.id2 as usize]);
        // (a clump member's end of the branch is its clump's centre: the stress the rigid clump
        // carries inside counts)
        let centre = |b: &Body<D>| b.clump.map_or(b.state.pos, |k| scene.bodies[k as usize].state.pos);
        let from = if b1.shape.kind().is_boundary() { c.geom.contact_point } else { centre(b1) };
        Some((i, c, centre(b2) + scene.image_shift(i) - from))
    })
}

/// The Love–Weber stress of Eq. (38), `σ_ij = −(1/V) Σ_c f_i l_j`, with `f` the force on body 2
/// of contact `c` and `l` the branch vector from body 1's mass centre to body 2's — from the
/// contact point for a boundary (wall, facet) — so that **compression is negative** (SudoDEM's and
/// YADE's convention for `getStress`). `volume`: `None` (or ≤ 0) takes
/// [`super::particles_box_volume`]. `None` when there is no volume.
pub fn love_weber_stress<D: Space>(scene: &Scene<D>, volume: Option<Real>) -> Option<Tensor> {
    let v = volume_or_box(scene, volume)?;
    let mut s = [[0.0; 3]; 3];
    for (_, c, l) in contacts_with_branch(scene) {
        add_outer::<D>(&mut s, &c.force_on_2(), &l, -1.0 / v);
    }
    Some(s)
}

/// The Love–Weber stress split by the direction of the contact forces (YADE's
/// `normalShearStressTensors`, Thornton 2000, Eq. 3): [`normal_shear_stress`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalShearStress {
    /// `σ_N = −(1/V) Σ_c (f·n) n ⊗ l`: the part of the normal components of the forces.
    pub normal: Tensor,
    /// The part of `σ_N` of the contacts whose normal force `f·n` is above the threshold.
    pub normal_strong: Tensor,
    /// The part of `σ_N` of the contacts whose normal force `f·n` is at most the threshold.
    pub normal_weak: Tensor,
    /// `σ_T = −(1/V) Σ_c (f − (f·n) n) ⊗ l`: the part of the shear (tangential) components.
    pub shear: Tensor,
    /// The threshold of the strong/weak split (the mean normal force by default).
    pub threshold: Real,
}

/// The normal and shear parts of the Love–Weber stress, over the same contacts, branch vectors
/// and `volume` as [`love_weber_stress`] (compression negative): with `f` the force on body 2 and
/// `n` the contact normal, `σ_N = −(1/V) Σ (f·n) n ⊗ l` and `σ_T = −(1/V) Σ (f − (f·n) n) ⊗ l`,
/// so that `σ_N + σ_T` is the Love–Weber stress exactly (YADE writes the branch as `|l| n`, the
/// same for spheres, whose branch vectors lie along the normal; here the true branch is kept for
/// every shape). `σ_N` is further split between the contacts whose normal force `f·n` is above
/// (strong network) or at most (weak network) `threshold` (`None` or NaN: the mean `f·n` of the
/// contacts). `None` when there is no volume.
pub fn normal_shear_stress<D: Space>(
    scene: &Scene<D>,
    volume: Option<Real>,
    threshold: Option<Real>,
) -> Option<NormalShearStress> {
    let v = volume_or_box(scene, volume)?;
    let rows: Vec<_> = contacts_with_branch(scene)
        .map(|(_, c, l)| {
            let f = c.force_on_2();
            let n = c.geom.normal;
            let fnorm = f.dot(&n);
            (fnorm, n * fnorm, f - n * fnorm, l)
        })
        .collect();
    let mean = if rows.is_empty() { 0.0 } else { rows.iter().map(|r| r.0).sum::<Real>() / rows.len() as Real };
    let t = threshold.filter(|t| !t.is_nan()).unwrap_or(mean);
    let z = [[0.0; 3]; 3];
    let mut out = NormalShearStress { normal: z, normal_strong: z, normal_weak: z, shear: z, threshold: t };
    for (fnorm, f_n, f_t, l) in &rows {
        add_outer::<D>(&mut out.normal, f_n, l, -1.0 / v);
        let part = if *fnorm > t { &mut out.normal_strong } else { &mut out.normal_weak };
        add_outer::<D>(part, f_n, l, -1.0 / v);
        add_outer::<D>(&mut out.shear, f_t, l, -1.0 / v);
    }
    Some(out)
}

/// The stress of each body (YADE's `bodyStressTensors`), indexed by body id:
/// `σ^b_ij = (1/V_b) Σ_c f^b_i l^b_j` over the contacts `c` of body `b`, `f^b` the force the
/// contact applies to `b` (`f` or `−f`), `l^b` the vector from `b`'s mass centre to the contact
/// point, `V_b` the body's exact volume ([`ParticleVolume`]; area in 2D). With repulsive forces
/// `f^b` and `l^b` point opposite ways: **compression is negative**, as in
/// [`love_weber_stress`], and with the same index order (force first; YADE writes `l ⊗ f`, the
/// transpose, equal at moment equilibrium), so that `Σ_b V_b σ^b = V σ` over the particles
/// holds exactly, wall and facet contacts included. Boundaries and erased bodies get zeros.
pub fn body_stress_tensors<D: Space>(scene: &Scene<D>) -> Vec<Tensor>
where
    D::Shape: ParticleVolume,
{
    let mut s = vec![[[0.0; 3]; 3]; scene.bodies.len()];
    for i in &scene.interactions.list {
        let Some(c) = i.contact.as_deref() else { continue };
        let f = c.force_on_2();
        let cp = c.geom.contact_point;
        // Body 2 is seen through its periodic image (at pos₂ + H·s) in a periodic scene.
        for (id, fb, shift) in [(i.id1 as usize, -f, D::V::zero()), (i.id2 as usize, f, scene.image_shift(i))] {
            let b = &scene.bodies[id];
            if is_particle(b) {
                add_outer::<D>(&mut s[id], &fb, &(cp - b.state.pos - shift), 1.0);
            }
        }
    }
    for (b, t) in scene.bodies.iter().zip(s.iter_mut()) {
        let v = if is_particle(b) { b.shape.particle_volume() } else { 0.0 };
        for x in t.iter_mut().flatten() {
            *x = if v > 0.0 { *x / v } else { 0.0 };
        }
    }
    s
}

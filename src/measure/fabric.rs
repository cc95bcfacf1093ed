//! Fabric tensors of the contact normals (SudoDEM's `utils.fabricTensor`) and coordination
//! numbers (`utils.avgNumInteractions`).

use super::is_particle;
use super::Tensor;
use crate::body::Body;
use crate::math::{Linear, Real};
use crate::scene::Scene;
use crate::shape::ShapeGeometry;
use crate::space::Space;

/// Fabric tensors of the particle–particle contact normals: `F = (1/N_c) Σ n⊗n` (trace 1), and
/// its parts over the contacts whose normal force is above (strong) and at most (weak)
/// `threshold` (default: the mean normal force), each normalised by the same `N_c` so that they
/// add up to `F` (SudoDEM's `fabricTensor(splitTensor=True)`). `None` without contacts.
pub fn fabric_tensors<D: Space>(scene: &Scene<D>, threshold: Option<Real>) -> Option<(Tensor, Tensor, Tensor)> {
    let contacts: Vec<(D::V, Real)> = scene
        .interactions
        .list
        .iter()
        .filter_map(|i| {
            let c = i.contact.as_ref()?;
            let (b1, b2) = (&scene.bodies[i.id1 as usize], &scene.bodies[i.id2 as usize]);
            (is_particle(b1) && is_particle(b2)).then(|| (c.geom.normal, c.force_on_2().dot(&c.geom.normal)))
        })
        .collect();
    if contacts.is_empty() {
        return None;
    }
    let nc = contacts.len() as Real;
    let t = threshold.filter(|t| t.is_finite()).unwrap_or_else(|| contacts.iter().map(|c| c.1).sum::<Real>() / nc);
    let (mut all, mut strong, mut weak) = ([[0.0; 3]; 3], [[0.0; 3]; 3], [[0.0; 3]; 3]);
    for (n, fnorm) in &contacts {
        let part = if *fnorm > t { &mut strong } else { &mut weak };
        for a in 0..D::N {
            for b in 0..D::N {
                let x = n.get(a) * n.get(b) / nc;
                all[a][b] += x;
                part[a][b] += x;
            }
        }
    }
    Some((all, strong, weak))
}

/// Coordination number of the particles: `Z = 2 C / N` (C particle–particle contacts, N
/// particles); with `skip_free`, the mechanical coordination number
/// `Z_m = (2C − N₁)/(N − N₀ − N₁)` of Thornton (2000), N₀ and N₁ the particles with no and one
/// contact (rattlers do not carry the packing). `cutoff ∈ [0, 0.5)` keeps only the particles whose
/// centre lies inside the particles' box shrunk by `cutoff` of its size on every side (away from
/// the boundaries), counting the contacts among them. `None` without particles.
pub fn coordination_number<D: Space>(scene: &Scene<D>, cutoff: Real, skip_free: bool) -> Option<Real> {
    coordination_number_of(scene, cutoff, skip_free, false)
}

/// [`coordination_number`]; with `consider_clumps` a clump counts as one particle (at its mass
/// centre) and the contacts between the members of two clumps (or of a clump and a particle)
/// count once.
pub fn coordination_number_of<D: Space>(
    scene: &Scene<D>,
    cutoff: Real,
    skip_free: bool,
    consider_clumps: bool,
) -> Option<Real> {
    // the unit a particle counts for: itself, or its clump
    let unit = |b: &Body<D>| -> usize {
        match b.clump {
            Some(c) if consider_clumps => c as usize,
            _ => b.id,
        }
    };
    let is_unit = |b: &Body<D>| {
        if consider_clumps && b.shape.kind() == crate::shape::ShapeKind::Clump {
            !b.erased
        } else {
            is_particle(b) && !(consider_clumps && b.clump.is_some())
        }
    };
    let mut lo = [Real::INFINITY; 3];
    let mut hi = [Real::NEG_INFINITY; 3];
    for b in scene.bodies.iter().filter(|b| is_unit(b)) {
        for i in 0..D::N {
            lo[i] = lo[i].min(b.state.pos.get(i));
            hi[i] = hi[i].max(b.state.pos.get(i));
        }
    }
    let inside = |b: &Body<D>| {
        is_unit(b)
            && (0..D::N).all(|i| {
                let m = cutoff * (hi[i] - lo[i]);
                b.state.pos.get(i) >= lo[i] + m && b.state.pos.get(i) <= hi[i] - m
            })
    };
    let mut count = vec![0usize; scene.bodies.len()];
    let mut c = 0usize;
    let mut seen: rustc_hash::FxHashSet<(usize, usize)> = Default::default();
    for i in scene.interactions.list.iter().filter(|i| i.is_real()) {
        let (u1, u2) = (unit(&scene.bodies[i.id1 as usize]), unit(&scene.bodies[i.id2 as usize]));
        if u1 == u2 || !is_particle(&scene.bodies[i.id1 as usize]) || !is_particle(&scene.bodies[i.id2 as usize]) {
            continue;
        }
        if inside(&scene.bodies[u1]) && inside(&scene.bodies[u2]) && seen.insert((u1.min(u2), u1.max(u2))) {
            c += 1;
            count[u1] += 1;
            count[u2] += 1;
        }
    }
    let ids: Vec<usize> = scene.bodies.iter().filter(|b| inside(b)).map(|b| b.id).collect();
    if ids.is_empty() {
        return None;
    }
    let n = ids.len() as Real;
    if !skip_free {
        return Some(2.0 * c as Real / n);
    }
    let n0 = ids.iter().filter(|&&i| count[i] == 0).count() as Real;
    let n1 = ids.iter().filter(|&&i| count[i] == 1).count() as Real;
    let d = n - n0 - n1;
    Some(if d > 0.0 { (2.0 * c as Real - n1) / d } else { 0.0 })
}

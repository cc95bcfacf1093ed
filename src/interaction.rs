//! Interactions (potential and real contacts) and their container.

use crate::math::{Linear, Real};
use crate::space::Space;
use rustc_hash::FxHashMap;
use serde::{Deserialize, Serialize};

/// Contact geometry of a touching pair (SudoDEM's `ScGeom` and its non-spherical cousins).
/// The normal points from body 1 to body 2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ContactGeom<D: Space> {
    /// Unit normal, from body 1 to body 2.
    pub normal: D::V,
    /// Penetration depth (> 0 when overlapping).
    pub depth: Real,
    /// Contact point (midway between the two surface points).
    pub contact_point: D::V,
    /// Tangential relative displacement of this step (body 2 relative to body 1).
    pub shear_inc: D::V,
    /// The normal is at a kink minimum of the overlap (iterative narrow phase; warm-start hint).
    #[serde(default)]
    pub kink: bool,
}

impl<D: Space> ContactGeom<D> {
    /// Deepest point of body 1 inside body 2 (on body 1's surface): c + n·d/2.
    pub fn point1(&self) -> D::V {
        self.contact_point + self.normal * (0.5 * self.depth)
    }
    /// Deepest point of body 2 inside body 1 (on body 2's surface): c − n·d/2.
    pub fn point2(&self) -> D::V {
        self.contact_point - self.normal * (0.5 * self.depth)
    }
}

/// Per-step kinematics of a contact that the law needs but that is not kept.
#[derive(Clone, Copy, Debug)]
pub struct ContactKinematics<D: Space> {
    /// Relative velocity of body 2 w.r.t. body 1 at the contact point.
    pub rel_vel: D::V,
    /// Normal of the previous step (equal to the normal for a new contact).
    pub prev_normal: D::V,
    /// Twist angle of this step about the normal (mean spin × dt).
    pub twist_angle: Real,
    /// Relative rotation increment of body 2 w.r.t. body 1 in this step.
    pub rel_rot: D::A,
}

/// Rolling/twisting resistance parameters of a contact (Eq. 5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RollingParams {
    /// Rolling stiffness kr = 0.25 β² kn r1 r2.
    pub kr: Real,
    /// Twisting stiffness ktw = 0.5 β² kt r1 r2.
    pub ktw: Real,
    /// Rolling cap |Mr| ≤ roll_cap · fn (= 0.25 ξ β r); `None`: uncapped.
    pub roll_cap: Option<Real>,
    /// Twisting cap |Mt| ≤ twist_cap · fn (= 0.65 β μ r).
    pub twist_cap: Real,
}

/// Rolling resistance of a contact: parameters and the current moments on body 2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct RollingState<D: Space> {
    /// Parameters.
    pub params: RollingParams,
    /// Rolling moment on body 2.
    pub moment_bending: D::A,
    /// Twisting moment on body 2.
    pub moment_twist: D::A,
}

/// Contact physics: parameters fixed when the contact forms, and the forces of the law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ContactPhys<D: Space> {
    /// Normal stiffness kn.
    pub kn: Real,
    /// Tangential stiffness ks.
    pub ks: Real,
    /// tan φ of the Coulomb cap.
    pub tan_phi: Real,
    /// Normal viscous damping ratio βn (Eq. 2b).
    pub betan: Real,
    /// Tangential viscous damping ratio βs (Eq. 2b).
    pub betas: Real,
    /// Rolling resistance parameters and moments (RolFrictPhys), if any (boxed: most contacts
    /// have none, and the per-step sweep stays lean).
    pub rolling: Option<Box<RollingState<D>>>,
    /// Radii of the two bodies as the contact saw them when it formed (a wall takes the other
    /// body's radius).
    pub radii: [Real; 2],
    /// Elastic (Coulomb-capped) shear force on body 2.
    pub shear_force: D::V,
    /// Normal viscous force on body 2 along the normal (the elastic one is kn·depth).
    pub normal_viscous: Real,
    /// Tangential viscous force on body 2.
    pub shear_viscous: D::V,
    /// Whether the contact slid in the last step.
    pub sliding: bool,
    /// The Hertz–Mindlin part (`MindlinPhys`), for contacts made by a Hertz–Mindlin physics
    /// functor; `kn`, `ks` are then this step's secant normal and tangent shear stiffnesses
    /// (`kn·depth` is the elastic normal force for every law).
    #[serde(default)]
    pub hertz: Option<Box<crate::law::hertz::HertzState<D>>>,
}

impl<D: Space> ContactPhys<D> {
    /// Physics with the given parameters and zero forces.
    pub fn new(
        kn: Real,
        ks: Real,
        tan_phi: Real,
        betan: Real,
        betas: Real,
        rolling: Option<RollingParams>,
        radii: [Real; 2],
    ) -> Self {
        ContactPhys {
            kn,
            ks,
            tan_phi,
            betan,
            betas,
            rolling: rolling.map(|params| {
                Box::new(RollingState { params, moment_bending: D::A::zero(), moment_twist: D::A::zero() })
            }),
            radii,
            shear_force: D::V::zero(),
            normal_viscous: 0.0,
            shear_viscous: D::V::zero(),
            sliding: false,
            hertz: None,
        }
    }
    /// Elastic energy stored in the contact at overlap `depth`: `½ kn δ² + ½ |Fs|²/ks` for the
    /// linear law, `(2/5) Fn δ + ½ |Fs|²/ks` for a Hertzian contact (`Fn = kn δ`).
    pub fn elastic_energy(&self, depth: Real) -> Real {
        let normal = if self.hertz.is_some() { 0.4 } else { 0.5 } * self.kn * depth * depth;
        let shear = if self.ks > 0.0 { 0.5 * self.shear_force.norm2() / self.ks } else { 0.0 };
        normal + shear
    }
}

/// A touching contact: geometry and physics (the force it applied in the last step is
/// [`Contact::force_on_2`]; the torques are in its bodies' sums, `forces.fb`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Contact<D: Space> {
    /// Geometry.
    pub geom: ContactGeom<D>,
    /// Physics.
    pub phys: ContactPhys<D>,
    /// Iteration at which the contact formed.
    pub iter_made_real: i64,
}

/// A pair of bodies whose enlarged boxes overlap; real when it holds a contact. Kept small
/// (24 bytes) because the narrow phase sweeps every potential pair at every step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Interaction<D: Space> {
    /// First body (the wall for wall–particle pairs).
    pub id1: u32,
    /// Second body.
    pub id2: u32,
    /// `cellDist`: in a periodic scene, body 2 is seen through its image at x₂ + H·s
    /// ([`crate::cell::Cell::shift_vector`]); zero otherwise.
    pub cell_dist: crate::cell::CellShift,
    /// While not touching, the direction an iterative narrow phase last proved the pair apart
    /// along ([`crate::contact::encode_direction`]; 0: none): the next query starts from it.
    /// It fills the struct's spare bytes.
    pub sep_hint: u16,
    /// The contact, while touching.
    pub contact: Option<Box<Contact<D>>>,
}

impl<D: Space> Contact<D> {
    /// The total force the contact applies to body 2 (body 1 gets the opposite), as the linear
    /// law applied it at its last step: `n (kn d + normal viscous) + shear + shear viscous`
    /// (Eqs. 2–3).
    pub fn force_on_2(&self) -> D::V {
        let (g, p) = (&self.geom, &self.phys);
        g.normal * (p.kn * g.depth + p.normal_viscous) + p.shear_force + p.shear_viscous
    }
}

impl<D: Space> Interaction<D> {
    /// A potential interaction.
    pub fn new(id1: u32, id2: u32) -> Self {
        Interaction { id1, id2, cell_dist: [0; 3], sep_hint: 0, contact: None }
    }
    /// Touching?
    #[inline]
    pub fn is_real(&self) -> bool {
        self.contact.is_some()
    }
    /// Geometry, while touching.
    pub fn geom(&self) -> Option<&ContactGeom<D>> {
        self.contact.as_ref().map(|c| &c.geom)
    }
    /// Physics, while touching.
    pub fn phys(&self) -> Option<&ContactPhys<D>> {
        self.contact.as_ref().map(|c| &c.phys)
    }
    /// Forget the contact (it stays a potential interaction).
    pub fn reset(&mut self) {
        self.contact = None;
    }
}

/// Key of a pair: the two ids in increasing order.
#[inline]
pub fn pair_key(a: u32, b: u32) -> (u32, u32) {
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

/// The interaction container: a dense vector (deterministic order) and a pair index.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Interactions<D: Space> {
    /// The interactions, in a deterministic order.
    pub list: Vec<Interaction<D>>,
    index: FxHashMap<(u32, u32), u32>,
    /// Insertions and removals since the list was last sorted (kept in checkpoints: it decides
    /// when the list is re-sorted, hence the order of force assembly).
    changes: usize,
    /// Insertions and erasures since the list was made (never reset; not saved).
    #[serde(skip)]
    modifications: u64,
}

impl<D: Space> Default for Interactions<D> {
    fn default() -> Self {
        Interactions { list: vec![], index: FxHashMap::default(), changes: 0, modifications: 0 }
    }
}

impl<D: Space> Interactions<D> {
    /// Number of interactions (potential and real).
    pub fn len(&self) -> usize {
        self.list.len()
    }
    /// No interaction at all?
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
    /// Number of real contacts.
    pub fn count_real(&self) -> usize {
        self.list.iter().filter(|i| i.is_real()).count()
    }
    /// Position of the pair in `list`.
    pub fn find(&self, a: u32, b: u32) -> Option<usize> {
        self.index.get(&pair_key(a, b)).map(|&i| i as usize)
    }
    /// The interaction of a pair.
    pub fn get(&self, a: u32, b: u32) -> Option<&Interaction<D>> {
        self.find(a, b).map(|i| &self.list[i])
    }
    /// Mutable interaction of a pair.
    pub fn get_mut(&mut self, a: u32, b: u32) -> Option<&mut Interaction<D>> {
        self.find(a, b).map(move |i| &mut self.list[i])
    }
    /// Add a potential interaction (id1, id2 in functor order) unless the pair exists.
    pub fn insert(&mut self, id1: u32, id2: u32) -> bool {
        let k = pair_key(id1, id2);
        if self.index.contains_key(&k) {
            return false;
        }
        self.index.insert(k, self.list.len() as u32);
        self.list.push(Interaction::new(id1, id2));
        self.changes += 1;
        self.modifications += 1;
        true
    }
    /// Add a potential interaction seeing body `id2` through the periodic image shift `s`; an
    /// existing interaction of the pair with another shift is replaced (its contact dropped).
    /// Returns whether the list changed.
    pub fn insert_shifted(&mut self, id1: u32, id2: u32, s: crate::cell::CellShift) -> bool {
        if let Some(i) = self.find(id1, id2) {
            let it = &self.list[i];
            let same = if it.id1 == id1 { it.cell_dist == s } else { it.cell_dist == s.map(|x| -x) };
            if same {
                return false;
            }
            self.erase(id1, id2);
        }
        self.insert(id1, id2);
        let k = self.list.len() - 1;
        self.list[k].cell_dist = s;
        true
    }
    /// Express every image shift in a flipped cell basis (`minv` of
    /// [`crate::cell::Cell::apply_flip`]).
    pub fn remap_shifts(&mut self, minv: &crate::cell::CellFlip) -> Result<(), crate::error::SimError> {
        for i in self.list.iter_mut().filter(|i| i.cell_dist != [0; 3]) {
            i.cell_dist = crate::cell::flip_shift(minv, &i.cell_dist).ok_or_else(|| {
                crate::error::SimError::Invalid(format!(
                    "the image shift {:?} of bodies #{} and #{} leaves the range of a shift in the flipped cell",
                    i.cell_dist, i.id1, i.id2
                ))
            })?;
        }
        Ok(())
    }
    /// Remove the interaction of a pair (if any).
    pub fn erase(&mut self, a: u32, b: u32) -> bool {
        let Some(i) = self.index.remove(&pair_key(a, b)) else {
            return false;
        };
        let i = i as usize;
        self.list.swap_remove(i);
        self.changes += 1;
        self.modifications += 1;
        if i < self.list.len() {
            let moved = &self.list[i];
            self.index.insert(pair_key(moved.id1, moved.id2), i as u32);
        }
        true
    }
    /// Remove everything.
    pub fn clear(&mut self) {
        self.list.clear();
        self.index.clear();
    }
    /// Remove every interaction touching body `id`.
    pub fn erase_body(&mut self, id: u32) {
        let pairs: Vec<(u32, u32)> =
            self.list.iter().filter(|i| i.id1 == id || i.id2 == id).map(|i| (i.id1, i.id2)).collect();
        for (a, b) in pairs {
            self.erase(a, b);
        }
    }
    /// Sort the interactions by body ids (neighbouring entries then touch neighbouring bodies
    /// when ids follow space, which keeps the per-step sweep cache-friendly).
    pub fn sort_by_ids(&mut self) {
        self.list.sort_unstable_by_key(|i| pair_key(i.id1, i.id2));
        self.rebuild_index();
        self.changes = 0;
    }
    /// The number of insertions and erasures so far (a collider that remembers the pairs it
    /// made can tell whether anything else changed the list since).
    pub fn modifications(&self) -> u64 {
        self.modifications
    }
    /// Sort again once an eighth of the list has changed since the last sort.
    pub fn maybe_sort(&mut self) {
        if self.changes > self.list.len() / 8 {
            self.sort_by_ids();
        }
    }
    /// Rebuild the pair index after deserialisation.
    pub fn rebuild_index(&mut self) {
        self.index = self.list.iter().enumerate().map(|(k, i)| (pair_key(i.id1, i.id2), k as u32)).collect();
    }
}

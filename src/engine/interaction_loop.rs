//! `InteractionLoop`: narrow phase → physics (once per new contact) → law, in parallel over
//! interactions; then the deterministic force assembly, in parallel over bodies.

use super::StepContext;
use crate::body::Body;
use crate::cell::from3;
use crate::contact::support::Pose;
use crate::contact::{Algorithm, ContactStats, NarrowPhase, NarrowPhaseSettings, PairQuery, StatsSink};
use crate::error::SimError;
use crate::forces::ContactForce;
use crate::interaction::{Contact, ContactGeom, ContactKinematics, Interaction};
use crate::law::{hertz, linear, GeomFunctor, LawFunctor, PhysFunctor};
use crate::material::{Material, MaterialKind};
use crate::math::{Linear, Real};
use crate::parallel;
use crate::shape::{ContactClass, ShapeGeometry, ShapeKind};
use crate::space::Space;
use serde::{Deserialize, Serialize};

/// The interaction loop with its functors (SudoDEM `InteractionLoop([Ig2...],[Ip2...],[Law2...])`).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct InteractionLoop {
    /// Geometry functors.
    pub geom_functors: Vec<GeomFunctor>,
    /// Physics functors.
    pub phys_functors: Vec<PhysFunctor>,
    /// Laws (the first one is used).
    pub law_functors: Vec<LawFunctor>,
    /// Tolerances of the narrow phase (saved with the scene).
    pub settings: NarrowPhaseSettings,
    #[serde(skip)]
    checked_version: Option<u64>,
    /// Per body: the narrow phase's placement data (support-map shapes only), once per step.
    #[serde(skip)]
    poses: Vec<Pose>,
    /// Algorithm per pair of shape kinds (from the functors, at the check).
    #[serde(skip)]
    algos: [[Algorithm; ShapeKind::COUNT]; ShapeKind::COUNT],
    /// Narrow-phase statistics.
    #[serde(skip)]
    stats: StatsSink,
}

const PAR_MIN: usize = 512;

impl InteractionLoop {
    /// A loop with the given functors.
    pub fn new(geom: Vec<GeomFunctor>, phys: Vec<PhysFunctor>, law: Vec<LawFunctor>) -> Self {
        InteractionLoop {
            geom_functors: geom,
            phys_functors: phys,
            law_functors: law,
            settings: NarrowPhaseSettings::default(),
            checked_version: None,
            poses: vec![],
            algos: Default::default(),
            stats: StatsSink::default(),
        }
    }

    fn has_geom(&self, a: ShapeKind, b: ShapeKind) -> bool {
        self.geom_functors.iter().any(|g| g.handles(a, b))
    }

    /// The algorithm of the first geometry functor handling each pair of kinds.
    fn algorithm_table(&self) -> [[Algorithm; ShapeKind::COUNT]; ShapeKind::COUNT] {
        let mut t = [[Algorithm::Hybrid; ShapeKind::COUNT]; ShapeKind::COUNT];
        for g in self.geom_functors.iter().rev() {
            for (i, row) in t.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    if g.handles(ShapeKind::ALL[i], ShapeKind::ALL[j]) {
                        *x = g.algorithm();
                    }
                }
            }
        }
        t
    }

    fn phys_for(&self, a: MaterialKind, b: MaterialKind) -> Option<PhysFunctor> {
        // The most specific functor first (the first given on a tie).
        let mut best: Option<PhysFunctor> = None;
        for p in self.phys_functors.iter().filter(|p| p.accepts(a, b)) {
            if best.is_none_or(|q| p.rank() < q.rank()) {
                best = Some(*p);
            }
        }
        best
    }

    /// The laws applied to linear and to Hertz–Mindlin contacts: the first of each kind (`None`
    /// when the loop has none of that kind).
    fn laws(&self) -> (Option<LawFunctor>, Option<LawFunctor>) {
        let linear = self.law_functors.iter().copied().find(|l| !l.is_hertz());
        let hertz = self.law_functors.iter().copied().find(|l| l.is_hertz());
        (linear, hertz)
    }

    /// Forget the functor check (the functors changed).
    pub fn invalidate(&mut self) {
        self.checked_version = None;
    }

    /// Statistics of the iterative narrow phase since the last reset.
    pub fn contact_stats(&self) -> ContactStats {
        self.stats.total()
    }

    /// Zero the narrow-phase statistics.
    pub fn reset_contact_stats(&mut self) {
        self.stats.reset();
    }

    /// Check that every pair of shapes and materials that can meet has its functors.
    fn check<D: Space>(&self, bodies: &[Body<D>], materials: &[Material]) -> Result<(), SimError> {
        // Per shape kind: first body, count, any dynamic, unbounded.
        let mut kinds: Vec<(ShapeKind, usize, usize, bool, bool)> = Vec::new();
        for b in bodies.iter().filter(|b| b.bounded) {
            let k = b.shape.kind();
            let unb = b.shape.equivalent_radius().is_none();
            match kinds.iter_mut().find(|e| e.0 == k) {
                Some(e) => {
                    e.2 += 1;
                    e.3 |= b.dynamic;
                }
                None => kinds.push((k, b.id, 1, b.dynamic, unb)),
            }
        }
        for (i, a) in kinds.iter().enumerate() {
            for b in &kinds[i..] {
                let possible = if a.0 == b.0 { a.2 >= 2 && a.3 && !a.4 } else { (a.3 || b.3) && !(a.4 && b.4) };
                if possible && !self.has_geom(a.0, b.0) {
                    let need = GeomFunctor::for_kinds(a.0, b.0).map(|g| g.name()).unwrap_or("a functor for this pair");
                    let other = if a.0 == b.0 {
                        bodies.iter().filter(|x| x.bounded && x.shape.kind() == a.0).nth(1).map(|x| x.id).unwrap_or(a.1)
                    } else {
                        b.1
                    };
                    return Err(SimError::MissingGeomFunctor(
                        a.0.name().into(),
                        b.0.name().into(),
                        a.1,
                        other,
                        format!("{need}()"),
                    ));
                }
            }
        }
        // Materials of bounded bodies: the first two bodies of each material kind, and whether
        // any is dynamic (two materials whose bodies are all fixed never meet: membrane triangles,
        // walls).
        let mut mats: Vec<(MaterialKind, usize, Option<usize>, bool)> = Vec::new();
        for b in bodies.iter().filter(|b| b.bounded) {
            let Some(m) = materials.get(b.material) else {
                return Err(SimError::NotFound(format!(
                    "body #{} refers to material {} but the scene has {} materials",
                    b.id,
                    b.material,
                    materials.len()
                )));
            };
            match mats.iter_mut().find(|e| e.0 == m.kind()) {
                Some(e) => {
                    e.2.get_or_insert(b.id);
                    e.3 |= b.dynamic;
                }
                None => mats.push((m.kind(), b.id, None, b.dynamic)),
            }
        }
        for (i, a) in mats.iter().enumerate() {
            for b in &mats[i..] {
                if !(a.3 || b.3) {
                    continue;
                }
                let (ida, idb) = if a.0 == b.0 {
                    match a.2 {
                        Some(second) => (a.1, second),
                        None => continue,
                    }
                } else {
                    (a.1, b.1)
                };
                let pf = self.phys_for(a.0, b.0);
                if let Some(pf) = pf {
                    let (linear, hertz) = self.laws();
                    let (need, law) = if pf.is_hertz() {
                        (hertz, "Law2_ScGeom_MindlinPhys_Mindlin()")
                    } else {
                        (linear, "Law2_ScGeom_FrictPhys_CundallStrack()")
                    };
                    if need.is_none() && !self.law_functors.is_empty() {
                        return Err(SimError::MissingLaw(
                            ida,
                            idb,
                            format!("{law} (for the contacts {} makes)", pf.name()),
                        ));
                    }
                    if pf.is_hertz() {
                        for id in [ida, idb] {
                            let f = materials[bodies[id].material].frict();
                            let what = |n: &str| format!("{n} of the material of body #{id} (for {})", pf.name());
                            crate::material::check_poisson(&what("poisson"), f.poisson)?;
                            if !(f.young > 0.0) {
                                return Err(SimError::range(&what("young"), f.young, "must be > 0 (Young's modulus)"));
                            }
                        }
                    }
                }
                if pf.is_none() {
                    let need = if a.0 == MaterialKind::RolFrict && b.0 == MaterialKind::RolFrict {
                        "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()"
                    } else {
                        "Ip2_FrictMat_FrictMat_FrictPhys()"
                    };
                    return Err(SimError::MissingPhysFunctor(
                        a.0.name().into(),
                        b.0.name().into(),
                        ida,
                        idb,
                        need.into(),
                    ));
                }
            }
        }
        if self.law_functors.is_empty() {
            let mut ids = bodies.iter().filter(|b| b.bounded).map(|b| b.id);
            if let (Some(a), Some(b)) = (ids.next(), ids.next()) {
                return Err(SimError::MissingLaw(a, b, "Law2_ScGeom_FrictPhys_CundallStrack()".into()));
            }
        }
        Ok(())
    }

    /// Run on the scene: update every interaction, then add contact forces to the bodies.
    pub fn run<D: Space>(&mut self, scene: &mut StepContext<'_, D>) -> Result<(), SimError> {
        if self.checked_version != Some(scene.bodies_version) {
            self.check(scene.bodies, scene.materials)?;
            self.algos = self.algorithm_table();
            self.checked_version = Some(scene.bodies_version);
        }
        self.stats.prepare();
        let dt = scene.dt;
        let iter = scene.iter as i64;
        let bodies = &scene.bodies;
        let materials = &scene.materials;
        let (linear_law, hertz_law) = self.laws();
        let rolling = [linear_law.is_some_and(|l| l.rolling()), hertz_law.is_some_and(|l| l.rolling())];
        let mut hot = std::mem::take(&mut scene.forces.hot);
        hot.resize(bodies.len(), HotBody::default());
        parallel::for_each_mut(&mut hot, 4096, |k, h| *h = HotBody::of(&bodies[k], bodies));
        let mut poses = std::mem::take(&mut self.poses);
        let any_pose = bodies.iter().any(|b| <D::Shape as NarrowPhase<D>>::needs_pose(&b.shape));
        if any_pose {
            poses.resize(bodies.len(), Pose::default());
            parallel::for_each_mut(&mut poses, 256, |k, p| {
                let b = &bodies[k];
                if <D::Shape as NarrowPhase<D>>::needs_pose(&b.shape) {
                    *p = <D::Shape as NarrowPhase<D>>::pose(&b.shape, &b.state);
                }
            });
        }
        if let Some(c) = scene.cell.as_deref_mut() {
            c.h_at_forces = c.h;
        }
        let this = &*self;
        let hot_ref = &hot;
        let pos_ref = &poses;
        let cell = scene.cell.as_deref();
        let step = |i: &mut Interaction<D>| -> Option<ContactForce<D>> {
            let (a, b) = (&hot_ref[i.id1 as usize], &hot_ref[i.id2 as usize]);
            let rs = a.bound + b.bound;
            if rs.is_finite() {
                let sh = match cell {
                    Some(c) if i.cell_dist != [0; 3] => c.shift_vector(&i.cell_dist),
                    _ => crate::math::Vec3::zeros(),
                };
                let d2 = (0..D::N).map(|d| (a.pos[d] - b.pos[d] - sh[d]).powi(2)).sum::<Real>();
                if d2 >= rs * rs {
                    if i.contact.is_some() {
                        i.contact = None;
                    }
                    return None;
                }
            }
            update_interaction(this, i, bodies, hot_ref, pos_ref, materials, dt, iter, rolling, cell)
        };
        // The forces of the real contacts, added to the bodies in interaction order whatever the
        // number of threads (bit-identical results): one thread adds each as it is computed;
        // several fill the records of fixed chunks of the list in parallel, added in order after.
        let records = &mut scene.forces.records;
        let fb = &mut scene.forces.fb;
        let list = &mut scene.interactions.list;
        let mut fric = 0.0;
        let mut add = |r: &ContactForce<D>| {
            let (a, b) = (r.id1 as usize, r.id2 as usize);
            fb[a].0 -= r.force;
            fb[a].1 += r.torque1;
            fb[b].0 += r.force;
            fb[b].1 += r.torque2;
            fric += r.friction_dissipation;
        };
        // Chunk size of the parallel loop: iterative narrow phases (support-map shapes) cost
        // ~100× a sphere pair, so they are split finer for balance.
        let (min_len, par_min) = if any_pose { (256, 256) } else { (1024, PAR_MIN) };
        if list.len() < par_min || rayon::current_num_threads() == 1 {
            records.clear();
            for i in list.iter_mut() {
                if let Some(r) = step(i) {
                    add(&r);
                }
            }
        } else {
            // Fixed chunks of the list, each filling its own record buffer (kept from step to step:
            // a warm step allocates nothing); the chunks do not depend on the number of threads.
            use rayon::prelude::*;
            records.resize_with(list.len().div_ceil(min_len), Vec::new);
            list.par_chunks_mut(min_len).zip(records.par_iter_mut()).for_each(|(chunk, out)| {
                out.clear();
                out.extend(chunk.iter_mut().filter_map(step));
            });
            records.iter().flatten().for_each(&mut add);
        }
        self.poses = poses;
        scene.forces.hot = hot;
        if scene.energy.enabled {
            scene.energy.friction += fric;
        }
        Ok(())
    }
}

/// What the per-pair sweep reads of a body, packed into one array refreshed every step (a cache
/// line and a half per body instead of the scattered fields of [`Body`]): most potential pairs
/// are rejected, and sphere pairs solved, without touching the bodies.
#[derive(Clone, Copy, Debug)]
pub struct HotBody<D: Space> {
    /// Mass centre.
    pub pos: D::V,
    /// Bounding radius about `pos` (a ball's radius; infinite for unbounded shapes).
    pub bound: Real,
    /// Velocity.
    pub vel: D::V,
    /// Mass that moves with the body (its clump's, for a clump member).
    pub mass: Real,
    /// Angular velocity.
    pub ang_vel: D::A,
    /// Integrated by the Newton integrator (its clump's flag, for a clump member).
    pub dynamic: bool,
    /// A ball (sphere, disk): its contacts with other balls are solved from `pos` and `bound`.
    pub ball: bool,
    /// A deforming body (membrane triangle): its material points move on their own.
    pub deforms: bool,
}

impl<D: Space> Default for HotBody<D> {
    fn default() -> Self {
        HotBody {
            pos: D::V::zero(),
            bound: Real::INFINITY,
            vel: D::V::zero(),
            mass: 0.0,
            ang_vel: D::A::zero(),
            dynamic: false,
            ball: false,
            deforms: false,
        }
    }
}

impl<D: Space> HotBody<D> {
    /// The packed state of body `b` of `bodies`.
    #[inline]
    fn of(b: &Body<D>, bodies: &[Body<D>]) -> Self {
        let owner = b.clump.map_or(b, |c| &bodies[c as usize]);
        HotBody {
            pos: b.state.pos,
            bound: b.shape.bounding_radius().unwrap_or(Real::INFINITY),
            vel: b.state.vel,
            mass: owner.state.mass,
            ang_vel: b.state.ang_vel,
            dynamic: owner.dynamic,
            ball: b.shape.contact_class() == ContactClass::Ball,
            deforms: b.shape.kind().deforms_rank(),
        }
    }
}

#[inline]
// The hot per-pair update takes the scene's parts as split borrows rather than a struct.
#[allow(clippy::too_many_arguments)]
fn update_interaction<D: Space>(
    lp: &InteractionLoop,
    i: &mut Interaction<D>,
    bodies: &[Body<D>],
    hot: &[HotBody<D>],
    poses: &[Pose],
    materials: &[Material],
    dt: Real,
    iter: i64,
    rolling: [bool; 2],
    cell: Option<&crate::cell::Cell>,
) -> Option<ContactForce<D>> {
    let (h1, h2) = (&hot[i.id1 as usize], &hot[i.id2 as usize]);
    let def = Pose::default();
    let pose = |k: u32| -> &Pose { poses.get(k as usize).unwrap_or(&def) };
    // A pair across the periodic boundary sees body 2's image: shifted by H·s, moving with the
    // cell (L·H·s added to its velocity).
    let image = match cell {
        Some(c) if i.cell_dist != [0; 3] => {
            let b2 = &bodies[i.id2 as usize];
            let mut s2 = b2.state.clone();
            s2.pos += from3::<D::V>(&c.shift_vector(&i.cell_dist));
            s2.vel += from3::<D::V>(&c.shift_velocity(&i.cell_dist));
            let p2 = if <D::Shape as NarrowPhase<D>>::needs_pose(&b2.shape) {
                <D::Shape as NarrowPhase<D>>::pose(&b2.shape, &s2)
            } else {
                Pose::default()
            };
            Some((s2, p2))
        }
        _ => None,
    };
    let (pos2, vel2) = match &image {
        Some((s2, _)) => (s2.pos, s2.vel),
        None => (h2.pos, h2.vel),
    };
    let state2 = || match &image {
        Some((s2, _)) => s2,
        None => &bodies[i.id2 as usize].state,
    };
    let pose2 = || match &image {
        Some((_, p2)) => p2,
        None => pose(i.id2),
    };
    let (t, st) = if h1.ball && h2.ball {
        // (two balls: analytic, from the packed state alone)
        (crate::contact::sphere_sphere::<D>(h1.bound, &h1.pos, h2.bound, &pos2), None)
    } else {
        let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
        let (k1, k2) = (b1.shape.kind(), b2.shape.kind());
        let q = PairQuery {
            warm: i.contact.as_ref().map(|c| &c.geom.normal),
            warm_kink: i.contact.as_ref().is_some_and(|c| c.geom.kink),
            hint: i.sep_hint,
            algo: lp.algos[k1.index()][k2.index()],
            settings: &lp.settings,
        };
        <D::Shape as NarrowPhase<D>>::collide(&b1.shape, &b1.state, pose(i.id1), &b2.shape, state2(), pose2(), &q)
    };
    if let Some(st) = st {
        lp.stats.record(&st, t.is_some());
    }
    i.sep_hint = st.map_or(0, |s| s.separation_hint);
    let Some(t) = t else {
        i.contact = None;
        return None;
    };
    let c = t.contact_point;
    // (a membrane triangle: the velocity and inertia of its material point under the contact)
    let deforming = if h1.deforms { D::deforming_point(&bodies[i.id1 as usize], &c) } else { None };
    let v1 = match deforming {
        Some((v, _)) => v,
        None => h1.vel + D::ang_cross(&h1.ang_vel, &(c - h1.pos)),
    };
    let v2 = vel2 + D::ang_cross(&h2.ang_vel, &(c - pos2));
    let rel = v2 - v1;
    let n = t.normal;
    let vt = rel - n * rel.dot(&n);
    let geom = ContactGeom {
        normal: n,
        depth: t.depth,
        contact_point: c,
        shear_inc: vt * dt,
        kink: st.is_some_and(|s| s.kink),
    };
    let prev_normal = i.contact.as_ref().map(|c| c.geom.normal).unwrap_or(n);
    let kin = ContactKinematics {
        rel_vel: rel,
        prev_normal,
        twist_angle: 0.5 * dt * D::spin_about(&n, &(h1.ang_vel + h2.ang_vel)),
        rel_rot: (h2.ang_vel - h1.ang_vel) * dt,
    };
    let curvatures = || {
        let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
        <D::Shape as NarrowPhase<D>>::relative_curvatures(
            &b1.shape,
            &b1.state,
            pose(i.id1),
            &t.point1,
            &b2.shape,
            state2(),
            pose2(),
            &t.point2,
            &t.normal,
        )
    };
    let contact = match &mut i.contact {
        Some(c) => {
            c.geom = geom;
            if let Some(h) = c.phys.hertz.as_deref_mut().filter(|h| h.varying) {
                let (a, b) = curvatures();
                h.update(a, b);
            }
            c
        }
        None => {
            let (b1, b2) = (&bodies[i.id1 as usize], &bodies[i.id2 as usize]);
            let (m1, m2) = (&materials[b1.material], &materials[b2.material]);
            let pf = lp.phys_for(m1.kind(), m2.kind())?;
            let (curv, varying) = if pf.is_hertz() {
                (curvatures(), <D::Shape as NarrowPhase<D>>::curvature_varies(&b1.shape, &b2.shape))
            } else {
                ((0.0, 0.0), false)
            };
            i.contact.insert(Box::new(Contact {
                phys: pf.make::<D>(m1, m2, t.radii, b1.shape.kind().is_boundary(), curv, varying),
                geom,
                iter_made_real: iter,
            }))
        }
    };
    // (a clump member moves with its clump's mass: the damping ratio refers to it)
    let (ma, mb) = (deforming.map_or(h1.mass, |d| d.1), h2.mass);
    let dyn1 = if deforming.is_some() { ma.is_finite() && ma > 0.0 } else { h1.dynamic };
    let m_eff = match (dyn1, h2.dynamic) {
        (true, true) => ma * mb / (ma + mb),
        (true, false) => ma,
        (false, true) => mb,
        _ => 0.0,
    };
    let out = if contact.phys.hertz.is_some() {
        hertz::apply(&contact.geom, &kin, &mut contact.phys, &h1.pos, &pos2, m_eff, rolling[1])
    } else {
        linear::apply(&contact.geom, &kin, &mut contact.phys, &h1.pos, &pos2, m_eff, rolling[0])
    };
    Some(ContactForce {
        id1: i.id1,
        id2: i.id2,
        force: out.force,
        torque1: out.torque1,
        torque2: out.torque2,
        friction_dissipation: out.friction_dissipation,
    })
}

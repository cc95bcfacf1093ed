//! Sweep-and-prune with insertion sort (temporal coherence) and Verlet-enlarged boxes.
//!
//! Each bounded finite body gets a box enlarged by the Verlet distance. The boxes and the
//! sorted bound lists are refreshed only when some body's tight box has left its enlarged box;
//! then every axis is insertion-sorted, and each swap of a lower bound past an upper bound adds
//! (if the boxes now overlap on every axis) or removes (if they stopped overlapping) the
//! potential interaction. Unbounded bodies (infinite walls) stay out of the sorted lists and are
//! tested against every finite box at each refresh, so they never break the sort.
//!
//! In a periodic scene ([`crate::cell::Cell`]) a refresh instead finds every pair with the image
//! shift it overlaps through ([`super::periodic::image_pairs`]: one sort-and-sweep over the boxes
//! wrapped into the cell and their ghost images), and a body counts as having left its box when
//! its motion relative to the images, `|Δx − ΔH w| + ½ Σₖ |Δhₖ|` (w its wrap counts, ΔH the change of
//! the cell since the refresh), exceeds its sweep. Walls interact with the bodies as they are
//! (no images).

use super::{overlap, periodic, BoundFunctor};
use crate::body::Body;
use crate::cell::{Cell, CellShift, Mat3};
use crate::error::SimError;
use crate::interaction::Interactions;
use crate::math::{Linear, Real};
use crate::parallel;
use crate::shape::ShapeGeometry;
use crate::space::Space;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct SapBound {
    coord: Real,
    id: u32,
    is_min: bool,
}

/// The broad phase (SudoDEM `InsertionSortCollider`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct InsertionSortCollider {
    /// Bounding functors: the shape kinds it bounds.
    pub bound_functors: Vec<BoundFunctor>,
    /// Verlet distance: absolute if ≥ 0, else a fraction of the smallest body radius. It is the
    /// largest enlargement of a box.
    pub verlet_dist: Real,
    /// Target number of steps between refreshes (`targetInterv`): a body's box is enlarged by
    /// its speed × dt × targetInterv, clamped to [minSweepDistFactor, 1] × Verlet distance, so
    /// slow bodies get tight boxes (fewer potential pairs). ≤ 0: always the full Verlet distance.
    pub target_interv: i64,
    /// Smallest enlargement, as a fraction of the Verlet distance (`minSweepDistFactor`).
    pub min_sweep_dist_factor: Real,
    /// Number of refreshes of the boxes and sorted lists (read-only).
    pub num_updates: u64,
    /// Number of full re-initialisations (read-only).
    pub num_reinit: u64,
    /// Sorted lists and boxes (kept in checkpoints, so that a restarted run finds the same
    /// potential pairs in the same order as the straight one).
    st: SapState,
}

/// A pair of bodies and the image shift of the second.
type ShiftedPair = (u32, u32, CellShift);

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct SapState {
    ready: bool,
    bodies_version: u64,
    nbodies: usize,
    verlet: Real,
    lo: Vec<Real>,
    hi: Vec<Real>,
    in_sap: Vec<bool>,
    is_inf: Vec<bool>,
    finite: Vec<u32>,
    infinite: Vec<u32>,
    axes: Vec<Vec<SapBound>>,
    /// Per body at the last box refresh: position, orientation ([`Dim::rot_to_arr`]), the sweep
    /// added to its tight box and the radius about its position over which rotation moves it
    /// (0 for balls): while `|Δpos| + radius · chord(Δori) < sweep` the body is inside its box.
    refs: Vec<BoxRef>,
    /// Periodic scenes: whether the state was built for one, each body's wrap counts and the
    /// cell's `hSize` at the last refresh.
    #[serde(default)]
    periodic: bool,
    #[serde(default)]
    wraps: Vec<[i32; 3]>,
    #[serde(default)]
    h_ref: Option<Mat3>,
    /// Periodic scenes: the pairs the last refresh made and the interactions' modification
    /// count right after it (not saved: after a restart the first refresh is a full one, which
    /// gives the same list).
    #[serde(skip)]
    made: Option<(u64, Vec<ShiftedPair>)>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct BoxRef {
    pos: [Real; 3],
    ori: [Real; 4],
    sweep: Real,
    radius: Real,
}

impl Default for InsertionSortCollider {
    fn default() -> Self {
        InsertionSortCollider {
            bound_functors: vec![],
            verlet_dist: -0.5,
            target_interv: 50,
            min_sweep_dist_factor: 0.1,
            num_updates: 0,
            num_reinit: 0,
            st: SapState::default(),
        }
    }
}

/// May two bodies interact at all (mask overlap, one of them dynamic)?
#[inline]
fn may_collide<D: Space>(a: &Body<D>, b: &Body<D>) -> bool {
    (a.mask & b.mask) != 0 && (a.dynamic || b.dynamic) && (a.clump.is_none() || a.clump != b.clump)
}

impl InsertionSortCollider {
    /// A collider with the given bounding functors and Verlet distance.
    pub fn new(bound_functors: Vec<BoundFunctor>, verlet_dist: Real) -> Self {
        InsertionSortCollider { bound_functors, verlet_dist, ..Default::default() }
    }

    /// Forget the sorted state (the next run re-initialises).
    pub fn invalidate(&mut self) {
        self.st.ready = false;
    }

    /// The Verlet distance in use (absolute), once initialised.
    pub fn verlet_distance(&self) -> Real {
        self.st.verlet
    }

    /// Run the broad phase: refresh boxes if needed and update the potential interactions
    /// (`cell`: the periodic cell of a periodic scene).
    pub fn run<D: Space>(
        &mut self,
        bodies: &[Body<D>],
        inter: &mut Interactions<D>,
        bodies_version: u64,
        dt: Real,
        cell: Option<&Cell>,
    ) -> Result<(), SimError> {
        let n = D::N;
        if !self.st.ready
            || self.st.bodies_version != bodies_version
            || self.st.nbodies != bodies.len()
            || self.st.periodic != cell.is_some()
        {
            return self.reinit(bodies, inter, bodies_version, dt, cell);
        }
        if let Some(c) = cell {
            if !self.left_periodic(bodies, c) {
                return Ok(());
            }
            self.num_updates += 1;
            self.update_boxes(bodies, dt);
            self.sync_periodic(bodies, inter, c)?;
            self.update_infinite(bodies, inter);
            self.note_made(inter);
            inter.maybe_sort();
            return Ok(());
        }
        // Has any finite body left its enlarged box?
        let st = &self.st;
        let left = parallel::any(bodies.len(), 1024, |b| {
            if !st.in_sap[b] {
                return false;
            }
            let body = &bodies[b];
            if let Some(r) = st.refs.get(b).filter(|_| !body.shape.deforms()) {
                // Cheap bound on how far any point of the body moved since the refresh.
                let dp = (0..n).map(|k| (body.state.pos.get(k) - r.pos[k]).powi(2)).sum::<Real>().sqrt();
                let moved = if r.radius > 0.0 { dp + r.radius * D::rot_chord(&body.state.ori, &r.ori) } else { dp };
                if moved < r.sweep {
                    return false;
                }
            }
            let bb = body.shape.aabb(&body.state.pos, &body.state.ori);
            (0..n).any(|k| bb.min.get(k) < st.lo[b * n + k] || bb.max.get(k) > st.hi[b * n + k])
        }) || st.infinite.iter().any(|&w| {
            let body = &bodies[w as usize];
            let bb = body.shape.aabb(&body.state.pos, &body.state.ori);
            (0..n).any(|k| bb.min.get(k) < st.lo[w as usize * n + k] || bb.max.get(k) > st.hi[w as usize * n + k])
        });
        if !left {
            return Ok(());
        }
        self.num_updates += 1;
        self.update_boxes(bodies, dt);
        // Insertion sort of every axis, with pair updates on min/max swaps.
        let SapState { lo, hi, axes, .. } = &mut self.st;
        for (k, axis) in axes.iter_mut().enumerate() {
            for e in axis.iter_mut() {
                let b = e.id as usize * n + k;
                e.coord = if e.is_min { lo[b] } else { hi[b] };
            }
            for i in 1..axis.len() {
                let x = axis[i];
                let mut j = i;
                while j > 0 && axis[j - 1].coord > x.coord {
                    let y = axis[j - 1];
                    if x.is_min && !y.is_min {
                        let (a, b) = (x.id as usize, y.id as usize);
                        if overlap(
                            &lo[a * n..a * n + n],
                            &hi[a * n..a * n + n],
                            &lo[b * n..b * n + n],
                            &hi[b * n..b * n + n],
                        ) && may_collide(&bodies[a], &bodies[b])
                        {
                            insert_ordered(inter, bodies, x.id, y.id);
                        }
                    } else if !x.is_min && y.is_min {
                        inter.erase(x.id, y.id);
                    }
                    axis[j] = y;
                    j -= 1;
                }
                axis[j] = x;
            }
        }
        self.update_infinite(bodies, inter);
        inter.maybe_sort();
        Ok(())
    }

    /// Periodic scenes: has any body moved, relative to the images it was paired through, by
    /// more than its sweep since the last refresh (module docs)?
    fn left_periodic<D: Space>(&self, bodies: &[Body<D>], cell: &Cell) -> bool {
        let st = &self.st;
        let Some(h_ref) = st.h_ref else { return true };
        let dh = cell.h - h_ref;
        let cell_move = 0.5 * (0..cell.dim).map(|k| dh.column(k).norm()).sum::<Real>();
        let n = D::N;
        parallel::any(bodies.len(), 1024, |b| {
            if !st.in_sap[b] {
                return false;
            }
            let Some(r) = st.refs.get(b) else { return true };
            let body = &bodies[b];
            if body.shape.deforms() {
                return true; // (no cheap bound on how a membrane triangle moved)
            }
            let w = st.wraps.get(b).copied().unwrap_or([0; 3]);
            let corr = dh * crate::math::Vec3::new(w[0] as Real, w[1] as Real, w[2] as Real);
            let dp = (0..n).map(|k| (body.state.pos.get(k) - r.pos[k] - corr[k]).powi(2)).sum::<Real>().sqrt();
            let rot = if r.radius > 0.0 { r.radius * D::rot_chord(&body.state.ori, &r.ori) } else { 0.0 };
            dp + rot + cell_move >= r.sweep
        }) || st.infinite.iter().any(|&w| {
            let body = &bodies[w as usize];
            let bb = body.shape.aabb(&body.state.pos, &body.state.ori);
            (0..n).any(|k| bb.min.get(k) < st.lo[w as usize * n + k] || bb.max.get(k) > st.hi[w as usize * n + k])
        })
    }

    /// Periodic scenes: find the overlapping pairs with their image shifts and make the
    /// interactions between finite bodies exactly those (walls are left to `update_infinite`).
    fn sync_periodic<D: Space>(
        &mut self,
        bodies: &[Body<D>],
        inter: &mut Interactions<D>,
        cell: &Cell,
    ) -> Result<(), SimError> {
        let st = &mut self.st;
        let nb = bodies.len();
        // (the bodies' masks and dynamic flags in a compact array: the pair filter runs for
        // every overlapping pair)
        let flags: Vec<(i32, bool, u32)> =
            bodies.iter().map(|b| (b.mask, b.dynamic, b.clump.unwrap_or(u32::MAX))).collect();
        let (wraps, pairs) = periodic::image_pairs(&st.finite, &st.lo, &st.hi, cell, |a, b| {
            let (fa, fb) = (flags[a as usize], flags[b as usize]);
            (fa.0 & fb.0) != 0 && (fa.1 || fb.1) && (fa.2 == u32::MAX || fa.2 != fb.2)
        })?;
        st.wraps = wraps;
        st.h_ref = Some(cell.h);
        match st.made.take() {
            // Nothing but this collider changed the interactions since its last refresh: only
            // the pairs that changed are touched, in the order a full synchronisation would
            // (the stale ones erased in list order, then the new ones inserted in pair order),
            // so that both give the same list.
            Some((mods, old)) if mods == inter.modifications() => {
                let mut stale: Vec<(usize, u32, u32)> = vec![];
                let mut fresh: Vec<(u32, u32, CellShift)> = vec![];
                let (mut i, mut j) = (0, 0);
                while i < old.len() || j < pairs.len() {
                    let ko = old.get(i).map(|p| (p.0, p.1));
                    let kn = pairs.get(j).map(|p| (p.0, p.1));
                    match (ko, kn) {
                        (Some(a), Some(b)) if a == b => {
                            if old[i].2 != pairs[j].2 {
                                fresh.push(pairs[j]);
                            }
                            i += 1;
                            j += 1;
                        }
                        (Some(a), b) if b.is_none() || a < b.unwrap() => {
                            if let Some(k) = inter.find(a.0, a.1) {
                                stale.push((k, a.0, a.1));
                            }
                            i += 1;
                        }
                        _ => {
                            fresh.push(pairs[j]);
                            j += 1;
                        }
                    }
                }
                stale.sort_unstable();
                // erasing in list order as the full synchronisation's filter does: each
                // swap_remove moves the last entry into the hole, so later positions are looked
                // up again
                let keys: Vec<(u32, u32)> = stale.iter().map(|s| (s.1, s.2)).collect();
                for (a, b) in keys {
                    inter.erase(a, b);
                }
                for (a, b, s) in fresh {
                    insert_ordered_shifted(inter, bodies, a, b, s);
                }
            }
            _ => {
                let want: rustc_hash::FxHashSet<(u32, u32)> = pairs.iter().map(|p| (p.0, p.1)).collect();
                let stale: Vec<(u32, u32)> = inter
                    .list
                    .iter()
                    .filter(|i| {
                        let (a, b) = (i.id1 as usize, i.id2 as usize);
                        if a >= nb || b >= nb || !bodies[a].bounded || !bodies[b].bounded {
                            return true;
                        }
                        if st.is_inf[a] || st.is_inf[b] {
                            return i.cell_dist != [0; 3];
                        }
                        !want.contains(&crate::interaction::pair_key(i.id1, i.id2))
                    })
                    .map(|i| (i.id1, i.id2))
                    .collect();
                for (a, b) in stale {
                    inter.erase(a, b);
                }
                for &(a, b, s) in &pairs {
                    insert_ordered_shifted(inter, bodies, a, b, s);
                }
            }
        }
        // (the modification count is taken after the walls' update: `note_made`)
        st.made = Some((0, pairs));
        Ok(())
    }

    /// Record the interactions' modification count once a periodic refresh (pairs and walls) is
    /// complete.
    fn note_made<D: Space>(&mut self, inter: &Interactions<D>) {
        if let Some(m) = self.st.made.as_mut() {
            m.0 = inter.modifications();
        }
    }

    fn update_boxes<D: Space>(&mut self, bodies: &[Body<D>], dt: Real) {
        let n = D::N;
        let v = self.st.verlet;
        let (ti, vmin) = (self.target_interv, self.min_sweep_dist_factor.clamp(0.0, 1.0) * v);
        let st = &mut self.st;
        st.refs.resize(bodies.len(), BoxRef::default());
        for (b, body) in bodies.iter().enumerate() {
            if !(st.in_sap[b] || st.is_inf[b]) {
                continue;
            }
            let sweep = if ti > 0 { (body.state.vel.norm() * dt * ti as Real).clamp(vmin, v) } else { v };
            let bb = body.shape.aabb(&body.state.pos, &body.state.ori);
            for k in 0..n {
                st.lo[b * n + k] = bb.min.get(k) - sweep;
                st.hi[b * n + k] = bb.max.get(k) + sweep;
            }
            let r = &mut st.refs[b];
            for k in 0..n {
                r.pos[k] = body.state.pos.get(k);
            }
            r.ori = D::rot_to_arr(&body.state.ori);
            r.sweep = sweep;
            // A ball's box does not change when it spins.
            r.radius = match body.shape.contact_class() {
                crate::shape::ContactClass::Ball => 0.0,
                _ => body.shape.bounding_radius().unwrap_or(Real::INFINITY),
            };
        }
    }

    fn update_infinite<D: Space>(&mut self, bodies: &[Body<D>], inter: &mut Interactions<D>) {
        let n = D::N;
        let st = &self.st;
        for &w in &st.infinite {
            let wi = w as usize;
            for &b in &st.finite {
                let bi = b as usize;
                let ov = overlap(
                    &st.lo[wi * n..wi * n + n],
                    &st.hi[wi * n..wi * n + n],
                    &st.lo[bi * n..bi * n + n],
                    &st.hi[bi * n..bi * n + n],
                );
                if ov && may_collide(&bodies[wi], &bodies[bi]) {
                    insert_ordered(inter, bodies, w, b);
                } else if !ov {
                    inter.erase(w, b);
                }
            }
        }
    }

    fn reinit<D: Space>(
        &mut self,
        bodies: &[Body<D>],
        inter: &mut Interactions<D>,
        version: u64,
        dt: Real,
        cell: Option<&Cell>,
    ) -> Result<(), SimError> {
        let n = D::N;
        self.num_reinit += 1;
        self.num_updates += 1;
        let nb = bodies.len();
        let mut st = SapState { bodies_version: version, nbodies: nb, periodic: cell.is_some(), ..Default::default() };
        st.lo = vec![0.0; nb * n];
        st.hi = vec![0.0; nb * n];
        st.in_sap = vec![false; nb];
        st.is_inf = vec![false; nb];
        let mut min_r = Real::INFINITY;
        for (b, body) in bodies.iter().enumerate() {
            if !body.bounded {
                continue;
            }
            let kind = body.shape.kind();
            if !self.bound_functors.iter().any(|f| f.kind() == kind) {
                return Err(SimError::MissingBoundFunctor(
                    b,
                    kind.name().into(),
                    BoundFunctor::for_kind(kind).name().into(),
                ));
            }
            let bb = body.shape.aabb(&body.state.pos, &body.state.ori);
            if bb.is_finite() {
                st.in_sap[b] = true;
                st.finite.push(b as u32);
            } else {
                st.is_inf[b] = true;
                st.infinite.push(b as u32);
            }
            if let Some(r) = body.shape.equivalent_radius() {
                min_r = min_r.min(r);
            }
        }
        st.verlet = if self.verlet_dist >= 0.0 {
            self.verlet_dist
        } else if min_r.is_finite() {
            -self.verlet_dist * min_r
        } else {
            0.0
        };
        self.st = st;
        self.update_boxes(bodies, dt);
        if let Some(c) = cell {
            self.sync_periodic(bodies, inter, c)?;
            self.st.ready = true;
            self.update_infinite(bodies, inter);
            self.note_made(inter);
            inter.sort_by_ids();
            return Ok(());
        }
        let st = &mut self.st;
        st.axes = (0..n)
            .map(|k| {
                let mut v: Vec<SapBound> = Vec::with_capacity(2 * st.finite.len());
                for &b in &st.finite {
                    v.push(SapBound { coord: st.lo[b as usize * n + k], id: b, is_min: true });
                    v.push(SapBound { coord: st.hi[b as usize * n + k], id: b, is_min: false });
                }
                v.sort_by(|a, b| a.coord.total_cmp(&b.coord).then(b.is_min.cmp(&a.is_min)));
                v
            })
            .collect();
        // Drop interactions whose boxes no longer overlap (or whose bodies vanished).
        let stale: Vec<(u32, u32)> = inter
            .list
            .iter()
            .filter(|i| {
                let (a, b) = (i.id1 as usize, i.id2 as usize);
                a >= nb
                    || b >= nb
                    || i.cell_dist != [0; 3]
                    || !bodies[a].bounded
                    || !bodies[b].bounded
                    || !overlap(
                        &st.lo[a * n..a * n + n],
                        &st.hi[a * n..a * n + n],
                        &st.lo[b * n..b * n + n],
                        &st.hi[b * n..b * n + n],
                    )
            })
            .map(|i| (i.id1, i.id2))
            .collect();
        for (a, b) in stale {
            inter.erase(a, b);
        }
        // Sweep along axis 0 to create the potential interactions.
        let mut open: Vec<u32> = Vec::new();
        let mut slot = vec![usize::MAX; nb];
        for e in &st.axes[0] {
            let a = e.id as usize;
            if e.is_min {
                for &o in &open {
                    let b = o as usize;
                    if overlap(
                        &st.lo[a * n..a * n + n],
                        &st.hi[a * n..a * n + n],
                        &st.lo[b * n..b * n + n],
                        &st.hi[b * n..b * n + n],
                    ) && may_collide(&bodies[a], &bodies[b])
                    {
                        insert_ordered(inter, bodies, o, e.id);
                    }
                }
                slot[a] = open.len();
                open.push(e.id);
            } else {
                let s = slot[a];
                let last = *open.last().unwrap();
                open.swap_remove(s);
                if last != e.id {
                    slot[last as usize] = s;
                }
            }
        }
        self.st.ready = true;
        self.update_infinite(bodies, inter);
        inter.sort_by_ids();
        Ok(())
    }
}

/// [`insert_ordered`] for a pair overlapping through the image shift `s` of `b`.
fn insert_ordered_shifted<D: Space>(inter: &mut Interactions<D>, bodies: &[Body<D>], a: u32, b: u32, s: CellShift) {
    let (ka, kb) = (bodies[a as usize].shape.kind(), bodies[b as usize].shape.kind());
    let a_first = match (ka.first_rank(), kb.first_rank()) {
        (ra, rb) if ra != rb => ra < rb,
        _ => a < b,
    };
    if a_first {
        inter.insert_shifted(a, b, s);
    } else {
        inter.insert_shifted(b, a, s.map(|x| -x));
    }
}

/// Insert a potential interaction with the ids in functor order (unbounded/wall shapes first,
/// otherwise the smaller id first).
fn insert_ordered<D: Space>(inter: &mut Interactions<D>, bodies: &[Body<D>], a: u32, b: u32) {
    let (ka, kb) = (bodies[a as usize].shape.kind(), bodies[b as usize].shape.kind());
    let a_first = match (ka.first_rank(), kb.first_rank()) {
        (ra, rb) if ra != rb => ra < rb,
        _ => a < b,
    };
    if a_first {
        inter.insert(a, b);
    } else {
        inter.insert(b, a);
    }
}

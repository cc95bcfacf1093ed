//! `FEMdriver`: moves the membrane nodes ([`crate::fem`], Section 3.3 of the paper).
//!
//! Each step, after the interaction loop: every node gets the elastic forces of its triangles
//! ([`crate::fem::Reference::forces`]), the contact forces its triangles received (each contact's
//! force on the triangle split among the three nodes by the barycentric coordinates of the
//! contact point), the triangles' surface loads (`surfLoad`, a third to each node, along the
//! current normal) and gravity; then it is integrated as the bodies are (leapfrog, Eq. 1a, with
//! the local damping of Eq. 2a), blocked directions keeping their velocity; last, the triangles
//! are placed on their nodes for the next step's contact detection.

use super::StepContext;
use crate::body::Body;
use crate::error::SimError;
use crate::fem::{barycentric_clamped, FemState, MembraneElasticity, Reference};
use crate::math::{sign0, Real, Vec3, D3};
use crate::shape::{Shape3, TriElement};
use serde::{Deserialize, Serialize};

/// The membrane driver (SudoDEM's `FEMdriver`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FemDriver {
    /// Local damping coefficient of the nodes (Eq. 2a), in [0, 1).
    pub damping: Real,
    /// Young's modulus of the membrane \[Pa\].
    pub young: Real,
    /// Poisson's ratio of the membrane, in [0, 0.5).
    pub nu: Real,
    /// Thickness of the membrane \[m\] (its mass per area is ρ·thickness with ρ the triangles'
    /// material density).
    pub thickness: Real,
    /// Gravity acting on the nodes.
    pub gravity: [Real; 3],
    /// Membranes wrinkle instead of carrying compression (Pipkin's relaxed energy,
    /// [`crate::fem`]); false: plain Saint Venant–Kirchhoff in compression too.
    #[serde(default = "yes")]
    pub tension_only: bool,
    /// Largest squared node speed of the last step (read-only).
    pub max_velocity_sq: Real,
    /// The triangles and nodes the driver was set up for (bodies version, node count).
    #[serde(skip)]
    ready: Option<(u64, usize, u64)>,
}

impl Default for FemDriver {
    fn default() -> Self {
        FemDriver {
            damping: 0.2,
            young: 0.0,
            nu: 0.0,
            thickness: 0.0,
            gravity: [0.0; 3],
            tension_only: true,
            max_velocity_sq: Real::NAN,
            ready: None,
        }
    }
}

fn yes() -> bool {
    true
}

/// Ids of the membrane triangles among `bodies`.
pub fn element_ids(bodies: &[Body<D3>]) -> impl Iterator<Item = usize> + '_ {
    bodies.iter().filter(|b| !b.erased && matches!(b.shape, Shape3::TriElement(_))).map(|b| b.id)
}

fn element(b: &Body<D3>) -> Option<&TriElement> {
    match &b.shape {
        Shape3::TriElement(t) => Some(t),
        _ => None,
    }
}

fn element_mut(b: &mut Body<D3>) -> Option<&mut TriElement> {
    match &mut b.shape {
        Shape3::TriElement(t) => Some(t),
        _ => None,
    }
}

/// Check that every triangle names three existing nodes.
fn check_nodes(bodies: &[Body<D3>], fem: &FemState) -> Result<(), SimError> {
    for b in bodies.iter().filter(|b| !b.erased) {
        if let Some(t) = element(b) {
            if let Some(&n) = t.nodes.iter().find(|&&n| n as usize >= fem.nodes.len()) {
                return Err(SimError::NotFound(format!(
                    "TriElement #{} refers to node {n} but the scene has {} nodes (O.nodes)",
                    b.id,
                    fem.nodes.len()
                )));
            }
        }
    }
    Ok(())
}

/// Place every triangle on its nodes' positions and velocities (body position = centroid,
/// velocity = the nodes' mean).
pub fn place_elements(bodies: &mut [Body<D3>], fem: &FemState) -> Result<(), SimError> {
    check_nodes(bodies, fem)?;
    for b in bodies.iter_mut().filter(|b| !b.erased) {
        let id = b.id;
        let Some(t) = element_mut(b) else { continue };
        let x = t.nodes.map(|n| fem.nodes[n as usize].pos);
        let v = t.nodes.map(|n| fem.nodes[n as usize].vel);
        // a blocked node does not yield to the contact: infinitely heavy (0 marks it)
        let m = t.nodes.map(|n| {
            let nd = &fem.nodes[n as usize];
            if nd.blocked == 0b111 {
                0.0
            } else {
                nd.mass
            }
        });
        let c = t.place(&x, &v, &m).map_err(|e| SimError::Invalid(format!("TriElement #{id}: {e}")))?;
        let mean = t.mean_velocity();
        b.state.pos = c;
        b.state.vel = mean;
    }
    Ok(())
}

impl FemDriver {
    /// A driver for membranes of Young's modulus `young`, Poisson's ratio `nu` and `thickness`,
    /// with local damping `damping` and `gravity` on the nodes.
    pub fn new(young: Real, nu: Real, thickness: Real, damping: Real, gravity: [Real; 3]) -> Self {
        FemDriver { young, nu, thickness, damping, gravity, ..Default::default() }
    }

    /// The elastic constants (checked).
    pub fn elasticity(&self) -> Result<MembraneElasticity, SimError> {
        let el = MembraneElasticity::new(self.young, self.nu, self.thickness)?;
        Ok(MembraneElasticity { tension_only: self.tension_only, ..el })
    }

    /// First step or new triangles/nodes: reference configurations where missing, lumped masses
    /// of the nodes without one (ρ t A₀/3 from each triangle), and the checks.
    fn set_up(
        &mut self,
        bodies: &mut [Body<D3>],
        materials: &[crate::material::Material],
        fem: &mut FemState,
        version: u64,
    ) -> Result<(), SimError> {
        if self.ready == Some((version, fem.nodes.len(), fem.version)) {
            return Ok(());
        }
        if !((0.0..1.0).contains(&self.damping)) {
            return Err(SimError::range("FEMdriver.damping", self.damping, "must be in [0, 1)"));
        }
        let el = self.elasticity()?;
        check_nodes(bodies, fem)?;
        let mut lumped = vec![0.0; fem.nodes.len()];
        for b in bodies.iter_mut().filter(|b| !b.erased) {
            let (id, mat) = (b.id, b.material);
            let Some(t) = element_mut(b) else { continue };
            if t.reference.is_none() {
                let x = t.nodes.map(|n| fem.nodes[n as usize].pos);
                t.reference = Some(Reference::of(&x).map_err(|e| SimError::Invalid(format!("TriElement #{id}: {e}")))?);
            }
            let rho = materials.get(mat).map(|m| m.density()).unwrap_or(0.0);
            let a0 = t.reference.as_ref().map(|r| r.area).unwrap_or(0.0);
            for &n in &t.nodes {
                lumped[n as usize] += rho * el.thickness * a0 / 3.0;
            }
        }
        for (k, (node, m)) in fem.nodes.iter_mut().zip(&lumped).enumerate() {
            if node.mass == 0.0 {
                node.mass = *m;
            }
            if !(node.mass > 0.0) && node.blocked != 0b111 {
                return Err(SimError::Invalid(format!(
                    "node {k} has no mass: it belongs to no triangle of positive density (give the triangles' material a density, or the node a mass, or block it)"
                )));
            }
        }
        fem.node_forces.resize(fem.nodes.len(), Vec3::zeros());
        // the triangles' node masses for the contacts' effective masses
        place_elements(bodies, fem)?;
        self.ready = Some((version, fem.nodes.len(), fem.version));
        Ok(())
    }

    /// Total force on every node at the current configuration: elastic, contact, surface load
    /// and gravity (into `fem.node_forces`); returns the membranes' stored elastic energy.
    pub fn node_forces(
        &self,
        bodies: &[Body<D3>],
        interactions: &crate::interaction::Interactions<D3>,
        fem: &mut FemState,
    ) -> Result<Real, SimError> {
        let el = self.elasticity()?;
        let g = Vec3::from(self.gravity);
        for (f, n) in fem.node_forces.iter_mut().zip(&fem.nodes) {
            *f = g * n.mass;
        }
        fem.load_forces.clear();
        fem.load_forces.resize(fem.nodes.len(), Vec3::zeros());
        let mut energy = 0.0;
        for b in bodies.iter().filter(|b| !b.erased) {
            let Some(t) = element(b) else { continue };
            let x = t.nodes.map(|n| fem.nodes[n as usize].pos);
            if let Some(r) = &t.reference {
                let (f, w) = r.forces(&x, &el);
                energy += w;
                for (n, fi) in t.nodes.iter().zip(f) {
                    fem.node_forces[*n as usize] += fi;
                }
            }
            if t.surf_load != 0.0 {
                let cross = (x[1] - x[0]).cross(&(x[2] - x[0]));
                // −p A n with A n = cross/2, a third to each node
                let f = cross * (-t.surf_load / 6.0);
                for n in &t.nodes {
                    fem.node_forces[*n as usize] += f;
                    fem.load_forces[*n as usize] += f;
                }
            }
        }
        // Contacts, in interaction order (deterministic).
        for i in &interactions.list {
            let Some(c) = i.contact.as_deref() else { continue };
            for (id, sign) in [(i.id1, -1.0), (i.id2, 1.0)] {
                let Some(t) = bodies.get(id as usize).and_then(element) else { continue };
                let x = t.nodes.map(|n| fem.nodes[n as usize].pos);
                let l = barycentric_clamped(&x, &c.geom.contact_point);
                let f = c.force_on_2() * sign;
                for (n, li) in t.nodes.iter().zip(l) {
                    fem.node_forces[*n as usize] += f * li;
                }
            }
        }
        Ok(energy)
    }

    /// Advance the nodes one step and place the triangles on them.
    pub fn run(&mut self, ctx: &mut StepContext<'_, D3>) -> Result<(), SimError> {
        let fem = &mut *ctx.fem;
        self.set_up(ctx.bodies, ctx.materials, fem, ctx.bodies_version)?;
        self.node_forces(ctx.bodies, ctx.interactions, fem)?;
        let (dt, alpha) = (ctx.dt, self.damping);
        let mut vmax2: Real = 0.0;
        let mut dissipated = 0.0;
        let mut load_work = 0.0;
        for (k, (node, f)) in fem.nodes.iter_mut().zip(&fem.node_forces).enumerate() {
            let v0 = node.vel;
            let fl = fem.load_forces[k];
            for d in 0..3 {
                if node.blocked_trans(d) {
                    continue;
                }
                let mut a = f[d] / node.mass;
                if alpha > 0.0 && node.is_damped {
                    let da = alpha * a * sign0(a * node.vel[d]);
                    a -= da;
                    // the damping force's work at the mean velocity of the step
                    dissipated += node.mass * da * (node.vel[d] + 0.5 * a * dt) * dt;
                }
                node.vel[d] += a * dt;
                // the surface load's work at the mean velocity of the step
                load_work += fl[d] * 0.5 * (v0[d] + node.vel[d]) * dt;
            }
            node.pos += node.vel * dt;
            if !(node.pos.iter().chain(node.vel.iter()).all(|x| x.is_finite())) {
                return Err(SimError::Invalid(format!(
                    "node {k} reached a non-finite position or velocity (velocity before the step {:?}): the time step is likely above the membrane's critical one (see FEMdriver.criticalDt)",
                    v0.as_slice()
                )));
            }
            vmax2 = vmax2.max(node.vel.norm_squared());
        }
        if ctx.energy.enabled {
            ctx.energy.local_damping += dissipated;
            ctx.energy.surface_load_work -= load_work;
        }
        self.max_velocity_sq = vmax2;
        place_elements(ctx.bodies, fem)
    }

    /// Stable time step estimate of the membrane's own elasticity: the smallest over the
    /// triangles of h_min / c with h_min the triangle's smallest altitude and c = √(E / (ρ (1 −
    /// ν²))) the speed of in-plane waves. The contacts of particles with the nodes (a node of
    /// mass m under a contact of stiffness kn: 2√(m/kn)) bound the step too and are not
    /// included.
    pub fn critical_dt(
        &self,
        bodies: &[Body<D3>],
        materials: &[crate::material::Material],
        fem: &FemState,
    ) -> Result<Real, SimError> {
        let el = self.elasticity()?;
        let mut best = Real::INFINITY;
        for b in bodies.iter().filter(|b| !b.erased) {
            let Some(t) = element(b) else { continue };
            let rho = materials.get(b.material).map(|m| m.density()).unwrap_or(0.0);
            if !(rho > 0.0) {
                continue;
            }
            let x = t.nodes.map(|n| fem.nodes.get(n as usize).map(|n| n.pos).unwrap_or_default());
            let twice = (x[1] - x[0]).cross(&(x[2] - x[0])).norm();
            let longest = (x[1] - x[0]).norm().max((x[2] - x[1]).norm()).max((x[0] - x[2]).norm());
            let h = twice / longest;
            let c = (el.young / (rho * (1.0 - el.nu * el.nu))).sqrt();
            best = best.min(h / c);
        }
        Ok(best)
    }

    /// Kinetic energy of the nodes, Σ ½ m v².
    pub fn kinetic_energy(fem: &FemState) -> Real {
        fem.nodes.iter().map(|n| 0.5 * n.mass * n.vel.norm_squared()).sum()
    }

    /// Stored elastic energy of the membranes, Σ ½ A₀ t S : E.
    pub fn elastic_energy(&self, bodies: &[Body<D3>], fem: &FemState) -> Real {
        let Ok(el) = self.elasticity() else { return 0.0 };
        bodies
            .iter()
            .filter(|b| !b.erased)
            .filter_map(element)
            .filter_map(|t| {
                let x = t.nodes.map(|n| fem.nodes.get(n as usize).map(|n| n.pos).unwrap_or_default());
                t.reference.as_ref().map(|r| r.forces(&x, &el).1)
            })
            .sum()
    }

    /// Gravitational potential of the nodes, −Σ m g·x.
    pub fn potential_energy(&self, fem: &FemState) -> Real {
        let g = Vec3::from(self.gravity);
        -fem.nodes.iter().map(|n| n.mass * g.dot(&n.pos)).sum::<Real>()
    }
}

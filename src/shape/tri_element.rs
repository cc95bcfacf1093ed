//! Membrane triangle (SudoDEM's `TriElement`, Section 3.3): a constant-strain triangle whose
//! corners are three membrane nodes ([`crate::fem::Node`]). It contacts particles as a facet
//! swept by a ball of radius `halfThick` (the degenerate case of the general contact, Sections
//! 4–6); its geometry follows the nodes, which [`crate::engine::FemDriver`] moves.

use crate::bounding_volume::Aabb;
use crate::error::SimError;
use crate::fem::Reference;
use crate::math::{Quat, Real, Vec3, D3};
use crate::shape::{ContactClass, Convex3, Facet, ShapeGeometry, ShapeKind, SupportMap};
use serde::{Deserialize, Serialize};

/// A deformable triangle of three nodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TriElement {
    /// Ids of the three nodes (in the scene's [`crate::fem::FemState`]).
    pub nodes: [u32; 3],
    /// The triangle at the nodes' current positions (vertices relative to the body position, the
    /// centroid; the body's orientation stays the identity).
    facet: Facet,
    /// The nodes' velocities (the velocity of a point of the triangle is their barycentric mean).
    node_vel: [Vec3; 3],
    /// The nodes' masses (for the effective mass of a contact).
    #[serde(default)]
    node_mass: [Real; 3],
    /// `halfThick`: radius of the ball swept over the triangle for contacts (0: a flat triangle).
    pub half_thick: Real,
    /// `surfLoad`: a pressure \[Pa\] on the side the normal points to (force −p A n, shared
    /// equally by the three nodes; it follows the triangle as it turns and stretches).
    pub surf_load: Real,
    /// The reference (stress-free) configuration (`setRefConf`; set at the driver's first step
    /// when missing).
    pub reference: Option<Reference>,
    /// Display colour.
    pub color: [Real; 3],
}

impl TriElement {
    /// A triangle of nodes `nodes` at positions `x`; returns it and its centroid (the body's
    /// position). Degenerate triangles are rejected.
    pub fn new(nodes: [u32; 3], x: &[Vec3; 3], half_thick: Real) -> Result<(TriElement, Vec3), SimError> {
        if nodes[0] == nodes[1] || nodes[1] == nodes[2] || nodes[0] == nodes[2] {
            return Err(SimError::Invalid(format!("TriElement: the three nodes must differ (got {nodes:?})")));
        }
        if !(half_thick >= 0.0 && half_thick.is_finite()) {
            return Err(SimError::range("TriElement.halfThick", half_thick, "must be ≥ 0 and finite"));
        }
        let (facet, c) = Facet::from_world(*x)?;
        Ok((
            TriElement {
                nodes,
                facet,
                node_vel: [Vec3::zeros(); 3],
                node_mass: [0.0; 3],
                half_thick,
                surf_load: 0.0,
                reference: None,
                color: [0.2, 0.5, 0.8],
            },
            c,
        ))
    }
    /// The triangle (vertices relative to the centroid).
    pub fn facet(&self) -> &Facet {
        &self.facet
    }
    /// Place the triangle on its nodes' positions `x` and velocities `v`; returns the new centroid.
    /// A triangle the nodes have collapsed keeps its last shape (an error names it).
    pub fn place(&mut self, x: &[Vec3; 3], v: &[Vec3; 3], m: &[Real; 3]) -> Result<Vec3, SimError> {
        let (mut f, c) = Facet::from_world(*x)?;
        f.color = self.facet.color;
        self.facet = f;
        self.node_vel = *v;
        self.node_mass = *m;
        Ok(c)
    }
    /// Current world positions of the corners, given the body position `pos`.
    pub fn corners(&self, pos: &Vec3) -> [Vec3; 3] {
        self.facet.vertices().map(|v| pos + v)
    }
    /// Velocity and inertia of the material point of the triangle nearest `p`, given the body
    /// position `pos`: the barycentric mean Σ λᵢ vᵢ of the nodes' velocities, and 1/Σ λᵢ²/mᵢ
    /// against a force applied there (a blocked node counts as infinitely heavy; infinite before
    /// the nodes have masses).
    pub fn point_motion(&self, pos: &Vec3, p: &Vec3) -> (Vec3, Real) {
        let l = crate::fem::barycentric_clamped(&self.corners(pos), p);
        let v = self.node_vel[0] * l[0] + self.node_vel[1] * l[1] + self.node_vel[2] * l[2];
        let inv: Real = l.iter().zip(&self.node_mass).map(|(li, m)| if *m > 0.0 { li * li / m } else { 0.0 }).sum();
        (v, if inv > 0.0 { 1.0 / inv } else { Real::INFINITY })
    }
    /// Mean of the nodes' velocities (the body's velocity).
    pub fn mean_velocity(&self) -> Vec3 {
        (self.node_vel[0] + self.node_vel[1] + self.node_vel[2]) / 3.0
    }
    /// Current area.
    pub fn area(&self) -> Real {
        self.facet.area()
    }
    /// Current unit normal (v1 − v0) × (v2 − v0) normalised.
    pub fn normal(&self) -> Vec3 {
        self.facet.normal()
    }
}

impl ShapeGeometry<D3> for TriElement {
    fn kind(&self) -> ShapeKind {
        ShapeKind::TriElement
    }
    /// A flat kernel swept by `halfThick`: GJK/EPA against particles, as a facet.
    fn contact_class(&self) -> ContactClass {
        ContactClass::SweptKernel
    }
    fn aabb(&self, pos: &Vec3, ori: &Quat) -> Aabb<D3> {
        let b = self.facet.aabb(pos, ori);
        let r = Vec3::repeat(self.half_thick);
        Aabb { min: b.min - r, max: b.max + r }
    }
    fn bounding_radius(&self) -> Option<Real> {
        Some(self.facet.bounding_radius() + self.half_thick)
    }
    /// As a facet's: the size of the triangle (the contact takes the particle's radius).
    fn equivalent_radius(&self) -> Option<Real> {
        Some(self.facet.bounding_radius())
    }
    fn smallest_half_length(&self) -> Real {
        self.half_thick
    }
    fn deforms(&self) -> bool {
        true
    }
}

impl SupportMap<D3> for TriElement {
    #[inline]
    fn kernel_support(&self, v: &Vec3) -> Vec3 {
        self.facet.support(v)
    }
    fn sweep_radius(&self) -> Real {
        self.half_thick
    }
}

impl Convex3 for TriElement {}

//! Contact functors: geometry (`Ig2_*`), physics (`Ip2_*`) and laws (`Law2_*`).
//! The physics of a pair is computed once when the contact forms ([`PhysFunctor::make`]);
//! the law ([`linear::apply`]) runs every step.

pub mod linear;

use crate::interaction::{ContactPhys, RollingParams};
use crate::material::{Material, MaterialKind};
use crate::math::{Dim, Real};
use crate::shape::ShapeKind;
use serde::{Deserialize, Serialize};

/// Geometry functors: each handles one pair of shape kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GeomFunctor {
    /// `Ig2_Sphere_Sphere_ScGeom` (also `...ScGeom6D`).
    SphereSphere,
    /// `Ig2_Wall_Sphere_ScGeom`.
    WallSphere,
    /// `Ig2_Disk_Disk_ScGeom` (2D).
    DiskDisk,
    /// `Ig2_Wall_Disk_ScGeom` (2D).
    WallDisk,
}

impl GeomFunctor {
    /// Shape kinds (body 1, body 2) the functor handles.
    pub fn kinds(self) -> (ShapeKind, ShapeKind) {
        match self {
            GeomFunctor::SphereSphere => (ShapeKind::Sphere, ShapeKind::Sphere),
            GeomFunctor::WallSphere => (ShapeKind::Wall, ShapeKind::Sphere),
            GeomFunctor::DiskDisk => (ShapeKind::Disk, ShapeKind::Disk),
            GeomFunctor::WallDisk => (ShapeKind::Wall, ShapeKind::Disk),
        }
    }
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            GeomFunctor::SphereSphere => "Ig2_Sphere_Sphere_ScGeom",
            GeomFunctor::WallSphere => "Ig2_Wall_Sphere_ScGeom",
            GeomFunctor::DiskDisk => "Ig2_Disk_Disk_ScGeom",
            GeomFunctor::WallDisk => "Ig2_Wall_Disk_ScGeom",
        }
    }
    /// The functor a pair of kinds needs (for error messages).
    pub fn for_kinds(a: ShapeKind, b: ShapeKind) -> Option<GeomFunctor> {
        use ShapeKind::*;
        match (a, b) {
            (Sphere, Sphere) => Some(GeomFunctor::SphereSphere),
            (Wall, Sphere) | (Sphere, Wall) => Some(GeomFunctor::WallSphere),
            (Disk, Disk) => Some(GeomFunctor::DiskDisk),
            (Wall, Disk) | (Disk, Wall) => Some(GeomFunctor::WallDisk),
            _ => None,
        }
    }
}

/// Physics functors: contact parameters from the two materials.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PhysFunctor {
    /// `Ip2_FrictMat_FrictMat_FrictPhys`: kn = 2 E1R1 E2R2/(E1R1 + E2R2), ks likewise with E·ν.
    Frict,
    /// `Ip2_RolFrictMat_RolFrictMat_RolFrictPhys`: kn, ks harmonic means of Kn, Ks; Eq. (5) parameters.
    RolFrict,
}

/// Harmonic mean 2ab/(a+b) (0 when both are 0): the stiffness of two springs in series, doubled.
#[inline]
pub fn harmonic(a: Real, b: Real) -> Real {
    if a + b > 0.0 {
        2.0 * a * b / (a + b)
    } else {
        0.0
    }
}

impl PhysFunctor {
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            PhysFunctor::Frict => "Ip2_FrictMat_FrictMat_FrictPhys",
            PhysFunctor::RolFrict => "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
        }
    }
    /// Can it handle these two materials?
    pub fn accepts(self, a: MaterialKind, b: MaterialKind) -> bool {
        match self {
            PhysFunctor::Frict => true,
            PhysFunctor::RolFrict => a == MaterialKind::RolFrict && b == MaterialKind::RolFrict,
        }
    }
    /// Contact physics of materials `m1`, `m2` for bodies of radii `radii` (Sections 2.2–2.3:
    /// stiffnesses as harmonic means, the smaller friction angle, the larger damping ratio).
    pub fn make<D: Dim>(self, m1: &Material, m2: &Material, radii: [Real; 2]) -> ContactPhys<D> {
        let (f1, f2) = (m1.frict(), m2.frict());
        let tan_phi = f1.friction_angle.min(f2.friction_angle).tan();
        let betan = f1.betan.max(f2.betan);
        let betas = f1.betas.max(f2.betas);
        match (self, m1, m2) {
            (PhysFunctor::RolFrict, Material::RolFrict(a), Material::RolFrict(b)) => {
                let kn = harmonic(a.kn, b.kn);
                let ks = harmonic(a.ks, b.ks);
                let (r1, r2) = (radii[0], radii[1]);
                let r = r1.min(r2);
                let beta_r = a.alpha_kr.min(b.alpha_kr);
                let beta_t = a.alpha_ktw.min(b.alpha_ktw);
                let xi = a.eta_roll.min(b.eta_roll);
                let eta_t = a.eta_twist.min(b.eta_twist);
                let rolling = RollingParams {
                    kr: 0.25 * beta_r * beta_r * kn * r1 * r2,
                    ktw: 0.5 * beta_t * beta_t * ks * r1 * r2,
                    roll_cap: if xi >= 0.0 { Some(0.25 * xi * beta_r * r) } else { None },
                    twist_cap: if eta_t >= 0.0 { eta_t * r } else { 0.65 * beta_t * tan_phi * r },
                };
                ContactPhys::new(kn, ks, tan_phi, betan, betas, Some(rolling), radii)
            }
            _ => {
                let (e1r1, e2r2) = (f1.young * radii[0], f2.young * radii[1]);
                let kn = harmonic(e1r1, e2r2);
                let ks = harmonic(e1r1 * f1.poisson, e2r2 * f2.poisson);
                ContactPhys::new(kn, ks, tan_phi, betan, betas, None, radii)
            }
        }
    }
}

/// Contact laws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LawFunctor {
    /// `Law2_ScGeom_FrictPhys_CundallStrack`: linear spring, Coulomb friction, viscous damping.
    CundallStrack,
    /// `RollingResistanceLaw`: as above plus, when `use_rolling_resistance`, Eq. (5).
    RollingResistance {
        /// Apply the rolling/twisting moments.
        use_rolling_resistance: bool,
    },
}

impl LawFunctor {
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            LawFunctor::CundallStrack => "Law2_ScGeom_FrictPhys_CundallStrack",
            LawFunctor::RollingResistance { .. } => "RollingResistanceLaw",
        }
    }
    /// Whether the rolling/twisting moments are applied.
    pub fn rolling(self) -> bool {
        matches!(self, LawFunctor::RollingResistance { use_rolling_resistance: true })
    }
}

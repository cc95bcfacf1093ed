//! Contact functors: geometry (`Ig2_*`), physics (`Ip2_*`) and laws (`Law2_*`).
//! The physics of a pair is computed once when the contact forms ([`PhysFunctor::make`]);
//! the law ([`linear::apply`]) runs every step.

pub mod elliptic;
pub mod hertz;
pub mod linear;

use crate::contact::Algorithm;
use crate::interaction::{ContactPhys, RollingParams};
use crate::material::{Material, MaterialKind};
use crate::math::Real;
use crate::shape::ShapeKind;
use crate::space::Space;
use hertz::{HertzState, MindlinParams};
use serde::{Deserialize, Serialize};

/// Geometry functors: each handles some pairs of shape kinds.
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
    /// `Ig2_Superquadrics_Superquadrics_SuperquadricsGeom`: a superellipsoid with a
    /// superellipsoid, a poly-superellipsoid or a sphere.
    Superquadrics(Algorithm),
    /// `Ig2_Wall_Superquadrics_SuperquadricsGeom`.
    WallSuperquadrics,
    /// `Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom`: a poly-superellipsoid
    /// with a poly-superellipsoid, a superellipsoid or a sphere.
    PolySuperellipsoid(Algorithm),
    /// `Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom`.
    WallPolySuperellipsoid,
    /// `Ig2_GJKParticle_GJKParticle_GJKParticleGeom`: a GJK particle or a capsule with a GJK
    /// particle, a capsule, a sphere, a superellipsoid or a poly-superellipsoid (GJK on the
    /// kernels, Eq. 30).
    GjkParticle,
    /// `Ig2_Wall_GJKParticle_GJKParticleGeom` (GJK particles and capsules).
    WallGjkParticle,
    /// `Ig2_Facet_GJKParticle_GJKParticleGeom` (GJK particles and capsules).
    FacetGjkParticle,
    /// `Ig2_Facet_Sphere_ScGeom` (also `...ScGeom6D`).
    FacetSphere,
    /// `Ig2_Facet_Superquadrics_SuperquadricsGeom`.
    FacetSuperquadrics,
    /// `Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom`.
    FacetPolySuperellipsoid,
    /// `Ig2_Superellipse_Superellipse_SuperellipseGeom` (2D): a superellipse with a superellipse
    /// or a disk, by the one-parameter PCN ([`crate::contact::pcn2d`]).
    Superellipse,
    /// `Ig2_Wall_Superellipse_SuperellipseGeom` (2D).
    WallSuperellipse,
    /// `Ig2_Fwall_Disk_ScGeom` (2D): a finite wall with a disk.
    FwallDisk,
    /// `Ig2_Fwall_Superellipse_SuperellipseGeom` (2D): a finite wall with a superellipse.
    FwallSuperellipse,
    /// `Ig2_TriElement_Sphere_ScGeom`: a membrane triangle with a sphere.
    TriElementSphere,
    /// `Ig2_TriElement_PolySuperellipsoid_ScGeom`.
    TriElementPolySuperellipsoid,
    /// `Ig2_TriElement_Superquadrics_ScGeom` (an extension: SudoDEM lists the other three).
    TriElementSuperquadrics,
    /// `Ig2_TriElement_GJKParticle_ScGeom` (GJK particles and capsules).
    TriElementGjkParticle,
}

/// Shapes with a smooth support map (solved by PCN/GJK/hybrid among each other).
fn smooth(k: ShapeKind) -> bool {
    matches!(k, ShapeKind::Sphere | ShapeKind::Superellipsoid | ShapeKind::PolySuperellipsoid)
}

/// Particles made of a kernel swept by a ball that the GJK particle functors take: GJK particles
/// and capsules (Section 5, Eq. 30).
fn swept(k: ShapeKind) -> bool {
    matches!(k, ShapeKind::GjkParticle | ShapeKind::Capsule)
}

impl GeomFunctor {
    /// Does the functor handle this (unordered) pair of shape kinds?
    pub fn handles(self, a: ShapeKind, b: ShapeKind) -> bool {
        use ShapeKind::*;
        let either = |x: ShapeKind, y: ShapeKind| (a, b) == (x, y) || (a, b) == (y, x);
        match self {
            GeomFunctor::SphereSphere => either(Sphere, Sphere),
            GeomFunctor::WallSphere => either(Wall, Sphere),
            GeomFunctor::DiskDisk => either(Disk, Disk),
            GeomFunctor::WallDisk => either(Wall, Disk),
            GeomFunctor::Superquadrics(_) => smooth(a) && smooth(b) && (a == Superellipsoid || b == Superellipsoid),
            GeomFunctor::WallSuperquadrics => either(Wall, Superellipsoid),
            GeomFunctor::PolySuperellipsoid(_) => {
                smooth(a) && smooth(b) && (a == PolySuperellipsoid || b == PolySuperellipsoid)
            }
            GeomFunctor::WallPolySuperellipsoid => either(Wall, PolySuperellipsoid),
            GeomFunctor::GjkParticle => (smooth(a) || swept(a)) && (smooth(b) || swept(b)) && (swept(a) || swept(b)),
            GeomFunctor::WallGjkParticle => either(Wall, GjkParticle) || either(Wall, Capsule),
            GeomFunctor::FacetGjkParticle => either(Facet, GjkParticle) || either(Facet, Capsule),
            GeomFunctor::FacetSphere => either(Facet, Sphere),
            GeomFunctor::FacetSuperquadrics => either(Facet, Superellipsoid),
            GeomFunctor::FacetPolySuperellipsoid => either(Facet, PolySuperellipsoid),
            GeomFunctor::Superellipse => either(Superellipse, Superellipse) || either(Superellipse, Disk),
            GeomFunctor::WallSuperellipse => either(Wall, Superellipse),
            GeomFunctor::FwallDisk => either(Fwall, Disk),
            GeomFunctor::FwallSuperellipse => either(Fwall, Superellipse),
            GeomFunctor::TriElementSphere => either(TriElement, Sphere),
            GeomFunctor::TriElementPolySuperellipsoid => either(TriElement, PolySuperellipsoid),
            GeomFunctor::TriElementSuperquadrics => either(TriElement, Superellipsoid),
            GeomFunctor::TriElementGjkParticle => either(TriElement, GjkParticle) || either(TriElement, Capsule),
        }
    }
    /// The algorithm of the iterative functors (hybrid for the others, unused).
    pub fn algorithm(self) -> Algorithm {
        match self {
            GeomFunctor::Superquadrics(a) | GeomFunctor::PolySuperellipsoid(a) => a,
            _ => Algorithm::Hybrid,
        }
    }
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            GeomFunctor::SphereSphere => "Ig2_Sphere_Sphere_ScGeom",
            GeomFunctor::WallSphere => "Ig2_Wall_Sphere_ScGeom",
            GeomFunctor::DiskDisk => "Ig2_Disk_Disk_ScGeom",
            GeomFunctor::WallDisk => "Ig2_Wall_Disk_ScGeom",
            GeomFunctor::Superquadrics(_) => "Ig2_Superquadrics_Superquadrics_SuperquadricsGeom",
            GeomFunctor::WallSuperquadrics => "Ig2_Wall_Superquadrics_SuperquadricsGeom",
            GeomFunctor::PolySuperellipsoid(_) => "Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom",
            GeomFunctor::WallPolySuperellipsoid => "Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom",
            GeomFunctor::GjkParticle => "Ig2_GJKParticle_GJKParticle_GJKParticleGeom",
            GeomFunctor::WallGjkParticle => "Ig2_Wall_GJKParticle_GJKParticleGeom",
            GeomFunctor::FacetGjkParticle => "Ig2_Facet_GJKParticle_GJKParticleGeom",
            GeomFunctor::FacetSphere => "Ig2_Facet_Sphere_ScGeom",
            GeomFunctor::FacetSuperquadrics => "Ig2_Facet_Superquadrics_SuperquadricsGeom",
            GeomFunctor::FacetPolySuperellipsoid => "Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom",
            GeomFunctor::Superellipse => "Ig2_Superellipse_Superellipse_SuperellipseGeom",
            GeomFunctor::WallSuperellipse => "Ig2_Wall_Superellipse_SuperellipseGeom",
            GeomFunctor::FwallDisk => "Ig2_Fwall_Disk_ScGeom",
            GeomFunctor::FwallSuperellipse => "Ig2_Fwall_Superellipse_SuperellipseGeom",
            GeomFunctor::TriElementSphere => "Ig2_TriElement_Sphere_ScGeom",
            GeomFunctor::TriElementPolySuperellipsoid => "Ig2_TriElement_PolySuperellipsoid_ScGeom",
            GeomFunctor::TriElementSuperquadrics => "Ig2_TriElement_Superquadrics_ScGeom",
            GeomFunctor::TriElementGjkParticle => "Ig2_TriElement_GJKParticle_ScGeom",
        }
    }
    /// Every geometry functor (the iterative ones with the hybrid algorithm).
    pub const ALL: [GeomFunctor; 22] = [
        GeomFunctor::SphereSphere,
        GeomFunctor::WallSphere,
        GeomFunctor::DiskDisk,
        GeomFunctor::WallDisk,
        GeomFunctor::PolySuperellipsoid(Algorithm::Hybrid),
        GeomFunctor::Superquadrics(Algorithm::Hybrid),
        GeomFunctor::WallSuperquadrics,
        GeomFunctor::WallPolySuperellipsoid,
        GeomFunctor::GjkParticle,
        GeomFunctor::WallGjkParticle,
        GeomFunctor::FacetGjkParticle,
        GeomFunctor::FacetSphere,
        GeomFunctor::FacetSuperquadrics,
        GeomFunctor::FacetPolySuperellipsoid,
        GeomFunctor::Superellipse,
        GeomFunctor::WallSuperellipse,
        GeomFunctor::FwallDisk,
        GeomFunctor::FwallSuperellipse,
        GeomFunctor::TriElementSphere,
        GeomFunctor::TriElementPolySuperellipsoid,
        GeomFunctor::TriElementSuperquadrics,
        GeomFunctor::TriElementGjkParticle,
    ];
    /// The functor a pair of kinds needs (for error messages).
    pub fn for_kinds(a: ShapeKind, b: ShapeKind) -> Option<GeomFunctor> {
        Self::ALL.into_iter().find(|g| g.handles(a, b))
    }
}

/// Which shapes' Hertz–Mindlin physics functor (they differ in name and accepted materials).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HertzFamily {
    /// `Ip2_FrictMat_FrictMat_MindlinPhys` (YADE's name; spheres, disks, and any shape with a
    /// `FrictMat`-family material).
    Frict,
    /// `Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys`.
    Superquadrics,
    /// `Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys`.
    PolySuperellipsoid,
    /// `Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys`.
    GjkParticle,
    /// `Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys` (2D).
    Superellipse,
}

/// Physics functors: contact parameters from the two materials.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PhysFunctor {
    /// `Ip2_FrictMat_FrictMat_FrictPhys`: kn = 2 k1 k2/(k1 + k2) with k = E·R of each side (YADE),
    /// or its `Kn` when the material was given one (SudoDEM2D's `FrictMat(Kn, Ks)`); ks likewise
    /// with E·R·ν or `Ks`.
    Frict,
    /// `Ip2_RolFrictMat_RolFrictMat_RolFrictPhys`: kn, ks harmonic means of Kn, Ks; Eq. (5) parameters.
    RolFrict,
    /// `Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys`: as [`PhysFunctor::PolySuperellipsoid`].
    Superquadrics,
    /// `Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys`: kn, ks harmonic
    /// means of the materials' Kn, Ks (any materials with explicit stiffnesses); against a wall,
    /// the wall's Kn, Ks and friction angle unmixed (as SudoDEM does for its walls).
    PolySuperellipsoid,
    /// `Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys`: as [`PhysFunctor::PolySuperellipsoid`]
    /// (walls and facets unmixed).
    GjkParticle,
    /// `Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys` (2D): as
    /// [`PhysFunctor::PolySuperellipsoid`].
    Superellipse,
    /// Hertz–Mindlin (Eq. 4, [`hertz`]): elastic constants from the materials' `young` and
    /// `poisson` (`G`, `nu` of the `...Mat2` materials), the smaller friction angle, damping and
    /// rolling from the parameters.
    HertzMindlin(HertzFamily, MindlinParams),
    /// `Ip2_RolFrictMat_{PolySuperellipsoidMat,SuperquadricsMat,GJKParticleMat}_FrictPhys`: a
    /// membrane triangle's `RolFrictMat` with a particle's material: kn, ks the harmonic means of
    /// the two materials' Kn, Ks; the friction angle the functor's `frictAngle` when given (not
    /// NaN), else the smaller of the two.
    Membrane(MaterialKind, Real),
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
            PhysFunctor::Superquadrics => "Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys",
            PhysFunctor::PolySuperellipsoid => "Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys",
            PhysFunctor::GjkParticle => "Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys",
            PhysFunctor::Superellipse => "Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys",
            PhysFunctor::HertzMindlin(f, _) => match f {
                HertzFamily::Frict => "Ip2_FrictMat_FrictMat_MindlinPhys",
                HertzFamily::Superquadrics => "Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys",
                HertzFamily::PolySuperellipsoid => "Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys",
                HertzFamily::GjkParticle => "Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys",
                HertzFamily::Superellipse => "Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys",
            },
            PhysFunctor::Membrane(k, _) => match k {
                MaterialKind::Superquadrics => "Ip2_RolFrictMat_SuperquadricsMat_FrictPhys",
                MaterialKind::GjkParticle => "Ip2_RolFrictMat_GJKParticleMat_FrictPhys",
                _ => "Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys",
            },
        }
    }
    /// Specificity rank when several functors accept a pair of materials (lower first).
    pub fn rank(self) -> u8 {
        match self {
            PhysFunctor::RolFrict | PhysFunctor::Membrane(..) => 0,
            PhysFunctor::HertzMindlin(HertzFamily::Frict, _) => 2,
            PhysFunctor::HertzMindlin(..) => 1,
            PhysFunctor::PolySuperellipsoid => 3,
            PhysFunctor::Superquadrics => 4,
            PhysFunctor::GjkParticle | PhysFunctor::Superellipse => 5,
            PhysFunctor::Frict => 6,
        }
    }
    /// Is it a Hertz–Mindlin functor?
    pub fn is_hertz(self) -> bool {
        matches!(self, PhysFunctor::HertzMindlin(..))
    }
    /// Can it handle these two materials?
    pub fn accepts(self, a: MaterialKind, b: MaterialKind) -> bool {
        match self {
            PhysFunctor::HertzMindlin(HertzFamily::Frict, _) => {
                let k = |m: MaterialKind| matches!(m, MaterialKind::Frict | MaterialKind::RolFrict) || m.is_elastic();
                k(a) && k(b)
            }
            PhysFunctor::HertzMindlin(..) => {
                let k = |m: MaterialKind| m == MaterialKind::Frict || m.is_elastic();
                k(a) && k(b) && (a.is_elastic() || b.is_elastic())
            }
            PhysFunctor::Frict => true,
            PhysFunctor::RolFrict => a == MaterialKind::RolFrict && b == MaterialKind::RolFrict,
            PhysFunctor::Membrane(k, _) => {
                (a, b) == (MaterialKind::RolFrict, k) || (a, b) == (k, MaterialKind::RolFrict)
            }
            PhysFunctor::Superquadrics
            | PhysFunctor::PolySuperellipsoid
            | PhysFunctor::GjkParticle
            | PhysFunctor::Superellipse => {
                let k = |m: MaterialKind| m != MaterialKind::Frict;
                k(a) && k(b)
            }
        }
    }
    /// Contact physics of materials `m1`, `m2` for bodies of radii `radii` (Sections 2.2–2.3:
    /// stiffnesses as harmonic means, the smaller friction angle, the larger damping ratio).
    /// `wall_first`: body 1 is a wall (used unmixed by the superquadric functors).
    ///
    /// For a Hertz–Mindlin functor, `curvatures` are the relative curvatures `(A, B)` of the
    /// contact ([`crate::contact::curvature`]) and `varying` says whether they follow the contact
    /// point.
    #[allow(clippy::too_many_arguments)]
    pub fn make<D: Space>(
        self,
        m1: &Material,
        m2: &Material,
        radii: [Real; 2],
        wall_first: bool,
        curvatures: (Real, Real),
        varying: bool,
    ) -> ContactPhys<D> {
        let (f1, f2) = (m1.frict(), m2.frict());
        let tan_phi = f1.friction_angle.min(f2.friction_angle).tan();
        let betan = f1.betan.max(f2.betan);
        let betas = f1.betas.max(f2.betas);
        if let PhysFunctor::HertzMindlin(_, mp) = self {
            let el = elliptic::PairElasticity::new(f1.young, f1.poisson, f2.young, f2.poisson);
            let c = hertz::coefficients(&el, curvatures.0, curvatures.1, None);
            let r_mean = if wall_first { radii[1] } else { 0.5 * (radii[0] + radii[1]) };
            let rolling = (mp.krot > 0.0 || mp.ktwist > 0.0).then(|| RollingParams {
                kr: mp.krot,
                ktw: mp.ktwist,
                roll_cap: (mp.eta > 0.0).then_some(mp.eta * r_mean),
                twist_cap: Real::MAX,
            });
            let mut p = ContactPhys::new(
                0.0,
                0.0,
                tan_phi,
                mp.betan.unwrap_or(betan),
                mp.betas.unwrap_or(betas),
                rolling,
                radii,
            );
            p.hertz = Some(Box::new(HertzState::new(el, c, varying)));
            return p;
        }
        if let PhysFunctor::Membrane(_, phi) = self {
            let ((kn1, ks1), (kn2, ks2)) = (m1.stiffness().unwrap_or((0.0, 0.0)), m2.stiffness().unwrap_or((0.0, 0.0)));
            let tan = if phi.is_nan() { tan_phi } else { phi.tan() };
            return ContactPhys::new(harmonic(kn1, kn2), harmonic(ks1, ks2), tan, betan, betas, None, radii);
        }
        if matches!(
            self,
            PhysFunctor::Superquadrics
                | PhysFunctor::PolySuperellipsoid
                | PhysFunctor::GjkParticle
                | PhysFunctor::Superellipse
        ) {
            let ((kn1, ks1), (kn2, ks2)) = (m1.stiffness().unwrap_or((0.0, 0.0)), m2.stiffness().unwrap_or((0.0, 0.0)));
            return if wall_first {
                ContactPhys::new(kn1, ks1, f1.friction_angle.tan(), betan, betas, None, radii)
            } else {
                ContactPhys::new(harmonic(kn1, kn2), harmonic(ks1, ks2), tan_phi, betan, betas, None, radii)
            };
        }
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
                // Each side's spring: its explicit Kn, Ks (a FrictMat given them) or E·R, E·R·ν.
                let side = |m: &Material, f: &crate::material::FrictMat, r: Real| match m {
                    Material::FrictKnKs(k) => (k.kn, k.ks),
                    _ => (f.young * r, f.young * r * f.poisson),
                };
                let ((kn1, ks1), (kn2, ks2)) = (side(m1, f1, radii[0]), side(m2, f2, radii[1]));
                ContactPhys::new(harmonic(kn1, kn2), harmonic(ks1, ks2), tan_phi, betan, betas, None, radii)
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
    /// `SuperquadricsLaw`: the linear law of Eq. (3) with Coulomb friction and viscous damping
    /// (as `CundallStrack`), on the PCN/GJK contact geometry.
    Superquadrics,
    /// `PolySuperellipsoidLaw`: the same law for poly-superellipsoids.
    PolySuperellipsoid,
    /// `GJKParticleLaw`: the same law for GJK particles.
    GjkParticle,
    /// `Law2_ScGeom_MindlinPhys_Mindlin`: the Hertz–Mindlin law ([`hertz`]); with
    /// `include_moment`, the rolling and twisting moments of `krot`, `ktwist`.
    Mindlin {
        /// Apply the rolling/twisting moments (`includeMoment`).
        include_moment: bool,
    },
    /// `SuperquadricsLaw2`: the Hertz–Mindlin law on the superellipsoid contact geometry.
    Superquadrics2,
    /// `PolySuperellipsoidLaw2`: the same for poly-superellipsoids.
    PolySuperellipsoid2,
    /// `GJKParticleLaw2`: the same for GJK particles.
    GjkParticle2,
    /// `SuperellipseLaw` (2D): the linear law on the superellipse contact geometry.
    Superellipse,
    /// `SuperellipseLaw2` (2D): the Hertz–Mindlin law on the superellipse contact geometry.
    Superellipse2,
}

impl LawFunctor {
    /// SudoDEM's class name.
    pub fn name(self) -> &'static str {
        match self {
            LawFunctor::CundallStrack => "Law2_ScGeom_FrictPhys_CundallStrack",
            LawFunctor::RollingResistance { .. } => "RollingResistanceLaw",
            LawFunctor::Superquadrics => "SuperquadricsLaw",
            LawFunctor::PolySuperellipsoid => "PolySuperellipsoidLaw",
            LawFunctor::GjkParticle => "GJKParticleLaw",
            LawFunctor::Mindlin { .. } => "Law2_ScGeom_MindlinPhys_Mindlin",
            LawFunctor::Superquadrics2 => "SuperquadricsLaw2",
            LawFunctor::PolySuperellipsoid2 => "PolySuperellipsoidLaw2",
            LawFunctor::GjkParticle2 => "GJKParticleLaw2",
            LawFunctor::Superellipse => "SuperellipseLaw",
            LawFunctor::Superellipse2 => "SuperellipseLaw2",
        }
    }
    /// Whether the rolling/twisting moments are applied.
    pub fn rolling(self) -> bool {
        matches!(
            self,
            LawFunctor::RollingResistance { use_rolling_resistance: true }
                | LawFunctor::Mindlin { include_moment: true }
        )
    }
    /// Is it a Hertz–Mindlin law (for contacts made by a Hertz–Mindlin physics functor)?
    pub fn is_hertz(self) -> bool {
        matches!(
            self,
            LawFunctor::Mindlin { .. }
                | LawFunctor::Superquadrics2
                | LawFunctor::PolySuperellipsoid2
                | LawFunctor::GjkParticle2
                | LawFunctor::Superellipse2
        )
    }
}

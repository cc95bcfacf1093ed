//! Materials: the per-body parameters from which contact physics is derived.

use crate::error::{check_nonneg, check_positive, SimError};
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Elastic–frictional material (YADE/SudoDEM `FrictMat`): stiffness from the Young's
/// modulus and the contact radii, `ks/kn` from `poisson`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrictMat {
    /// Young's modulus \[Pa\]; with `Ip2_FrictMat_FrictMat_FrictPhys`, kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2).
    pub young: Real,
    /// Ratio ks/kn (YADE's "poisson").
    pub poisson: Real,
    /// Friction angle φ \[rad\]; μ = tan φ.
    pub friction_angle: Real,
    /// Density \[kg/m³\].
    pub density: Real,
    /// Normal viscous damping ratio βn of Eq. (2b) (an extra of sudodem; 0 = off).
    pub betan: Real,
    /// Tangential viscous damping ratio βs of Eq. (2b) (0 = off).
    pub betas: Real,
}

impl Default for FrictMat {
    fn default() -> Self {
        FrictMat { young: 1e9, poisson: 0.25, friction_angle: 0.5, density: 1000.0, betan: 0.0, betas: 0.0 }
    }
}

/// Material with explicit stiffnesses and rolling/twisting resistance (`RolFrictMat`).
///
/// Mapping to Eq. (5) of the paper (β: shape parameter, ξ: asperity-crushing parameter):
/// - `alphaKr` = β of the rolling stiffness: kr = 0.25 β² kn r1 r2;
/// - `alphaKtw` = β of the twisting stiffness: ktw = 0.5 β² kt r1 r2;
/// - `etaRoll` = ξ: |Mr| ≤ 0.25 ξ β fn r (negative: no cap, purely elastic rolling);
/// - `etaTwist` < 0: |Mt| ≤ 0.65 β μ fn r as Eq. (5b); ≥ 0: |Mt| ≤ etaTwist · fn · r.
///
/// r1, r2 are the radii of the two bodies (a wall takes the particle's radius), r the smaller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RolFrictMat {
    /// The FrictMat part (young, poisson, friction angle, density, viscous ratios).
    pub frict: FrictMat,
    /// Normal stiffness Kn \[N/m\].
    pub kn: Real,
    /// Tangential stiffness Ks \[N/m\].
    pub ks: Real,
    /// β of the rolling stiffness (Eq. 5a).
    pub alpha_kr: Real,
    /// β of the twisting stiffness (Eq. 5b).
    pub alpha_ktw: Real,
    /// ξ of the rolling cap (Eq. 5a); negative: uncapped.
    pub eta_roll: Real,
    /// Twisting cap factor; negative: Eq. (5b)'s 0.65 β μ.
    pub eta_twist: Real,
}

impl Default for RolFrictMat {
    fn default() -> Self {
        RolFrictMat {
            frict: FrictMat::default(),
            kn: 1e7,
            ks: 1e7,
            alpha_kr: 2.0,
            alpha_ktw: 2.0,
            eta_roll: -1.0,
            eta_twist: -1.0,
        }
    }
}

/// Material with explicit normal and tangential stiffnesses, SudoDEM's `SuperquadricsMat` and
/// `PolySuperellipsoidMat`, `GJKParticleMat` (`Kn, Ks, frictionAngle, betan, betas, density`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnKsMat {
    /// Friction angle, density and viscous ratios (`young`, `poisson` unused).
    pub frict: FrictMat,
    /// Normal stiffness Kn \[N/m\].
    pub kn: Real,
    /// Tangential stiffness Ks \[N/m\].
    pub ks: Real,
}

impl Default for KnKsMat {
    fn default() -> Self {
        KnKsMat { frict: FrictMat::default(), kn: 1e8, ks: 1e5 }
    }
}

/// A material of the scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Material {
    /// `FrictMat`.
    Frict(FrictMat),
    /// `RolFrictMat`.
    RolFrict(RolFrictMat),
    /// `SuperquadricsMat`.
    Superquadrics(KnKsMat),
    /// `PolySuperellipsoidMat`.
    PolySuperellipsoid(KnKsMat),
    /// `GJKParticleMat`.
    GjkParticle(KnKsMat),
    /// `SuperellipseMat` (2D superellipses; SudoDEM2D's name).
    Superellipse(KnKsMat),
    /// `SuperquadricsMat2`, `PolySuperellipsoidMat2`, `GJKParticleMat2`: a [`KnKsMat`] whose
    /// `young` and `poisson` are the elastic constants of the Hertz–Mindlin law (`G`, `nu` in
    /// Python: `young = 2 G (1 + nu)`); the kind says which class.
    Elastic(MaterialKind, KnKsMat),
    /// `FrictMat` given explicit stiffnesses `Kn`, `Ks` (SudoDEM2D's `FrictMat`, an `ElastMat`
    /// with `Kn = 1e5`, `Ks = 0.7e5` by default); kind [`MaterialKind::Frict`].
    FrictKnKs(KnKsMat),
}

/// Material kind tag used by the physics dispatch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MaterialKind {
    /// `FrictMat`.
    Frict,
    /// `RolFrictMat`.
    RolFrict,
    /// `SuperquadricsMat`.
    Superquadrics,
    /// `PolySuperellipsoidMat`.
    PolySuperellipsoid,
    /// `GJKParticleMat`.
    GjkParticle,
    /// `SuperellipseMat` (2D).
    Superellipse,
    /// `SuperquadricsMat2` (Hertz–Mindlin superellipsoids).
    Superquadrics2,
    /// `PolySuperellipsoidMat2` (Hertz–Mindlin poly-superellipsoids).
    PolySuperellipsoid2,
    /// `GJKParticleMat2` (Hertz–Mindlin GJK particles).
    GjkParticle2,
    /// `SuperellipseMat2` (Hertz–Mindlin 2D superellipses).
    Superellipse2,
}

impl MaterialKind {
    /// SudoDEM class name.
    pub fn name(self) -> &'static str {
        match self {
            MaterialKind::Frict => "FrictMat",
            MaterialKind::RolFrict => "RolFrictMat",
            MaterialKind::Superquadrics => "SuperquadricsMat",
            MaterialKind::PolySuperellipsoid => "PolySuperellipsoidMat",
            MaterialKind::GjkParticle => "GJKParticleMat",
            MaterialKind::Superellipse => "SuperellipseMat",
            MaterialKind::Superquadrics2 => "SuperquadricsMat2",
            MaterialKind::PolySuperellipsoid2 => "PolySuperellipsoidMat2",
            MaterialKind::GjkParticle2 => "GJKParticleMat2",
            MaterialKind::Superellipse2 => "SuperellipseMat2",
        }
    }
    /// A material for the Hertz–Mindlin law of non-spherical shapes (`...Mat2`)?
    pub fn is_elastic(self) -> bool {
        matches!(
            self,
            MaterialKind::Superquadrics2
                | MaterialKind::PolySuperellipsoid2
                | MaterialKind::GjkParticle2
                | MaterialKind::Superellipse2
        )
    }
}

impl Material {
    /// The kind tag.
    pub fn kind(&self) -> MaterialKind {
        match self {
            Material::Frict(_) | Material::FrictKnKs(_) => MaterialKind::Frict,
            Material::RolFrict(_) => MaterialKind::RolFrict,
            Material::Superquadrics(_) => MaterialKind::Superquadrics,
            Material::PolySuperellipsoid(_) => MaterialKind::PolySuperellipsoid,
            Material::GjkParticle(_) => MaterialKind::GjkParticle,
            Material::Superellipse(_) => MaterialKind::Superellipse,
            Material::Elastic(k, _) => *k,
        }
    }
    /// The FrictMat part every material here has.
    pub fn frict(&self) -> &FrictMat {
        match self {
            Material::Frict(f) => f,
            Material::RolFrict(r) => &r.frict,
            Material::Superquadrics(k)
            | Material::PolySuperellipsoid(k)
            | Material::GjkParticle(k)
            | Material::Superellipse(k)
            | Material::FrictKnKs(k)
            | Material::Elastic(_, k) => &k.frict,
        }
    }
    /// Mutable FrictMat part.
    pub fn frict_mut(&mut self) -> &mut FrictMat {
        match self {
            Material::Frict(f) => f,
            Material::RolFrict(r) => &mut r.frict,
            Material::Superquadrics(k)
            | Material::PolySuperellipsoid(k)
            | Material::GjkParticle(k)
            | Material::Superellipse(k)
            | Material::FrictKnKs(k)
            | Material::Elastic(_, k) => &mut k.frict,
        }
    }
    /// Explicit stiffnesses `(Kn, Ks)` of the materials that have them.
    pub fn stiffness(&self) -> Option<(Real, Real)> {
        match self {
            Material::Frict(_) => None,
            Material::RolFrict(r) => Some((r.kn, r.ks)),
            Material::Superquadrics(k)
            | Material::PolySuperellipsoid(k)
            | Material::GjkParticle(k)
            | Material::Superellipse(k)
            | Material::FrictKnKs(k)
            | Material::Elastic(_, k) => Some((k.kn, k.ks)),
        }
    }
    /// Density \[kg/m³\].
    pub fn density(&self) -> Real {
        self.frict().density
    }
    /// Check every parameter's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let f = self.frict();
        check_positive("density", f.density)?;
        if let Material::Elastic(_, _) = self {
            check_poisson("nu", f.poisson)?;
            check_positive("G", f.young / (2.0 * (1.0 + f.poisson)))?;
        }
        check_nonneg("young", f.young)?;
        check_nonneg("poisson", f.poisson)?;
        if !(f.friction_angle.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&f.friction_angle)) {
            return Err(SimError::range("frictionAngle", f.friction_angle, "must be in [0, pi/2) rad"));
        }
        for (n, b) in [("betan", f.betan), ("betas", f.betas)] {
            if !(b.is_finite() && (0.0..1.0).contains(&b)) {
                return Err(SimError::range(n, b, "must be in [0, 1) (damping ratio)"));
            }
        }
        if let Some((kn, ks)) = self.stiffness() {
            check_nonneg("Kn", kn)?;
            check_nonneg("Ks", ks)?;
        }
        if let Material::RolFrict(r) = self {
            check_nonneg("alphaKr", r.alpha_kr)?;
            check_nonneg("alphaKtw", r.alpha_ktw)?;
            for (n, e) in [("etaRoll", r.eta_roll), ("etaTwist", r.eta_twist)] {
                if !e.is_finite() {
                    return Err(SimError::range(n, e, "must be finite (negative = default)"));
                }
            }
        }
        Ok(())
    }
}

/// Check a Poisson's ratio for the Hertz–Mindlin law: in [0, 0.5].
pub fn check_poisson(name: &str, nu: Real) -> Result<(), SimError> {
    if nu.is_finite() && (0.0..=0.5).contains(&nu) {
        Ok(())
    } else {
        Err(SimError::range(name, nu, "must be in [0, 0.5] (Poisson's ratio)"))
    }
}

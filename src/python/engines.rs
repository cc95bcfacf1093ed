//! Engines and functors seen from Python. Functors are plain values; engines either own their
//! data (before `O.engines = [...]`) or are views on an engine of the scene.

use super::handle::SceneHandle;
use super::values::{extract_arr, finite, type_name, Vector2, Vector3};
use crate::collider::BoundFunctor as RBound;
use crate::engine::{Engine, EngineSlot, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PeriodicSchedule};
use crate::law::hertz::MindlinParams;
use crate::law::{GeomFunctor as RGeom, HertzFamily, LawFunctor as RLaw, PhysFunctor as RPhys};
use crate::shape::ShapeKind;
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex};

// ---------------------------------------------------------------- functors

/// Base class of functors.
#[pyclass(name = "Functor", module = "sudodem._core", subclass)]
pub struct PyFunctor {
    /// Label (a script variable of that name refers to it once its engine is in `O.engines`).
    pub label: Mutex<String>,
}

#[pymethods]
impl PyFunctor {
    /// Label.
    #[getter]
    fn label(&self) -> String {
        self.label.lock().unwrap().clone()
    }
    #[setter]
    fn set_label(&self, py: Python<'_>, l: String) -> PyResult<()> {
        super::omega::check_label(py, &l)?;
        *self.label.lock().unwrap() = l;
        Ok(())
    }
}

/// Base class of bounding functors (`Bo1_*`).
#[pyclass(name = "BoundFunctor", module = "sudodem._core", extends = PyFunctor, subclass)]
pub struct PyBoundFunctor {
    /// Which shapes it bounds.
    pub f: RBound,
}
/// Base class of geometry functors (`Ig2_*`).
#[pyclass(name = "IGeomFunctor", module = "sudodem._core", extends = PyFunctor, subclass)]
pub struct PyGeomFunctor {
    /// Which shape pairs it handles (and, for the iterative ones, with which algorithm).
    pub f: Mutex<RGeom>,
}
/// Base class of physics functors (`Ip2_*`).
#[pyclass(name = "IPhysFunctor", module = "sudodem._core", extends = PyFunctor, subclass)]
pub struct PyPhysFunctor {
    /// Which material pair it handles.
    pub f: RPhys,
}
/// Base class of contact laws (`Law2_*`).
#[pyclass(name = "LawFunctor", module = "sudodem._core", extends = PyFunctor, subclass)]
pub struct PyLawFunctor {
    /// The law.
    pub f: Mutex<RLaw>,
}

/// Compatibility keywords and the values accepted for them.
/// A test an unsupported attribute's value must pass to be accepted silently.
type Accepts = fn(f64) -> bool;
const UNSUPPORTED: &[(&str, Accepts)] =
    &[("aabbEnlargeFactor", |x| x <= 1.0), ("interactionDetectionFactor", |x| x == 1.0)];

/// A functor's `label` keyword: a string that is a valid label.
fn parse_label(v: &Bound<'_, PyAny>) -> PyResult<String> {
    let label: String =
        v.extract().map_err(|_| PyTypeError::new_err(format!("label must be a string, got {}", type_name(v))))?;
    super::omega::check_label(v.py(), &label)?;
    Ok(label)
}

pub(crate) fn label_from(kwargs: Option<&Bound<'_, PyDict>>, class: &str, allowed: &[&str]) -> PyResult<String> {
    let mut label = String::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let name: String = k.extract()?;
            if name == "label" {
                label = parse_label(&v)?;
            } else if !allowed.contains(&name.as_str()) {
                return Err(PyTypeError::new_err(format!("{class}() got an unexpected keyword argument '{name}'")));
            } else if let Some(ok) = UNSUPPORTED.iter().find(|(n, _)| *n == name).map(|(_, ok)| ok) {
                // Accepted for SudoDEM scripts, but only with the value that means "off".
                let x: f64 = v.extract().unwrap_or(f64::NAN);
                if !ok(x) {
                    return Err(PyValueError::new_err(format!(
                        "{class}: {name} = {x} is not supported yet (only its default)"
                    )));
                }
            }
        }
    }
    Ok(label)
}

macro_rules! functor_class {
    ($rs:ident, $pyname:literal, $base:ident, $val:expr, [$($allowed:literal),*]) => {
        #[doc = concat!("`", $pyname, "`.")]
        #[pyclass(name = $pyname, module = "sudodem._core", extends = $base)]
        pub struct $rs;
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (**kwargs))]
            fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                let label = label_from(kwargs, $pyname, &[$($allowed),*])?;
                Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) }).add_subclass($val).add_subclass($rs))
            }
        }
    };
}

functor_class!(
    Bo1SphereAabb,
    "Bo1_Sphere_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::Sphere) },
    ["aabbEnlargeFactor"]
);
functor_class!(Bo1WallAabb, "Bo1_Wall_Aabb", PyBoundFunctor, PyBoundFunctor { f: RBound(ShapeKind::Wall) }, []);
functor_class!(Bo1DiskAabb, "Bo1_Disk_Aabb", PyBoundFunctor, PyBoundFunctor { f: RBound(ShapeKind::Disk) }, []);
functor_class!(
    Ig2SphereSphere,
    "Ig2_Sphere_Sphere_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::SphereSphere) },
    ["interactionDetectionFactor", "avoidGranularRatcheting"]
);
functor_class!(
    Ig2SphereSphere6D,
    "Ig2_Sphere_Sphere_ScGeom6D",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::SphereSphere) },
    ["interactionDetectionFactor", "avoidGranularRatcheting", "updateRotations", "creep"]
);
functor_class!(
    Ig2WallSphere,
    "Ig2_Wall_Sphere_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallSphere) },
    []
);
functor_class!(
    Ig2DiskDisk,
    "Ig2_Disk_Disk_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::DiskDisk) },
    []
);
functor_class!(
    Ig2WallDisk,
    "Ig2_Wall_Disk_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallDisk) },
    []
);
functor_class!(
    Ip2Frict,
    "Ip2_FrictMat_FrictMat_FrictPhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::Frict },
    ["frictAngle"]
);
functor_class!(
    Ip2RolFrict,
    "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::RolFrict },
    []
);
functor_class!(
    Law2CundallStrack,
    "Law2_ScGeom_FrictPhys_CundallStrack",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::CundallStrack) },
    ["neverErase", "sphericalBodies", "traceEnergy"]
);

functor_class!(
    Bo1SuperquadricsAabb,
    "Bo1_Superquadrics_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::Superellipsoid) },
    []
);
functor_class!(
    Bo1PolySuperellipsoidAabb,
    "Bo1_PolySuperellipsoid_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::PolySuperellipsoid) },
    []
);
functor_class!(
    Ig2WallSuperquadrics,
    "Ig2_Wall_Superquadrics_SuperquadricsGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallSuperquadrics) },
    []
);
functor_class!(
    Ig2WallPolySuperellipsoid,
    "Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallPolySuperellipsoid) },
    []
);
functor_class!(
    Ip2Superquadrics,
    "Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::Superquadrics },
    []
);
functor_class!(
    Ip2PolySuperellipsoid,
    "Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::PolySuperellipsoid },
    []
);
functor_class!(
    SuperquadricsLawPy,
    "SuperquadricsLaw",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::Superquadrics) },
    ["traceEnergy"]
);
functor_class!(
    PolySuperellipsoidLawPy,
    "PolySuperellipsoidLaw",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::PolySuperellipsoid) },
    ["traceEnergy"]
);

functor_class!(
    Bo1GjkParticleAabb,
    "Bo1_GJKParticle_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::GjkParticle) },
    []
);
functor_class!(Bo1FacetAabb, "Bo1_Facet_Aabb", PyBoundFunctor, PyBoundFunctor { f: RBound(ShapeKind::Facet) }, []);
functor_class!(
    Bo1TriElementAabb,
    "Bo1_TriElement_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::TriElement) },
    []
);
functor_class!(
    Bo1CapsuleAabb,
    "Bo1_Capsule_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::Capsule) },
    []
);
functor_class!(
    Ig2GjkParticle,
    "Ig2_GJKParticle_GJKParticle_GJKParticleGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::GjkParticle) },
    []
);
functor_class!(
    Ig2WallGjkParticle,
    "Ig2_Wall_GJKParticle_GJKParticleGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallGjkParticle) },
    []
);
functor_class!(
    Ig2FacetGjkParticle,
    "Ig2_Facet_GJKParticle_GJKParticleGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FacetGjkParticle) },
    []
);
functor_class!(
    Ig2FacetSphere,
    "Ig2_Facet_Sphere_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FacetSphere) },
    ["shrinkFactor"]
);
functor_class!(
    Ig2FacetSuperquadrics,
    "Ig2_Facet_Superquadrics_SuperquadricsGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FacetSuperquadrics) },
    []
);
functor_class!(
    Ig2FacetPolySuperellipsoid,
    "Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FacetPolySuperellipsoid) },
    []
);
functor_class!(
    Ip2GjkParticle,
    "Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::GjkParticle },
    []
);
functor_class!(
    GjkParticleLawPy,
    "GJKParticleLaw",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::GjkParticle) },
    ["traceEnergy"]
);

/// Geometry functors of smooth superquadrics with a choice of algorithm.
macro_rules! iterative_geom_class {
    ($rs:ident, $pyname:literal, $variant:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(name = $pyname, module = "sudodem._core", extends = PyGeomFunctor)]
        pub struct $rs;
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (algorithm = "hybrid", **kwargs))]
            fn new(algorithm: &str, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                let label = label_from(kwargs, $pyname, &[])?;
                let a = super::superquadrics::parse_algorithm(algorithm)?;
                Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
                    .add_subclass(PyGeomFunctor { f: Mutex::new(RGeom::$variant(a)) })
                    .add_subclass($rs))
            }
            /// Contact detection algorithm: `'PCN'` (Algorithm 1), `'GJK'` (Algorithm 2 on the
            /// eroded shapes) or `'hybrid'` (Algorithm 3).
            #[getter]
            fn algorithm(slf: PyRef<'_, Self>) -> &'static str {
                slf.as_super().f.lock().unwrap().algorithm().name()
            }
            #[setter]
            fn set_algorithm(slf: PyRef<'_, Self>, v: &str) -> PyResult<()> {
                let a = super::superquadrics::parse_algorithm(v)?;
                *slf.as_super().f.lock().unwrap() = RGeom::$variant(a);
                Ok(())
            }
        }
    };
}
iterative_geom_class!(
    Ig2Superquadrics,
    "Ig2_Superquadrics_Superquadrics_SuperquadricsGeom",
    Superquadrics,
    "`Ig2_Superquadrics_Superquadrics_SuperquadricsGeom(algorithm='hybrid')`: superellipsoids with \
     superellipsoids, poly-superellipsoids or spheres, by PCN, GJK or the hybrid."
);
iterative_geom_class!(
    Ig2PolySuperellipsoid,
    "Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom",
    PolySuperellipsoid,
    "`Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom(algorithm='hybrid')`: \
     poly-superellipsoids with poly-superellipsoids, superellipsoids or spheres."
);

functor_class!(
    Ig2WallSuperquadrics2,
    "Ig2_Wall_Superquadrics_SuperquadricsGeom2",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallSuperquadrics) },
    []
);
iterative_geom_class!(
    Ig2Superquadrics2,
    "Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2",
    Superquadrics,
    "`Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2(algorithm='hybrid')`: SudoDEM's geometry \
     functor for the Hertz–Mindlin superellipsoids; the same contact detection as \
     `Ig2_Superquadrics_Superquadrics_SuperquadricsGeom` (every geometry functor gives the Hertz–Mindlin \
     law the surfaces' curvatures at the contact)."
);
functor_class!(
    SuperquadricsLaw2Py,
    "SuperquadricsLaw2",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::Superquadrics2) },
    ["traceEnergy"]
);
functor_class!(
    PolySuperellipsoidLaw2Py,
    "PolySuperellipsoidLaw2",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::PolySuperellipsoid2) },
    ["traceEnergy"]
);
functor_class!(
    GjkParticleLaw2Py,
    "GJKParticleLaw2",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::GjkParticle2) },
    ["traceEnergy"]
);

functor_class!(
    Bo1SuperellipseAabb,
    "Bo1_Superellipse_Aabb",
    PyBoundFunctor,
    PyBoundFunctor { f: RBound(ShapeKind::Superellipse) },
    []
);
functor_class!(Bo1FwallAabb, "Bo1_Fwall_Aabb", PyBoundFunctor, PyBoundFunctor { f: RBound(ShapeKind::Fwall) }, []);
functor_class!(
    Ig2FwallDisk,
    "Ig2_Fwall_Disk_ScGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FwallDisk) },
    []
);
functor_class!(
    Ig2FwallSuperellipse,
    "Ig2_Fwall_Superellipse_SuperellipseGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::FwallSuperellipse) },
    []
);
functor_class!(
    Ig2Superellipse,
    "Ig2_Superellipse_Superellipse_SuperellipseGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::Superellipse) },
    []
);
functor_class!(
    Ig2WallSuperellipse,
    "Ig2_Wall_Superellipse_SuperellipseGeom",
    PyGeomFunctor,
    PyGeomFunctor { f: Mutex::new(RGeom::WallSuperellipse) },
    []
);
functor_class!(
    Ip2Superellipse,
    "Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys",
    PyPhysFunctor,
    PyPhysFunctor { f: RPhys::Superellipse },
    []
);
functor_class!(
    SuperellipseLawPy,
    "SuperellipseLaw",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::Superellipse) },
    ["traceEnergy"]
);

/// Parse the keywords of a Hertz–Mindlin physics functor (see [`Ip2Mindlin`]).
fn mindlin_params(
    class: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<(MindlinParams, [Option<f64>; 2], String)> {
    use crate::law::hertz::damping_ratio_for_restitution;
    let mut p = MindlinParams::default();
    let mut rest = [None, None];
    let mut label = String::new();
    let Some(kw) = kwargs else { return Ok((p, rest, label)) };
    let ratio = |name: &str, x: f64| -> PyResult<f64> {
        if x.is_finite() && (0.0..1.0).contains(&x) {
            Ok(x)
        } else {
            Err(PyValueError::new_err(format!(
                "{class}: {name} = {x} is out of range: must be in [0, 1) (damping ratio)"
            )))
        }
    };
    for (k, v) in kw.iter() {
        let name: String = k.extract()?;
        if name == "label" {
            label = parse_label(&v)?;
            continue;
        }
        if v.is_none() {
            continue;
        }
        let x = super::values::arg_f64(&v, &name)?;
        match name.as_str() {
            "en" | "es" => {
                if !(x.is_finite() && x > 0.0 && x <= 1.0) {
                    return Err(PyValueError::new_err(format!(
                        "{class}: {name} = {x} is out of range: must be in (0, 1] (coefficient of restitution)"
                    )));
                }
                rest[usize::from(name == "es")] = Some(x);
                let b = Some(damping_ratio_for_restitution(x));
                if name == "en" {
                    p.betan = b;
                } else {
                    p.betas = b;
                }
            }
            "betan" if rest[0].is_none() => p.betan = Some(ratio("betan", x)?),
            "betas" if rest[1].is_none() => p.betas = Some(ratio("betas", x)?),
            "betan" | "betas" => {}
            "krot" | "ktwist" | "eta" => {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(PyValueError::new_err(format!("{class}: {name} = {x} is out of range: must be >= 0")));
                }
                match name.as_str() {
                    "krot" => p.krot = x,
                    "ktwist" => p.ktwist = x,
                    _ => p.eta = x,
                }
            }
            "gamma" => {
                if x != 0.0 {
                    return Err(PyValueError::new_err(format!(
                        "{class}: gamma = {x} (adhesion) is not supported yet (only 0)"
                    )));
                }
            }
            _ => return Err(PyTypeError::new_err(format!(
                "{class}() got an unexpected keyword argument '{name}' (allowed: en, es, betan, betas, krot, ktwist, eta, gamma, label)"
            ))),
        }
    }
    Ok((p, rest, label))
}

/// Hertz–Mindlin physics functors (Eq. 4): `en`/`es` (coefficients of restitution, mapped to
/// the damping ratios exactly for the Hertzian law) or `betan`/`betas` (damping ratios; default:
/// the materials'), `krot`, `ktwist` (rolling and twisting stiffnesses, N·m/rad, used with
/// `includeMoment=True`), `eta` (rolling cap `eta·R̄·Fn`, 0 = none).
macro_rules! mindlin_class {
    ($rs:ident, $pyname:literal, $family:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(name = $pyname, module = "sudodem._core", extends = PyPhysFunctor)]
        pub struct $rs {
            params: MindlinParams,
            restitution: [Option<f64>; 2],
        }
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (**kwargs))]
            fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                let (params, restitution, label) = mindlin_params($pyname, kwargs)?;
                Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
                    .add_subclass(PyPhysFunctor { f: RPhys::HertzMindlin(HertzFamily::$family, params) })
                    .add_subclass($rs { params, restitution }))
            }
            /// Normal coefficient of restitution (None: damping from `betan`).
            #[getter]
            fn en(&self) -> Option<f64> {
                self.restitution[0]
            }
            /// Tangential coefficient of restitution (None: damping from `betas`).
            #[getter]
            fn es(&self) -> Option<f64> {
                self.restitution[1]
            }
            /// Normal damping ratio (from `en` when given; None: the materials').
            #[getter]
            fn betan(&self) -> Option<f64> {
                self.params.betan
            }
            /// Tangential damping ratio (from `es` when given; None: the materials').
            #[getter]
            fn betas(&self) -> Option<f64> {
                self.params.betas
            }
            /// Rolling stiffness \[N·m/rad\].
            #[getter]
            fn krot(&self) -> f64 {
                self.params.krot
            }
            /// Twisting stiffness \[N·m/rad\].
            #[getter]
            fn ktwist(&self) -> f64 {
                self.params.ktwist
            }
            /// Rolling moment cap factor.
            #[getter]
            fn eta(&self) -> f64 {
                self.params.eta
            }
        }
    };
}
mindlin_class!(
    Ip2Mindlin,
    "Ip2_FrictMat_FrictMat_MindlinPhys",
    Frict,
    "`Ip2_FrictMat_FrictMat_MindlinPhys(en=None, es=None, betan=None, betas=None, krot=0, ktwist=0, eta=0)`: \
     Hertz–Mindlin contacts of `FrictMat` bodies (`young`, `poisson` = Young's modulus and Poisson's ratio)."
);
mindlin_class!(
    Ip2SuperquadricsHertz,
    "Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys",
    Superquadrics,
    "`Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys()`: elliptical Hertz–Mindlin contacts \
     (Eq. 4) of `SuperquadricsMat2` bodies; damping from the materials' `betan`, `betas` unless given."
);
mindlin_class!(
    Ip2PolySuperellipsoidHertz,
    "Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys",
    PolySuperellipsoid,
    "`Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys()`: as the superellipsoid \
     functor, for `PolySuperellipsoidMat2` bodies."
);
mindlin_class!(
    Ip2GjkParticleHertz,
    "Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys",
    GjkParticle,
    "`Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys()`: Hertz–Mindlin contacts of \
     `GJKParticleMat2` bodies on their rounded margins."
);

mindlin_class!(
    Ip2SuperellipseHertz,
    "Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys",
    Superellipse,
    "`Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys()`: Hertz–Mindlin contacts of 2D \
     `SuperellipseMat2` bodies (the sphere law of the boundary's curvature radius at the contact)."
);
functor_class!(
    SuperellipseLaw2Py,
    "SuperellipseLaw2",
    PyLawFunctor,
    PyLawFunctor { f: Mutex::new(RLaw::Superellipse2) },
    ["traceEnergy"]
);

/// `Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=False, calcEnergy=False, neverErase=False,
/// preventGranularRatcheting=True)`: the Hertz–Mindlin law; `includeMoment` applies the rolling
/// and twisting moments of `krot`, `ktwist`.
#[pyclass(name = "Law2_ScGeom_MindlinPhys_Mindlin", module = "sudodem._core", extends = PyLawFunctor)]
pub struct Law2Mindlin;

#[pymethods]
impl Law2Mindlin {
    #[new]
    #[pyo3(signature = (includeMoment = None, **kwargs))]
    #[allow(non_snake_case)]
    fn new(
        includeMoment: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let include_moment = match includeMoment {
            Some(v) => super::values::arg_bool(v, "includeMoment")?,
            None => false,
        };
        if let Some(kw) = kwargs {
            if let Some(v) = kw.get_item("includeAdhesion")? {
                if super::values::arg_bool(&v, "includeAdhesion")? {
                    return Err(PyValueError::new_err(
                        "Law2_ScGeom_MindlinPhys_Mindlin: includeAdhesion=True is not supported yet (only False)",
                    ));
                }
            }
        }
        let label = label_from(
            kwargs,
            "Law2_ScGeom_MindlinPhys_Mindlin",
            &["calcEnergy", "neverErase", "preventGranularRatcheting", "includeAdhesion", "traceEnergy"],
        )?;
        Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
            .add_subclass(PyLawFunctor { f: Mutex::new(RLaw::Mindlin { include_moment }) })
            .add_subclass(Law2Mindlin))
    }
    /// Apply the rolling and twisting moments.
    #[getter]
    #[allow(non_snake_case)]
    fn includeMoment(slf: PyRef<'_, Self>) -> bool {
        slf.as_super().f.lock().unwrap().rolling()
    }
    #[setter]
    #[allow(non_snake_case)]
    fn set_includeMoment(slf: PyRef<'_, Self>, v: bool) {
        *slf.as_super().f.lock().unwrap() = RLaw::Mindlin { include_moment: v };
    }
}

/// `RollingResistanceLaw(use_rolling_resistance=True)`: the linear law plus, when enabled, the
/// rolling and twisting resistance of Eq. (5) (needs `RolFrictMat` / `Ip2_RolFrictMat_...`).
#[pyclass(name = "RollingResistanceLaw", module = "sudodem._core", extends = PyLawFunctor)]
pub struct RollingResistanceLawPy;

#[pymethods]
impl RollingResistanceLawPy {
    #[new]
    #[pyo3(signature = (use_rolling_resistance = true, **kwargs))]
    fn new(use_rolling_resistance: bool, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let label = label_from(kwargs, "RollingResistanceLaw", &["traceEnergy"])?;
        Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
            .add_subclass(PyLawFunctor { f: Mutex::new(RLaw::RollingResistance { use_rolling_resistance }) })
            .add_subclass(RollingResistanceLawPy))
    }
    /// Apply the rolling/twisting moments of Eq. (5).
    #[getter]
    fn use_rolling_resistance(slf: PyRef<'_, Self>) -> bool {
        slf.as_super().f.lock().unwrap().rolling()
    }
    #[setter]
    fn set_use_rolling_resistance(slf: PyRef<'_, Self>, v: bool) {
        *slf.as_super().f.lock().unwrap() = RLaw::RollingResistance { use_rolling_resistance: v };
    }
}

// ---------------------------------------------------------------- engines

/// Where an engine's data lives.
// One per Python engine object: the detached slot's size does not matter.
#[allow(clippy::large_enum_variant)]
pub enum EngineInner {
    /// Not in `O.engines`.
    Detached(EngineSlot),
    /// Engine `index` of a scene.
    Attached(Arc<SceneHandle>, usize),
    /// Part `index` of the `comb` of a `CombinedKinematicEngine` (the Python engine object).
    Part(Py<PyEngine>, usize),
}

/// Base class of engines.
#[pyclass(name = "Engine", module = "sudodem._core", subclass)]
pub struct PyEngine {
    /// The data.
    pub inner: Mutex<EngineInner>,
    /// Functor objects it holds (for labels).
    pub functors: Vec<Py<PyAny>>,
    /// Number of components of the `gravity` the script gave (0: none); checked against the
    /// scene's dimension when the engine joins `O.engines`.
    pub gravity_len: std::sync::atomic::AtomicUsize,
}

impl PyEngine {
    fn new_detached(e: Engine, label: String, functors: Vec<Py<PyAny>>) -> Self {
        let mut slot = EngineSlot::new(e);
        slot.label = label;
        PyEngine { inner: Mutex::new(EngineInner::Detached(slot)), functors, gravity_len: Default::default() }
    }
    /// Run `f` on the engine data (and the scene dimension).
    pub fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&mut EngineSlot, usize) -> PyResult<R>) -> PyResult<R> {
        let mut g = self.inner.lock().unwrap();
        match &mut *g {
            EngineInner::Detached(s) => f(s, 3),
            EngineInner::Attached(h, k) => {
                let (h, k) = (h.clone(), *k);
                drop(g);
                let dim = h.dim;
                let mut sg = h.lock(py);
                crate::with_scene!(&mut *sg, s, D => {
                    let slot = s.engines.get_mut(k).ok_or_else(|| PyValueError::new_err("engine no longer in O.engines"))?;
                    f(slot, dim)
                })
            }
            EngineInner::Part(parent, k) => {
                let (parent, k) = (parent.clone_ref(py), *k);
                drop(g);
                super::kinematic::with_part(py, &parent, k, f)
            }
        }
    }
    /// Copy the current values of the functor objects into the engine (functors are values
    /// the script may change after building the engine; taken into account at each `O.run`).
    pub fn sync_functors(&self, py: Python<'_>) -> PyResult<()> {
        if self.functors.is_empty() {
            return Ok(());
        }
        let mut laws = vec![];
        let mut geoms = vec![];
        for f in &self.functors {
            if let Ok(l) = f.bind(py).cast::<PyLawFunctor>() {
                laws.push(*l.borrow().f.lock().unwrap());
            }
            if let Ok(g) = f.bind(py).cast::<PyGeomFunctor>() {
                geoms.push(*g.borrow().f.lock().unwrap());
            }
        }
        self.with(py, |s, _| {
            if let Engine::InteractionLoop(l) = &mut s.engine {
                l.law_functors = laws;
                if l.geom_functors != geoms {
                    l.geom_functors = geoms;
                    l.invalidate();
                }
            }
            Ok(())
        })
    }
    /// A copy of the engine data.
    pub fn snapshot(&self, py: Python<'_>) -> PyResult<EngineSlot> {
        self.with(py, |s, _| Ok(s.clone()))
    }
}

pub(crate) fn vec_to_py(py: Python<'_>, v: &[f64; 3], dim: usize) -> PyResult<Py<PyAny>> {
    Ok(if dim == 2 {
        Py::new(py, Vector2::from_arr([v[0], v[1]]))?.into_any()
    } else {
        Py::new(py, Vector3::from_arr(*v))?.into_any()
    })
}

fn get_attr(py: Python<'_>, slot: &EngineSlot, dim: usize, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let o = |x: Bound<'_, PyAny>| Some(x.unbind());
    Ok(match (name, &slot.engine) {
        ("dead", _) => o(slot.dead.into_pyobject(py)?.to_owned().into_any()),
        ("execCount", _) => o(slot.exec_count.into_pyobject(py)?.into_any()),
        ("execTime", _) => o(slot.exec_time.into_pyobject(py)?.into_any()),
        ("verletDist", Engine::Collider(c)) => o(c.verlet_dist.into_pyobject(py)?.into_any()),
        ("numReinit", Engine::Collider(c)) => o(c.num_reinit.into_pyobject(py)?.into_any()),
        ("targetInterv", Engine::Collider(c)) => o(c.target_interv.into_pyobject(py)?.into_any()),
        ("minSweepDistFactor", Engine::Collider(c)) => o(c.min_sweep_dist_factor.into_pyobject(py)?.into_any()),
        ("numUpdates", Engine::Collider(c)) => o(c.num_updates.into_pyobject(py)?.into_any()),
        ("damping", Engine::Newton(n)) => o(n.damping.into_pyobject(py)?.into_any()),
        ("gravity", Engine::Newton(n)) => Some(vec_to_py(py, &n.gravity, dim)?),
        ("maxVelocitySq", Engine::Newton(n)) => o(n.max_velocity_sq.into_pyobject(py)?.into_any()),
        ("quiet_system_flag", Engine::Newton(n)) => o(n.quiet_system_flag.into_pyobject(py)?.to_owned().into_any()),
        ("isSuperquadrics", Engine::Newton(n)) => o(n.is_superquadrics.into_pyobject(py)?.into_any()),
        ("exactAsphericalRot", Engine::Newton(_)) => o(true.into_pyobject(py)?.to_owned().into_any()),
        (_, Engine::Compression(c)) => super::compression::get_attr(py, c, name)?,
        (_, Engine::PeriTriax(c)) => super::peri_triax::get_attr(py, c, dim, name)?,
        (_, Engine::PeriIso(c)) => super::peri_triax::iso_get_attr(py, c, dim, name)?,
        (_, Engine::Peri3d(c)) => super::peri3d::get_attr(py, c, name)?,
        (_, Engine::Fem(d)) => super::fem::get_attr(py, d, name)?,
        (_, Engine::FlexCompression(c)) => super::flex_compression::get_attr(py, c, name)?,
        (_, Engine::Kinematic(k)) => return super::kinematic::get_attr(py, k, dim, name),
        ("command", Engine::External { command, .. }) => o(command.into_pyobject(py)?.into_any()),
        (_, Engine::External { schedule: s, .. }) => match name {
            "iterPeriod" => o(s.iter_period.into_pyobject(py)?.into_any()),
            "virtPeriod" => o(s.virt_period.into_pyobject(py)?.into_any()),
            "realPeriod" => o(s.real_period.into_pyobject(py)?.into_any()),
            "nDo" => o(s.n_do.into_pyobject(py)?.into_any()),
            "initRun" => o(s.init_run.into_pyobject(py)?.to_owned().into_any()),
            "iterLast" => o(s.iter_last.into_pyobject(py)?.into_any()),
            "virtLast" => o(s.virt_last.into_pyobject(py)?.into_any()),
            "realLast" => o(s.real_last.into_pyobject(py)?.into_any()),
            "nDone" => o(s.n_done.into_pyobject(py)?.into_any()),
            _ => None,
        },
        _ => None,
    })
}

fn set_attr(slot: &mut EngineSlot, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let num = |what: &str| -> PyResult<f64> {
        let x: f64 =
            v.extract().map_err(|_| PyTypeError::new_err(format!("{what} must be a number, got {}", type_name(v))))?;
        finite(x, what)
    };
    match (name, &mut slot.engine) {
        ("dead", _) => slot.dead = super::values::arg_bool(v, "dead")?,
        ("verletDist", Engine::Collider(c)) => {
            c.verlet_dist = num("verletDist")?;
            c.invalidate();
        }
        ("targetInterv", Engine::Collider(c)) => {
            c.target_interv = super::values::arg_int(v, "targetInterv", 0, u32::MAX as i64)? as _;
            c.invalidate();
        }
        ("minSweepDistFactor", Engine::Collider(c)) => {
            let f = num("minSweepDistFactor")?;
            if !(0.0..=1.0).contains(&f) {
                return Err(PyValueError::new_err(format!(
                    "minSweepDistFactor = {f} is out of range: must be in [0, 1]"
                )));
            }
            c.min_sweep_dist_factor = f;
            c.invalidate();
        }
        ("damping", Engine::Newton(n)) => {
            let d = num("damping")?;
            if !(0.0..1.0).contains(&d) {
                return Err(PyValueError::new_err(format!("damping = {d} is out of range: must be in [0, 1)")));
            }
            n.damping = d;
        }
        ("gravity", Engine::Newton(n)) => n.gravity = gravity_from(v)?.0,
        ("quiet_system_flag", Engine::Newton(n)) => {
            n.quiet_system_flag = super::values::arg_bool(v, "quiet_system_flag")?
        }
        ("isSuperquadrics", Engine::Newton(n)) => {
            n.is_superquadrics = super::values::arg_int(v, "isSuperquadrics", 0, 4)? as _
        }
        ("exactAsphericalRot" | "kinSplit" | "warnNoForceReset", Engine::Newton(_)) => {}
        (_, Engine::Compression(c)) => return super::compression::set_attr(c, name, v),
        (_, Engine::PeriTriax(c)) => return super::peri_triax::set_attr(c, name, v),
        (_, Engine::PeriIso(c)) => return super::peri_triax::iso_set_attr(c, name, v),
        (_, Engine::Peri3d(c)) => return super::peri3d::set_attr(c, name, v),
        (_, Engine::Fem(d)) => return super::fem::set_attr(d, name, v),
        (_, Engine::FlexCompression(c)) => return super::flex_compression::set_attr(c, name, v),
        (_, Engine::Kinematic(k)) => return super::kinematic::set_attr(k, name, v),
        ("command", Engine::External { command, .. }) => *command = v.extract()?,
        (_, Engine::External { schedule: s, .. }) => match name {
            "iterPeriod" => s.iter_period = nonneg_int(v, "iterPeriod")?,
            "virtPeriod" => s.virt_period = nonneg(num("virtPeriod")?, "virtPeriod")?,
            "realPeriod" => s.real_period = nonneg(num("realPeriod")?, "realPeriod")?,
            "nDo" => s.n_do = super::values::arg_int(v, "nDo", -1, i64::MAX)?,
            "initRun" => s.init_run = super::values::arg_bool(v, "initRun")?,
            "iterLast" => s.iter_last = nonneg_int(v, "iterLast")?,
            "virtLast" => s.virt_last = num("virtLast")?,
            "realLast" => s.real_last = num("realLast")?,
            "nDone" => s.n_done = nonneg_int(v, "nDone")?,
            _ => return Ok(false),
        },
        _ => return Ok(false),
    }
    Ok(true)
}

fn nonneg(x: f64, what: &str) -> PyResult<f64> {
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be >= 0")))
    }
}

fn nonneg_int(v: &Bound<'_, PyAny>, what: &str) -> PyResult<u64> {
    let x: i64 = v.extract().map_err(|_| PyTypeError::new_err(format!("{what} must be an integer")))?;
    if x < 0 {
        return Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be >= 0")));
    }
    Ok(x as u64)
}

/// A gravity vector of 3 (3D) or 2 (2D) components, and how many it had.
pub(super) fn gravity_from(v: &Bound<'_, PyAny>) -> PyResult<([f64; 3], usize)> {
    if let Ok(a) = extract_arr::<3>(v, "gravity") {
        return Ok((a, 3));
    }
    let a = extract_arr::<2>(v, "gravity")
        .map_err(|_| PyValueError::new_err("gravity: expected 3 components in 3D (x, y, z), 2 in 2D (x, y)"))?;
    Ok(([a[0], a[1], 0.0], 2))
}

/// A vector argument of 3 components (3D) or 2 (2D, z = 0), finite.
pub(crate) fn vec_arg(v: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 3]> {
    let a = match extract_arr::<3>(v, what) {
        Ok(a) => a,
        Err(e3) => {
            let a = extract_arr::<2>(v, what).map_err(|e2| match v.len() {
                // Of the right length, but not finite numbers: that error, not the length's.
                Ok(3) => e3,
                Ok(2) => e2,
                _ => PyValueError::new_err(format!("{what}: expected 3 components in 3D (x, y, z), 2 in 2D (x, y)")),
            })?;
            [a[0], a[1], 0.0]
        }
    };
    for x in a {
        finite(x, what)?;
    }
    Ok(a)
}

/// A list of body ids (integers ≥ 0).
pub(super) fn ids_from(v: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    let mut out = vec![];
    for x in list_of(v, "ids")? {
        let i: i64 = x
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("ids must be body ids (integers), got {}", type_name(&x))))?;
        if i < 0 {
            return Err(PyValueError::new_err(format!("ids: {i} is out of range: body ids are >= 0")));
        }
        out.push(i as usize);
    }
    Ok(out)
}

/// The error of a vector argument of the wrong dimension for the scene it is used in.
pub fn wrong_dimension(what: &str, got: usize, dim: usize) -> PyErr {
    let comps = if dim == 2 { "(x, y)" } else { "(x, y, z)" };
    PyValueError::new_err(format!("{what} has {got} components: the {dim}D scene needs {dim} {comps}"))
}

impl PyEngine {
    /// Check the dimension of the vectors the script gave against the scene's (`O.engines = ...`).
    pub fn check_dimension(&self, py: Python<'_>, dim: usize) -> PyResult<()> {
        let n = self.gravity_len.load(std::sync::atomic::Ordering::Relaxed);
        if n != 0 && n != dim {
            let class = self.with(py, |s, _| Ok(s.class_name()))?;
            return Err(wrong_dimension(&format!("{class}.gravity"), n, dim));
        }
        Ok(())
    }
}

#[pymethods]
impl PyEngine {
    /// Label (a script variable of that name refers to it once in `O.engines`).
    #[getter]
    fn label(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |s, _| Ok(s.label.clone()))
    }
    fn __getattr__(slf: &Bound<'_, Self>, name: &str) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        if name == "comb" {
            if let Some(v) = super::kinematic::comb_views(slf)? {
                return Ok(v);
            }
        }
        slf.borrow().with(py, |s, dim| {
            get_attr(py, s, dim, name)?
                .ok_or_else(|| PyAttributeError::new_err(format!("{} has no attribute '{name}'", s.class_name())))
        })
    }
    fn __setattr__(slf: &Bound<'_, Self>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let py = slf.py();
        if name == "command" {
            if let Ok(r) = slf.cast::<PyPyRunner>() {
                let (text, cmd) = compile_command(py, Some(v))?;
                *r.borrow().cmd.lock().unwrap() = cmd;
                return slf.borrow().with(py, |s, _| {
                    if let Engine::External { command, .. } = &mut s.engine {
                        *command = text;
                    }
                    Ok(())
                });
            }
        }
        let this = slf.borrow();
        let this = &*this;
        if name == "comb" {
            return super::kinematic::set_comb(this, py, v);
        }
        if name == "gravity" {
            let (g, n) = gravity_from(v)?;
            let attached = matches!(&*this.inner.lock().unwrap(), EngineInner::Attached(..));
            return this.with(py, |s, dim| {
                if attached && n != dim {
                    return Err(wrong_dimension(&format!("{}.gravity", s.class_name()), n, dim));
                }
                match &mut s.engine {
                    Engine::Newton(nw) => nw.gravity = g,
                    Engine::Kinematic(crate::engine::KinematicEngine {
                        motion: crate::engine::Motion::Gravity { gravity, .. },
                        ..
                    }) => *gravity = g,
                    _ => {
                        return Err(PyAttributeError::new_err(format!("{} has no attribute 'gravity'", s.class_name())))
                    }
                }
                this.gravity_len.store(n, std::sync::atomic::Ordering::Relaxed);
                Ok(())
            });
        }
        if name == "label" {
            let l: String = v.extract()?;
            super::omega::check_label(py, &l)?;
            return this.with(py, |s, _| {
                s.label = l;
                Ok(())
            });
        }
        this.with(py, |s, _| {
            if set_attr(s, name, v)? {
                Ok(())
            } else {
                Err(PyAttributeError::new_err(format!(
                    "{} has no attribute '{name}' (or it is read-only)",
                    s.class_name()
                )))
            }
        })
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |s, _| Ok(format!("<{} label='{}'>", s.class_name(), s.label)))
    }
}

fn take_label(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<(String, bool)> {
    let mut label = String::new();
    let mut dead = false;
    if let Some(kw) = kwargs {
        if let Some(l) = kw.get_item("label")? {
            label = l
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("label must be a string, got {}", type_name(&l))))?;
            super::omega::check_label(kw.py(), &label)?;
            kw.del_item("label")?;
        }
        if let Some(d) = kw.get_item("dead")? {
            dead = super::values::arg_bool(&d, "dead")?;
            kw.del_item("dead")?;
        }
    }
    Ok((label, dead))
}

/// Apply the remaining keyword arguments as attributes (unknown ones are a TypeError).
fn apply_kwargs(eng: &mut PyEngine, kwargs: Option<&Bound<'_, PyDict>>, class: &str, ignore: &[&str]) -> PyResult<()> {
    let Some(kw) = kwargs else { return Ok(()) };
    let EngineInner::Detached(slot) = eng.inner.get_mut().unwrap() else { unreachable!() };
    for (k, v) in kw.iter() {
        let name: String = k.extract()?;
        if ignore.contains(&name.as_str()) {
            continue;
        }
        if !set_attr(slot, &name, &v)? {
            return Err(PyTypeError::new_err(format!("{class}() got an unexpected keyword argument '{name}'")));
        }
    }
    Ok(())
}

pub(crate) fn detached(
    e: Engine,
    kwargs: Option<&Bound<'_, PyDict>>,
    class: &str,
    functors: Vec<Py<PyAny>>,
    ignore: &[&str],
) -> PyResult<PyEngine> {
    let (label, dead) = take_label(kwargs)?;
    let mut eng = PyEngine::new_detached(e, label, functors);
    if let EngineInner::Detached(s) = eng.inner.get_mut().unwrap() {
        s.dead = dead;
    }
    apply_kwargs(&mut eng, kwargs, class, ignore)?;
    Ok(eng)
}

/// `ForceResetter()`: zeroes forces and torques at the start of each step.
#[pyclass(name = "ForceResetter", module = "sudodem._core", extends = PyEngine)]
pub struct PyForceResetter;
#[pymethods]
impl PyForceResetter {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        Ok(PyClassInitializer::from(detached(Engine::ForceResetter, kwargs, "ForceResetter", vec![], &[])?)
            .add_subclass(PyForceResetter))
    }
}

pub(super) fn list_of<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Vec<Bound<'py, PyAny>>> {
    obj.try_iter()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a list of functors, got {}", type_name(obj))))?
        .collect()
}

/// `InsertionSortCollider([Bo1_...], verletDist=-0.5)`: sweep-and-prune broad phase.
#[pyclass(name = "InsertionSortCollider", module = "sudodem._core", extends = PyEngine)]
pub struct PyCollider;
#[pymethods]
impl PyCollider {
    #[new]
    #[pyo3(signature = (boundFunctors = None, verletDist = None, **kwargs))]
    #[allow(non_snake_case)]
    fn new(
        py: Python<'_>,
        boundFunctors: Option<&Bound<'_, PyAny>>,
        verletDist: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let _ = py;
        let verletDist = match verletDist {
            Some(v) => super::values::arg_f64(v, "verletDist")?,
            None => -0.5,
        };
        let mut fs = vec![];
        let mut objs = vec![];
        if let Some(l) = boundFunctors {
            for (i, f) in list_of(l, "boundFunctors")?.iter().enumerate() {
                let b = f.cast::<PyBoundFunctor>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "InsertionSortCollider: boundFunctors[{i}] must be a Bo1_* functor, got {}",
                        type_name(f)
                    ))
                })?;
                fs.push(b.borrow().f);
                objs.push(f.clone().unbind());
            }
        }
        finite(verletDist, "verletDist")?;
        let e = Engine::Collider(InsertionSortCollider::new(fs, verletDist));
        let ignore = ["sortAxis", "sortThenCollide", "updatingDispFactor", "allowBiggerThanPeriod", "doSort"];
        Ok(PyClassInitializer::from(detached(e, kwargs, "InsertionSortCollider", objs, &ignore)?)
            .add_subclass(PyCollider))
    }
}

/// `InteractionLoop([Ig2_...], [Ip2_...], [Law2_...])`: narrow phase, physics and law.
#[pyclass(name = "InteractionLoop", module = "sudodem._core", extends = PyEngine)]
pub struct PyInteractionLoop;
#[pymethods]
impl PyInteractionLoop {
    #[new]
    #[pyo3(signature = (geoms = None, physs = None, laws = None, **kwargs))]
    fn new(
        geoms: Option<&Bound<'_, PyAny>>,
        physs: Option<&Bound<'_, PyAny>>,
        laws: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let mut objs = vec![];
        let mut g = vec![];
        let mut p = vec![];
        let mut l = vec![];
        if let Some(x) = geoms {
            for (i, f) in list_of(x, "geoms")?.iter().enumerate() {
                let b = f.cast::<PyGeomFunctor>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "InteractionLoop: the first list takes Ig2_* functors; item {i} is {}",
                        type_name(f)
                    ))
                })?;
                g.push(*b.borrow().f.lock().unwrap());
                objs.push(f.clone().unbind());
            }
        }
        if let Some(x) = physs {
            for (i, f) in list_of(x, "physs")?.iter().enumerate() {
                let b = f.cast::<PyPhysFunctor>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "InteractionLoop: the second list takes Ip2_* functors; item {i} is {}",
                        type_name(f)
                    ))
                })?;
                p.push(b.borrow().f);
                objs.push(f.clone().unbind());
            }
        }
        if let Some(x) = laws {
            for (i, f) in list_of(x, "laws")?.iter().enumerate() {
                let b = f.cast::<PyLawFunctor>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "InteractionLoop: the third list takes Law2_* functors; item {i} is {}",
                        type_name(f)
                    ))
                })?;
                l.push(*b.borrow().f.lock().unwrap());
                objs.push(f.clone().unbind());
            }
        }
        let e = Engine::InteractionLoop(InteractionLoop::new(g, p, l));
        Ok(PyClassInitializer::from(detached(e, kwargs, "InteractionLoop", objs, &["eraseIntsInLoop"])?)
            .add_subclass(PyInteractionLoop))
    }
}

/// `NewtonIntegrator(damping=0.2, gravity=(0,0,0), ...)`: leapfrog integration with local damping.
#[pyclass(name = "NewtonIntegrator", module = "sudodem._core", extends = PyEngine)]
pub struct PyNewton;
#[pymethods]
impl PyNewton {
    #[new]
    #[pyo3(signature = (damping = None, gravity = None, **kwargs))]
    fn new(
        damping: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let damping = match damping {
            Some(v) => super::values::arg_f64(v, "damping")?,
            None => 0.2,
        };
        if !(damping.is_finite() && (0.0..1.0).contains(&damping)) {
            return Err(PyValueError::new_err(format!("damping = {damping} is out of range: must be in [0, 1)")));
        }
        let (g, n) = match gravity {
            Some(v) => gravity_from(v)?,
            None => ([0.0; 3], 0),
        };
        let e = Engine::Newton(NewtonIntegrator::new(damping, g));
        let eng = detached(e, kwargs, "NewtonIntegrator", vec![], &["isSuperellipse", "mask"])?;
        eng.gravity_len.store(n, std::sync::atomic::Ordering::Relaxed);
        Ok(PyClassInitializer::from(eng).add_subclass(PyNewton))
    }
}

/// What a `PyRunner` runs.
pub enum PyCommand {
    /// A compiled command string and the namespace it runs in.
    Code(Py<PyAny>, Py<PyDict>),
    /// A Python callable.
    Callable(Py<PyAny>),
}

/// `PyRunner(command='f()', iterPeriod=0, virtPeriod=0, realPeriod=0, nDo=-1, initRun=False)`:
/// runs a command string (in the namespace of the script that created it) or a callable.
#[pyclass(name = "PyRunner", module = "sudodem._core", extends = PyEngine)]
pub struct PyPyRunner {
    /// The command.
    pub cmd: Mutex<Option<PyCommand>>,
}

#[pymethods]
impl PyPyRunner {
    #[new]
    #[pyo3(signature = (command = None, iterPeriod = None, virtPeriod = None, realPeriod = None, nDo = None, initRun = None, **kwargs))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        command: Option<&Bound<'_, PyAny>>,
        iterPeriod: Option<&Bound<'_, PyAny>>,
        virtPeriod: Option<&Bound<'_, PyAny>>,
        realPeriod: Option<&Bound<'_, PyAny>>,
        nDo: Option<&Bound<'_, PyAny>>,
        initRun: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        use super::values::{arg_bool, arg_f64, arg_int};
        let iterPeriod = iterPeriod.map(|v| arg_int(v, "iterPeriod", i64::MIN, i64::MAX)).transpose()?.unwrap_or(0);
        let virtPeriod = virtPeriod.map(|v| arg_f64(v, "virtPeriod")).transpose()?.unwrap_or(0.0);
        let realPeriod = realPeriod.map(|v| arg_f64(v, "realPeriod")).transpose()?.unwrap_or(0.0);
        let nDo = nDo.map(|v| arg_int(v, "nDo", -1, i64::MAX)).transpose()?.unwrap_or(-1);
        let initRun = initRun.map(|v| arg_bool(v, "initRun")).transpose()?.unwrap_or(false);
        if iterPeriod < 0 {
            return Err(PyValueError::new_err(format!("iterPeriod = {iterPeriod} is out of range: must be >= 0")));
        }
        nonneg(finite(virtPeriod, "virtPeriod")?, "virtPeriod")?;
        nonneg(finite(realPeriod, "realPeriod")?, "realPeriod")?;
        let (text, cmd) = compile_command(py, command)?;
        let mut sched = PeriodicSchedule::new(iterPeriod as u64, virtPeriod, realPeriod);
        sched.n_do = nDo;
        sched.init_run = initRun;
        let e = Engine::External { schedule: sched, command: text };
        Ok(PyClassInitializer::from(detached(e, kwargs, "PyRunner", vec![], &[])?)
            .add_subclass(PyPyRunner { cmd: Mutex::new(cmd) }))
    }
}

/// The text and the runnable form of a PyRunner command (a string compiled in the caller's
/// namespace, or a callable).
fn compile_command(py: Python<'_>, command: Option<&Bound<'_, PyAny>>) -> PyResult<(String, Option<PyCommand>)> {
    Ok(match command {
        None => (String::new(), None),
        Some(c) if c.is_callable() => {
            let name = c
                .getattr("__name__")
                .map(|n| n.to_string())
                .unwrap_or_else(|_| c.repr().map(|r| r.to_string()).unwrap_or_default());
            (format!("<callable {name}>"), Some(PyCommand::Callable(c.clone().unbind())))
        }
        Some(c) => {
            let s: String = c.extract().map_err(|_| {
                PyTypeError::new_err(format!("PyRunner: command must be a string or a callable, got {}", type_name(c)))
            })?;
            let code = py.import("builtins")?.getattr("compile")?.call1((s.as_str(), "<PyRunner>", "exec"))?;
            let globals = caller_globals(py)?;
            (s, Some(PyCommand::Code(code.unbind(), globals)))
        }
    })
}

impl PyPyRunner {
    /// Run the command once.
    pub fn call(&self, py: Python<'_>) -> PyResult<()> {
        let g = self.cmd.lock().unwrap();
        match &*g {
            None => Ok(()),
            Some(PyCommand::Callable(c)) => {
                let c = c.clone_ref(py);
                drop(g);
                c.call0(py).map(|_| ())
            }
            Some(PyCommand::Code(code, globals)) => {
                let (code, globals) = (code.clone_ref(py), globals.clone_ref(py));
                drop(g);
                py.import("builtins")?.getattr("exec")?.call1((code, globals)).map(|_| ())
            }
        }
    }
}

/// Globals of the innermost Python frame (the script creating the object), else `__main__`'s.
pub fn caller_globals(py: Python<'_>) -> PyResult<Py<PyDict>> {
    let sys = py.import("sys")?;
    if let Ok(f) = sys.call_method1("_getframe", (0,)) {
        if let Ok(g) = f.getattr("f_globals") {
            if let Ok(d) = g.cast_into::<PyDict>() {
                return Ok(d.unbind());
            }
        }
    }
    Ok(py.import("__main__")?.dict().unbind())
}

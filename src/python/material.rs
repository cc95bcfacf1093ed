//! Materials seen from Python: `Material` ← `FrictMat` ← `RolFrictMat`, with keyword
//! constructors and attributes named as in SudoDEM.

use super::handle::{sim_err, SceneHandle};
use crate::material::{FrictMat, KnKsMat, Material, MaterialKind, RolFrictMat};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex};

/// Where a material's data lives.
pub enum MatInner {
    /// Not yet in `O.materials`.
    Detached(Material, String),
    /// Material `id` of a scene.
    Attached(Arc<SceneHandle>, usize),
}

/// Base class of materials.
#[pyclass(name = "Material", module = "sudodem._core", subclass)]
pub struct PyMaterial {
    /// The data.
    pub inner: Mutex<MatInner>,
}

/// `FrictMat(young=1e9, poisson=0.25, frictionAngle=0.5, density=1000, betan=0, betas=0, label='')`;
/// or, given `Kn` and/or `Ks` (SudoDEM2D's `FrictMat`, an `ElastMat`: `Kn=1e5`, `Ks=0.7e5`), a
/// material of explicit stiffnesses used by `Ip2_FrictMat_FrictMat_FrictPhys` as they are
/// (`young`, `poisson` are then not attributes).
#[pyclass(name = "FrictMat", module = "sudodem._core", extends = PyMaterial, subclass)]
pub struct PyFrictMat;

/// `RolFrictMat(Kn=1e7, Ks=1e7, frictionAngle=0.5, density=1000, alphaKr=2, alphaKtw=2,
/// etaRoll=-1, etaTwist=-1, betan=0, betas=0, young, poisson, label='')`; see the crate docs
/// of `RolFrictMat` for how these map to β and ξ of Eq. (5).
#[pyclass(name = "RolFrictMat", module = "sudodem._core", extends = PyFrictMat)]
pub struct PyRolFrictMat;

/// `SuperquadricsMat(Kn=1e8, Ks=1e5, frictionAngle=0.5, betan=0, betas=0, density=1000, label='')`:
/// linear contact stiffnesses for superellipsoids (Eq. 3).
#[pyclass(name = "SuperquadricsMat", module = "sudodem._core", extends = PyMaterial, subclass)]
pub struct PySuperquadricsMat;

/// `PolySuperellipsoidMat(Kn=1e8, Ks=1e5, frictionAngle=0.5, betan=0, betas=0, density=1000, label='')`:
/// linear contact stiffnesses for poly-superellipsoids (Eq. 3).
#[pyclass(name = "PolySuperellipsoidMat", module = "sudodem._core", extends = PyMaterial, subclass)]
pub struct PyPolySuperellipsoidMat;

/// `GJKParticleMat(Kn=1e8, Ks=1e5, frictionAngle=0.5, betan=0, betas=0, density=1000, label='')`:
/// linear contact stiffnesses for GJK particles (polyhedra, cones, cylinders, cuboids).
#[pyclass(name = "GJKParticleMat", module = "sudodem._core", extends = PyMaterial, subclass)]
pub struct PyGjkParticleMat;

/// `SuperellipseMat(Kn=1e8, Ks=1e5, frictionAngle=0.5, betan=0, betas=0, density=1000, label='')`:
/// linear contact stiffnesses for 2D superellipses (SudoDEM2D's name).
#[pyclass(name = "SuperellipseMat", module = "sudodem._core", extends = PyMaterial, subclass)]
pub struct PySuperellipseMat;

#[pymethods]
impl PySuperellipseMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) = from_kwargs(Material::Superellipse(KnKsMat::default()), kwargs, "SuperellipseMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PySuperellipseMat))
    }
}

/// `SuperquadricsMat2(G=29e9, nu=0.15, Kn, Ks, frictionAngle, betan, betas, density, label)`:
/// shear modulus and Poisson's ratio for the Hertz–Mindlin law of superellipsoids
/// (`Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys`, Eq. 4).
#[pyclass(name = "SuperquadricsMat2", module = "sudodem._core", extends = PySuperquadricsMat)]
pub struct PySuperquadricsMat2;

/// `PolySuperellipsoidMat2(G=29e9, nu=0.15, ...)`: as `SuperquadricsMat2`, for poly-superellipsoids
/// (`Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys`).
#[pyclass(name = "PolySuperellipsoidMat2", module = "sudodem._core", extends = PyPolySuperellipsoidMat)]
pub struct PyPolySuperellipsoidMat2;

/// `SuperellipseMat2(G=29e9, nu=0.15, ...)`: as `SuperquadricsMat2`, for 2D superellipses
/// (`Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys`).
#[pyclass(name = "SuperellipseMat2", module = "sudodem._core", extends = PySuperellipseMat)]
pub struct PySuperellipseMat2;

/// `GJKParticleMat2(G=29e9, nu=0.15, ...)`: as `SuperquadricsMat2`, for GJK particles
/// (`Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys`: Hertz on the rounded margin).
#[pyclass(name = "GJKParticleMat2", module = "sudodem._core", extends = PyGjkParticleMat)]
pub struct PyGjkParticleMat2;

const ELASTIC_ATTRS: &[&str] = &["Kn", "Ks", "frictionAngle", "density", "betan", "betas", "G", "nu"];

/// SudoDEM's defaults of the `...Mat2` materials: G = 29 GPa, ν = 0.15.
fn elastic_default(kind: MaterialKind) -> Material {
    let mut k = KnKsMat::default();
    k.frict.poisson = 0.15;
    k.frict.young = 2.0 * 29e9 * 1.15;
    Material::Elastic(kind, k)
}

const FRICT_ATTRS: &[&str] = &["young", "poisson", "frictionAngle", "density", "betan", "betas"];
const FRICT_KNKS_ATTRS: &[&str] = &["Kn", "Ks", "frictionAngle", "density", "betan", "betas"];
const ROL_ATTRS: &[&str] = &["Kn", "Ks", "alphaKr", "alphaKtw", "etaRoll", "etaTwist"];
const KNKS_ATTRS: &[&str] = &["Kn", "Ks", "frictionAngle", "density", "betan", "betas"];

/// The attribute names of a material's class.
fn attrs_of(m: &Material) -> Vec<&'static str> {
    match m {
        Material::Frict(_) => FRICT_ATTRS.to_vec(),
        Material::FrictKnKs(_) => FRICT_KNKS_ATTRS.to_vec(),
        Material::RolFrict(_) => FRICT_ATTRS.iter().chain(ROL_ATTRS).copied().collect(),
        Material::Superquadrics(_)
        | Material::PolySuperellipsoid(_)
        | Material::GjkParticle(_)
        | Material::Superellipse(_) => KNKS_ATTRS.to_vec(),
        Material::Elastic(..) => ELASTIC_ATTRS.to_vec(),
    }
}

fn get_f(m: &Material, name: &str) -> Option<f64> {
    let f = m.frict();
    if let Material::Elastic(_, k) = m {
        match name {
            "G" => return Some(f.young / (2.0 * (1.0 + f.poisson))),
            "nu" => return Some(f.poisson),
            "Kn" => return Some(k.kn),
            "Ks" => return Some(k.ks),
            "young" | "poisson" => return None,
            _ => {}
        }
    }
    let v = match name {
        "young" => f.young,
        "poisson" => f.poisson,
        "frictionAngle" => f.friction_angle,
        "density" => f.density,
        "betan" => f.betan,
        "betas" => f.betas,
        _ => match m {
            Material::RolFrict(r) => match name {
                "Kn" => r.kn,
                "Ks" => r.ks,
                "alphaKr" => r.alpha_kr,
                "alphaKtw" => r.alpha_ktw,
                "etaRoll" => r.eta_roll,
                "etaTwist" => r.eta_twist,
                _ => return None,
            },
            Material::Superquadrics(k)
            | Material::PolySuperellipsoid(k)
            | Material::GjkParticle(k)
            | Material::Superellipse(k)
            | Material::FrictKnKs(k) => match name {
                "Kn" => k.kn,
                "Ks" => k.ks,
                _ => return None,
            },
            _ => return None,
        },
    };
    Some(v)
}

fn set_f(m: &mut Material, name: &str, v: f64) -> bool {
    if let Material::Elastic(_, k) = m {
        let f = &mut k.frict;
        match name {
            "G" => f.young = 2.0 * v * (1.0 + f.poisson),
            "nu" => {
                let g = f.young / (2.0 * (1.0 + f.poisson));
                f.poisson = v;
                f.young = 2.0 * g * (1.0 + v);
            }
            "Kn" => k.kn = v,
            "Ks" => k.ks = v,
            "young" | "poisson" => return false,
            _ => {
                return match name {
                    "frictionAngle" => {
                        f.friction_angle = v;
                        true
                    }
                    "density" => {
                        f.density = v;
                        true
                    }
                    "betan" => {
                        f.betan = v;
                        true
                    }
                    "betas" => {
                        f.betas = v;
                        true
                    }
                    _ => false,
                }
            }
        }
        return true;
    }
    if let (Material::Frict(f), "Kn" | "Ks") = (&*m, name) {
        // A FrictMat given a stiffness becomes SudoDEM2D's FrictMat (ElastMat defaults for the other).
        *m = Material::FrictKnKs(KnKsMat { frict: f.clone(), kn: 1e5, ks: 0.7e5 });
    }
    if let Material::Superquadrics(k)
    | Material::PolySuperellipsoid(k)
    | Material::GjkParticle(k)
    | Material::Superellipse(k)
    | Material::FrictKnKs(k) = m
    {
        match name {
            "Kn" => k.kn = v,
            "Ks" => k.ks = v,
            "young" | "poisson" => return false,
            _ => {}
        }
        if name == "Kn" || name == "Ks" {
            return true;
        }
    }
    if let Material::RolFrict(r) = m {
        let slot = match name {
            "Kn" => Some(&mut r.kn),
            "Ks" => Some(&mut r.ks),
            "alphaKr" => Some(&mut r.alpha_kr),
            "alphaKtw" => Some(&mut r.alpha_ktw),
            "etaRoll" => Some(&mut r.eta_roll),
            "etaTwist" => Some(&mut r.eta_twist),
            _ => None,
        };
        if let Some(s) = slot {
            *s = v;
            return true;
        }
    }
    let f = m.frict_mut();
    let slot = match name {
        "young" => &mut f.young,
        "poisson" => &mut f.poisson,
        "frictionAngle" => &mut f.friction_angle,
        "density" => &mut f.density,
        "betan" => &mut f.betan,
        "betas" => &mut f.betas,
        _ => return false,
    };
    *slot = v;
    true
}

/// Build a material from keyword arguments (unknown names are a TypeError).
fn from_kwargs(mut m: Material, kwargs: Option<&Bound<'_, PyDict>>, class: &str) -> PyResult<(Material, String)> {
    let mut label = String::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let name: String = k.extract()?;
            if name == "label" {
                label = v.extract().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "label must be a string, got {}",
                        super::values::type_name(&v)
                    ))
                })?;
                super::omega::check_label(kw.py(), &label)?;
                continue;
            }
            if matches!(name.as_str(), "IsSplitable" | "strength")
                && matches!(
                    m,
                    Material::Superquadrics(_)
                        | Material::PolySuperellipsoid(_)
                        | Material::GjkParticle(_)
                        | Material::Superellipse(_)
                        | Material::Elastic(..)
                )
            {
                continue; // accepted for SudoDEM scripts; unused there too
            }
            let x: f64 = v.extract().map_err(|_| PyTypeError::new_err(format!("{class}: {name} must be a number")))?;
            if !set_f(&mut m, &name, x) {
                let allowed = attrs_of(&m);
                return Err(PyTypeError::new_err(format!(
                    "{class}: unknown attribute '{name}' (allowed: label, {})",
                    allowed.join(", ")
                )));
            }
        }
    }
    m.validate().map_err(sim_err)?;
    Ok((m, label))
}

#[pymethods]
impl PyFrictMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) = from_kwargs(Material::Frict(FrictMat::default()), kwargs, "FrictMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PyFrictMat))
    }
}

#[pymethods]
impl PyRolFrictMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) = from_kwargs(Material::RolFrict(RolFrictMat::default()), kwargs, "RolFrictMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PyFrictMat)
            .add_subclass(PyRolFrictMat))
    }
}

#[pymethods]
impl PySuperquadricsMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) = from_kwargs(Material::Superquadrics(KnKsMat::default()), kwargs, "SuperquadricsMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PySuperquadricsMat))
    }
}

#[pymethods]
impl PyPolySuperellipsoidMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) =
            from_kwargs(Material::PolySuperellipsoid(KnKsMat::default()), kwargs, "PolySuperellipsoidMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PyPolySuperellipsoidMat))
    }
}

#[pymethods]
impl PyGjkParticleMat {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let (m, label) = from_kwargs(Material::GjkParticle(KnKsMat::default()), kwargs, "GJKParticleMat")?;
        Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
            .add_subclass(PyGjkParticleMat))
    }
}

macro_rules! elastic_material {
    ($rs:ident, $base:ident, $kind:ident, $name:literal) => {
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (**kwargs))]
            fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                let (m, label) = from_kwargs(elastic_default(MaterialKind::$kind), kwargs, $name)?;
                Ok(PyClassInitializer::from(PyMaterial { inner: Mutex::new(MatInner::Detached(m, label)) })
                    .add_subclass($base)
                    .add_subclass($rs))
            }
        }
    };
}
elastic_material!(PySuperquadricsMat2, PySuperquadricsMat, Superquadrics2, "SuperquadricsMat2");
elastic_material!(PyPolySuperellipsoidMat2, PyPolySuperellipsoidMat, PolySuperellipsoid2, "PolySuperellipsoidMat2");
elastic_material!(PyGjkParticleMat2, PyGjkParticleMat, GjkParticle2, "GJKParticleMat2");
elastic_material!(PySuperellipseMat2, PySuperellipseMat, Superellipse2, "SuperellipseMat2");

impl PyMaterial {
    /// Run `f` on the material data (locking the scene for attached materials).
    pub fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&mut Material, &mut String) -> PyResult<R>) -> PyResult<R> {
        let mut g = self.inner.lock().unwrap();
        match &mut *g {
            MatInner::Detached(m, l) => f(m, l),
            MatInner::Attached(h, id) => {
                let (h, id) = (h.clone(), *id);
                drop(g);
                let mut sg = h.lock(py);
                crate::with_scene!(&mut *sg, s, D => {
                    let n = s.materials.len();
                    if id >= n {
                        return Err(PyValueError::new_err(format!("material #{id} no longer exists")));
                    }
                    let (m, l) = (&mut s.materials[id], &mut s.material_labels[id]);
                    f(m, l)
                })
            }
        }
    }

    /// Create the Python object of the right class for a scene material.
    pub fn wrap(py: Python<'_>, m: &Material, inner: MatInner) -> PyResult<Py<PyAny>> {
        let base = PyMaterial { inner: Mutex::new(inner) };
        Ok(match m {
            Material::Frict(_) | Material::FrictKnKs(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PyFrictMat))?.into_any()
            }
            Material::RolFrict(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PyFrictMat).add_subclass(PyRolFrictMat))?
                    .into_any()
            }
            Material::Superquadrics(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PySuperquadricsMat))?.into_any()
            }
            Material::PolySuperellipsoid(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PyPolySuperellipsoidMat))?.into_any()
            }
            Material::GjkParticle(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PyGjkParticleMat))?.into_any()
            }
            Material::Superellipse(_) => {
                Py::new(py, PyClassInitializer::from(base).add_subclass(PySuperellipseMat))?.into_any()
            }
            Material::Elastic(k, _) => {
                let b = PyClassInitializer::from(base);
                match k {
                    MaterialKind::PolySuperellipsoid2 => {
                        Py::new(py, b.add_subclass(PyPolySuperellipsoidMat).add_subclass(PyPolySuperellipsoidMat2))?
                            .into_any()
                    }
                    MaterialKind::GjkParticle2 => {
                        Py::new(py, b.add_subclass(PyGjkParticleMat).add_subclass(PyGjkParticleMat2))?.into_any()
                    }
                    MaterialKind::Superellipse2 => {
                        Py::new(py, b.add_subclass(PySuperellipseMat).add_subclass(PySuperellipseMat2))?.into_any()
                    }
                    _ => Py::new(py, b.add_subclass(PySuperquadricsMat).add_subclass(PySuperquadricsMat2))?.into_any(),
                }
            }
        })
    }
}

#[pymethods]
impl PyMaterial {
    /// Id in `O.materials` (-1 if not appended).
    #[getter]
    fn id(&self) -> i64 {
        match &*self.inner.lock().unwrap() {
            MatInner::Attached(_, id) => *id as i64,
            _ => -1,
        }
    }
    /// Label.
    #[getter]
    fn label(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |_, l| Ok(l.clone()))
    }
    #[setter]
    fn set_label(&self, py: Python<'_>, v: String) -> PyResult<()> {
        self.with(py, |_, l| {
            *l = v;
            Ok(())
        })
    }
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<f64> {
        self.with(py, |m, _| {
            get_f(m, name).ok_or_else(|| PyAttributeError::new_err(format!("material has no attribute '{name}'")))
        })
    }
    fn __setattr__(&self, py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
        if name == "label" {
            return self.set_label(py, v.extract()?);
        }
        let x: f64 = v.extract().map_err(|_| PyTypeError::new_err(format!("{name} must be a number")))?;
        self.with(py, |m, _| {
            let old = m.clone();
            if !set_f(m, name, x) {
                return Err(PyAttributeError::new_err(format!("material has no attribute '{name}'")));
            }
            if let Err(e) = m.validate() {
                *m = old;
                return Err(sim_err(e));
            }
            Ok(())
        })
    }
    fn __dir__(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.with(py, |m, _| {
            let mut v: Vec<String> = vec!["id".into(), "label".into()];
            v.extend(attrs_of(m).iter().map(|s| s.to_string()));
            Ok(v)
        })
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let id = self.id();
        self.with(py, |m, l| {
            let names = attrs_of(m);
            let attrs: Vec<String> = names.iter().map(|n| format!("{n}={}", get_f(m, n).unwrap())).collect();
            Ok(format!("<{} #{id} '{l}' {}>", m.kind().name(), attrs.join(", ")))
        })
    }
}

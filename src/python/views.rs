//! Views on one interaction of `O.interactions`: `Interaction`, its `ScGeom` and `FrictPhys`.

use super::handle::{DimPy, SceneHandle};
use super::values::finite;
use crate::math::Linear;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// One interaction (a view on the pair `(id1, id2)`).
#[pyclass(name = "Interaction", module = "sudodem._core")]
pub struct PyInteraction {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}

impl PyInteraction {
    /// A view on the interaction of bodies `a` and `b` of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>, a: u32, b: u32) -> Self {
        let gen = h.generation.load(Ordering::SeqCst);
        PyInteraction { h, a, b, gen }
    }
}

/// A view on an interaction made before `O.reset()`/`O.load` must not read the new scene's.
fn check_inter_generation(h: &SceneHandle, gen: u64, a: u32, b: u32) -> PyResult<()> {
    if h.generation.load(Ordering::SeqCst) != gen {
        return Err(PyRuntimeError::new_err(format!(
            "this object refers to the interaction #{a}–#{b} of a scene that has since been reset or replaced by O.load"
        )));
    }
    Ok(())
}

macro_rules! inter_get {
    ($slf:expr, $py:expr, $i:ident, $D:ident => $body:expr) => {{
        check_inter_generation(&$slf.h, $slf.gen, $slf.a, $slf.b)?;
        let mut g = $slf.h.lock($py);
        crate::with_scene!(&mut *g, s, $D => {
            let $i = s.interactions.get($slf.a, $slf.b).ok_or_else(|| PyValueError::new_err(format!("the interaction #{}–#{} no longer exists", $slf.a, $slf.b)))?;
            $body
        })
    }};
}

#[pymethods]
impl PyInteraction {
    /// First body.
    #[getter]
    fn id1(&self) -> u32 {
        self.a
    }
    /// Second body.
    #[getter]
    fn id2(&self) -> u32 {
        self.b
    }
    /// Touching?
    #[getter]
    #[pyo3(name = "isReal")]
    fn is_real(&self, py: Python<'_>) -> PyResult<bool> {
        inter_get!(self, py, i, D => Ok(i.is_real()))
    }
    /// Iteration when the contact formed.
    #[getter]
    #[pyo3(name = "iterMadeReal")]
    fn iter_made_real(&self, py: Python<'_>) -> PyResult<i64> {
        inter_get!(self, py, i, D => Ok(i.contact.as_ref().map(|c| c.iter_made_real).unwrap_or(-1)))
    }
    /// `cellDist`: in a periodic scene, the integer shift s of the image of `id2` this
    /// interaction sees (at pos₂ + hSize·s); zeros otherwise. A tuple of 3 (2 in 2D) integers.
    #[getter]
    #[pyo3(name = "cellDist")]
    fn cell_dist(&self, py: Python<'_>) -> PyResult<Vec<i64>> {
        inter_get!(self, py, i, D => {
            let sign = if i.id1 == self.a { 1 } else { -1 };
            Ok((0..<D as crate::math::Dim>::N).map(|k| sign * i.cell_dist[k] as i64).collect())
        })
    }
    /// Contact geometry (`ScGeom`), None if not touching.
    #[getter]
    fn geom(&self, py: Python<'_>) -> PyResult<Option<ScGeom>> {
        let real = self.is_real(py)?;
        Ok(real.then(|| ScGeom { h: self.h.clone(), a: self.a, b: self.b, gen: self.gen }))
    }
    /// Contact physics (`FrictPhys`), None if not touching.
    #[getter]
    fn phys(&self, py: Python<'_>) -> PyResult<Option<FrictPhys>> {
        let real = self.is_real(py)?;
        Ok(real.then(|| FrictPhys { h: self.h.clone(), a: self.a, b: self.b, gen: self.gen }))
    }
    fn __repr__(&self) -> String {
        format!("<Interaction #{}+#{}>", self.a, self.b)
    }
}

/// Contact geometry of a sphere-like contact (`ScGeom`).
#[pyclass(name = "ScGeom", module = "sudodem._core")]
pub struct ScGeom {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}
/// Contact physics (`FrictPhys` / `RolFrictPhys`).
#[pyclass(name = "FrictPhys", module = "sudodem._core")]
pub struct FrictPhys {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}

const GEOM_ATTRS: &[&str] = &[
    "penetrationDepth",
    "PenetrationDepth",
    "normal",
    "contactPoint",
    "point1",
    "point2",
    "shearInc",
    "contactAngle",
    "refR1",
    "refR2",
];
const PHYS_ATTRS: &[&str] = &[
    "kn",
    "ks",
    "tangensOfFrictionAngle",
    "betan",
    "betas",
    "normalForce",
    "shearForce",
    "normalViscous",
    "shearViscous",
    "moment_bending",
    "moment_twist",
    "kr",
    "ktw",
    "isSliding",
    "kno",
    "kso",
    "usElastic",
    "usTotal",
    "radius",
];

fn geom_get<D: DimPy>(py: Python<'_>, c: &crate::interaction::Contact<D>, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let g = &c.geom;
    let f = |x: f64| -> PyResult<Py<PyAny>> { Ok(x.into_pyobject(py)?.into_any().unbind()) };
    Ok(Some(match name {
        "penetrationDepth" | "PenetrationDepth" => f(g.depth)?,
        "normal" => D::v_to_py(py, &g.normal)?,
        "contactPoint" => D::v_to_py(py, &g.contact_point)?,
        "point1" => D::v_to_py(py, &g.point1())?,
        "point2" => D::v_to_py(py, &g.point2())?,
        "shearInc" => D::v_to_py(py, &g.shear_inc)?,
        "contactAngle" => {
            let n = &g.normal;
            let (nx, ny, nz) = (n.get(0), n.get(1), if D::N == 3 { n.get(2) } else { 0.0 });
            let a = super::superquadrics::contact_angle(nx, ny, nz);
            Py::new(py, super::values::Vector2::from_arr(a))?.into_any()
        }
        "refR1" => f(c.phys.radii[0])?,
        "refR2" => f(c.phys.radii[1])?,
        _ => return Ok(None),
    }))
}

fn phys_get<D: DimPy>(py: Python<'_>, c: &crate::interaction::Contact<D>, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let p = &c.phys;
    let f = |x: f64| -> PyResult<Py<PyAny>> { Ok(x.into_pyobject(py)?.into_any().unbind()) };
    if let Some(h) = p.hertz.as_deref() {
        // MindlinPhys: kn is the tangent stiffness dFn/dδ = 1.5 kno √δ (YADE's), ks Mindlin's.
        match name {
            "kn" => return Ok(Some(f(1.5 * p.kn)?)),
            "kno" => return Ok(Some(f(h.kno)?)),
            "kso" => return Ok(Some(f(h.kso)?)),
            "usTotal" => return Ok(Some(D::v_to_py(py, &h.us_total)?)),
            "usElastic" => {
                let u = if p.ks > 0.0 { p.shear_force * (-1.0 / p.ks) } else { <D::V as crate::math::Linear>::zero() };
                return Ok(Some(D::v_to_py(py, &u)?));
            }
            // The radius of the sphere pair with the same normal coefficient: kno = (4/3) E* √R*.
            "radius" => return Ok(Some(f((0.75 * h.kno / h.elastic.e_star).powi(2))?)),
            _ => {}
        }
    }
    Ok(Some(match name {
        "isSliding" => p.sliding.into_pyobject(py)?.to_owned().into_any().unbind(),
        "kn" => f(p.kn)?,
        "ks" => f(p.ks)?,
        "tangensOfFrictionAngle" => f(p.tan_phi)?,
        "betan" => f(p.betan)?,
        "betas" => f(p.betas)?,
        "normalForce" => D::v_to_py(py, &(c.geom.normal * (p.kn * c.geom.depth)))?,
        "shearForce" => D::v_to_py(py, &p.shear_force)?,
        "normalViscous" => D::v_to_py(py, &(c.geom.normal * p.normal_viscous))?,
        "refR1" => f(p.radii[0])?,
        "refR2" => f(p.radii[1])?,
        "shearViscous" => D::v_to_py(py, &p.shear_viscous)?,
        "moment_bending" => D::a_to_py(
            py,
            &p.rolling.as_ref().map(|r| r.moment_bending).unwrap_or(<D::A as crate::math::Linear>::zero()),
        )?,
        "moment_twist" => D::a_to_py(
            py,
            &p.rolling.as_ref().map(|r| r.moment_twist).unwrap_or(<D::A as crate::math::Linear>::zero()),
        )?,
        "kr" => f(p.rolling.as_ref().map(|r| r.params.kr).unwrap_or(0.0))?,
        "ktw" => f(p.rolling.as_ref().map(|r| r.params.ktw).unwrap_or(0.0))?,
        _ => return Ok(None),
    }))
}

#[pymethods]
impl ScGeom {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        inter_get!(self, py, i, D => {
            let c = i.contact.as_deref().ok_or_else(|| PyValueError::new_err("the contact is no longer real"))?;
            geom_get::<D>(py, c, name)
        })?
        .ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "ScGeom has no attribute '{name}' (has: {})",
                GEOM_ATTRS.join(", ")
            ))
        })
    }
    fn __dir__(&self) -> Vec<&'static str> {
        GEOM_ATTRS.to_vec()
    }
}

#[pymethods]
impl FrictPhys {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        inter_get!(self, py, i, D => {
            let c = i.contact.as_deref().ok_or_else(|| PyValueError::new_err("the contact is no longer real"))?;
            phys_get::<D>(py, c, name)
        })?
        .ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "FrictPhys has no attribute '{name}' (has: {})",
                PHYS_ATTRS.join(", ")
            ))
        })
    }
    fn __dir__(&self) -> Vec<&'static str> {
        PHYS_ATTRS.to_vec()
    }
    /// Only `tangensOfFrictionAngle` can be changed (SudoDEM scripts raise friction of existing contacts).
    fn __setattr__(&self, py: Python<'_>, name: &str, v: f64) -> PyResult<()> {
        if name != "tangensOfFrictionAngle" {
            return Err(pyo3::exceptions::PyAttributeError::new_err(format!("FrictPhys.{name} is read-only")));
        }
        let v = finite(v, "tangensOfFrictionAngle")?;
        if v < 0.0 {
            return Err(PyValueError::new_err(format!("tangensOfFrictionAngle = {v} is out of range: must be >= 0")));
        }
        check_inter_generation(&self.h, self.gen, self.a, self.b)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let i = s.interactions.get_mut(self.a, self.b).ok_or_else(|| PyValueError::new_err("the interaction no longer exists"))?;
            if let Some(c) = i.contact.as_mut() { c.phys.tan_phi = v; }
            Ok(())
        })
    }
}

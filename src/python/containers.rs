//! The containers of `O`: `O.bodies`, `O.materials`, `O.forces`, `O.interactions`.

use super::body::{BodyInner, PyBody};
use super::handle::{sim_err, AnyScene, DimPy, SceneHandle};
use super::material::{MatInner, PyMaterial};
use super::omega::{check_label, set_builtin};
use super::values::type_name;
use super::views::PyInteraction;
use crate::material::{FrictMat, Material};
use crate::math::{Dim, Linear};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyIndexError, PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// The id in the scene `h` of the Python material object `m` (appended to `O.materials` if it
/// is not there).
pub(crate) fn material_index(py: Python<'_>, h: &Arc<SceneHandle>, m: &Bound<'_, PyAny>) -> PyResult<usize> {
    material_id(py, h, Some(&m.clone().unbind()))
}

/// Resolve a body's material object to a material id of the scene (appending it if needed).
fn material_id(py: Python<'_>, h: &Arc<SceneHandle>, m: Option<&Py<PyAny>>) -> PyResult<usize> {
    let Some(m) = m else {
        let n = { crate::with_scene!(&mut *h.lock(py), s, D => s.materials.len()) };
        if n > 0 {
            return Ok(n - 1);
        }
        let id = add_material(
            py,
            h,
            Material::Frict(FrictMat {
                young: 1e7,
                poisson: 0.3,
                friction_angle: 0.5,
                density: 1000.0,
                ..Default::default()
            }),
            String::new(),
            None,
        )?;
        return Ok(id);
    };
    let pm = m.bind(py).cast::<PyMaterial>().map_err(|_| PyTypeError::new_err("material must be a Material"))?;
    let att = match &*pm.borrow().inner.lock().unwrap() {
        MatInner::Attached(hh, id) if Arc::ptr_eq(hh, h) => Some(*id),
        _ => None,
    };
    if let Some(id) = att {
        return Ok(id);
    }
    MaterialContainer::new(h.clone()).append_obj(py, pm)
}

fn add_material(
    py: Python<'_>,
    h: &Arc<SceneHandle>,
    m: Material,
    label: String,
    obj: Option<Py<PyAny>>,
) -> PyResult<usize> {
    check_label(py, &label)?;
    let id = {
        let mut g = h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.add_material_labeled(m.clone(), label.clone()).map_err(sim_err)?)
    };
    let obj = match obj {
        Some(o) => o,
        None => PyMaterial::wrap(py, &m, MatInner::Attached(h.clone(), id))?,
    };
    set_builtin(py, &label, &obj)?;
    h.py_materials.lock().unwrap().push(obj);
    Ok(id)
}

/// `O.bodies`.
#[pyclass(name = "BodyContainer", module = "sudodem._core")]
pub struct BodyContainer {
    pub(crate) h: Arc<SceneHandle>,
}

impl BodyContainer {
    /// Make the bodies `ids` one clump ([`crate::clump`]); its id.
    pub(crate) fn clump_ids(&self, py: Python<'_>, ids: &[usize], discretization: usize) -> PyResult<usize> {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.clump_bodies(ids, discretization).map(|c| c.0))
            .map_err(sim_err)
    }
    /// Erase body `id`.
    pub(crate) fn erase_id(&self, py: Python<'_>, id: usize) -> PyResult<()> {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.erase_body(crate::body::BodyId(id))).map_err(sim_err)
    }
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        BodyContainer { h }
    }
}

impl BodyContainer {
    fn append_one(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        let pb = obj
            .cast::<PyBody>()
            .map_err(|_| PyTypeError::new_err(format!("O.bodies.append: expected a Body, got {}", type_name(obj))))?;
        let pb = pb.borrow();
        let mut inner = pb.inner.lock().unwrap();
        let mat_obj = match &*inner {
            BodyInner::Attached(_, id, _) => {
                return Err(PyValueError::new_err(format!("this body is already in the scene as #{id}")))
            }
            BodyInner::Own3(_, m) | BodyInner::Own2(_, m) => m.as_ref().map(|m| m.clone_ref(py)),
        };
        let dim_ok = matches!((&*inner, self.h.dim), (BodyInner::Own3(..), 3) | (BodyInner::Own2(..), 2));
        if !dim_ok {
            return Err(PyTypeError::new_err(format!(
                "O.bodies.append: a body of the other dimension cannot go into this {}D scene",
                self.h.dim
            )));
        }
        let mid = material_id(py, &self.h, mat_obj.as_ref())?;
        let id = {
            let mut g = self.h.lock(py);
            match (&mut *g, &mut *inner) {
                (AnyScene::D3(s), BodyInner::Own3(b, _)) => {
                    let mut b = b.clone();
                    b.material = mid;
                    s.add_body(b).map_err(sim_err)?.index()
                }
                (AnyScene::D2(s), BodyInner::Own2(b, _)) => {
                    let mut b = b.clone();
                    b.material = mid;
                    s.add_body(b).map_err(sim_err)?.index()
                }
                _ => unreachable!(),
            }
        };
        *inner = BodyInner::Attached(self.h.clone(), id, self.h.generation.load(Ordering::SeqCst));
        Ok(id)
    }

    fn bulk<F>(&self, py: Python<'_>, f: F) -> Py<PyArray2<f64>>
    where
        F: Fn(&mut AnyScene) -> (usize, usize, Vec<f64>),
    {
        let (n, d, data) = f(&mut self.h.lock(py));
        Array2::from_shape_vec((n, d), data).unwrap().into_pyarray(py).unbind()
    }
}

#[pymethods]
impl BodyContainer {
    /// Append a body or a list of bodies; returns the id or the list of ids.
    pub(crate) fn append(&self, py: Python<'_>, b: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        if b.cast::<PyBody>().is_ok() {
            return Ok(self.append_one(py, b)?.into_pyobject(py)?.into_any().unbind());
        }
        let items: Vec<Bound<'_, PyAny>> = b
            .try_iter()
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "O.bodies.append: expected a Body or a list of bodies, got {}",
                    type_name(b)
                ))
            })?
            .collect::<PyResult<_>>()?;
        for (k, it) in items.iter().enumerate() {
            let ok = it
                .cast::<PyBody>()
                .map(|b| !matches!(&*b.borrow().inner.lock().unwrap(), BodyInner::Attached(..)))
                .unwrap_or(false);
            if !ok {
                return Err(PyTypeError::new_err(format!(
                    "O.bodies.append: item {k} is not a Body that is free to append (got {})",
                    type_name(it)
                )));
            }
        }
        for (k, it) in items.iter().enumerate() {
            if items[..k].iter().any(|o| o.is(it)) {
                return Err(PyValueError::new_err(format!(
                    "O.bodies.append: item {k} is the same Body object as an earlier item (a body can be appended once)"
                )));
            }
        }
        // All or nothing: a failure in the middle removes the bodies appended before it.
        let n0 = self.__len__(py);
        let mut ids = Vec::with_capacity(items.len());
        let mut saved = Vec::with_capacity(items.len());
        for it in &items {
            let pb = it.cast::<PyBody>()?.borrow();
            let before = match &*pb.inner.lock().unwrap() {
                BodyInner::Own3(b, m) => BodyInner::Own3(b.clone(), m.as_ref().map(|m| m.clone_ref(py))),
                BodyInner::Own2(b, m) => BodyInner::Own2(b.clone(), m.as_ref().map(|m| m.clone_ref(py))),
                BodyInner::Attached(..) => unreachable!("checked above"),
            };
            drop(pb);
            match self.append_one(py, it) {
                Ok(id) => {
                    ids.push(id);
                    saved.push(before);
                }
                Err(e) => {
                    {
                        let mut g = self.h.lock(py);
                        crate::with_scene!(&mut *g, s, D => {
                            s.bodies.truncate(n0);
                            s.forces.resize(n0);
                            s.bodies_changed();
                        });
                    }
                    for (o, b) in items.iter().zip(saved) {
                        *o.cast::<PyBody>()?.borrow().inner.lock().unwrap() = b;
                    }
                    return Err(e);
                }
            }
        }
        Ok(PyList::new(py, ids)?.into_any().unbind())
    }
    fn __len__(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies.len())
    }
    fn __getitem__(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<PyBody> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)? as isize;
        let n = self.__len__(py) as isize;
        let k = if id < 0 { id + n } else { id };
        if !(0..n).contains(&k) {
            return Err(PyIndexError::new_err(format!("body id {id} out of range (O has {n} bodies)")));
        }
        let erased = crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies[k as usize].erased);
        if erased {
            return Err(PyIndexError::new_err(format!("body #{k} was erased")));
        }
        Ok(PyBody::attached(self.h.clone(), k as usize))
    }
    /// Erase body `id` (its id is not reused; its interactions go away).
    fn erase(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        if id < 0 {
            return Err(PyValueError::new_err(format!("id = {id} is out of range: must be a body id >= 0")));
        }
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.erase_body(crate::body::BodyId(id as usize)))
            .map_err(sim_err)
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let alive: Vec<usize> = crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies.iter().filter(|b| !b.erased).map(|b| b.id).collect());
        let l: Vec<PyBody> = alive.into_iter().map(|k| PyBody::attached(self.h.clone(), k)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
    /// Positions of all bodies as an (N, dim) array; `wrapped=True`: in a periodic scene each
    /// position wrapped into the cell (`O.cell.wrapPt`; positions themselves are never wrapped).
    #[pyo3(signature = (wrapped = false))]
    fn positions(&self, py: Python<'_>, wrapped: bool) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| {
            crate::with_scene!(g, s, D => (s.bodies.len(), D::N, s.bodies.iter().flat_map(|b| {
                let w = if wrapped { s.wrap_offset(&b.state.pos) } else { <D as Dim>::V::zero() };
                (b.state.pos + w).to_vec()
            }).collect()))
        })
    }
    /// Velocities of all bodies as an (N, dim) array.
    fn velocities(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| crate::with_scene!(g, s, D => (s.bodies.len(), D::N, s.bodies.iter().flat_map(|b| b.state.vel.to_vec()).collect())))
    }
    /// Angular velocities as an (N, 3) array ((N, 1) in 2D).
    #[pyo3(name = "angularVelocities")]
    fn angular_velocities(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| crate::with_scene!(g, s, D => (s.bodies.len(), <<D as Dim>::A as Linear>::LEN, s.bodies.iter().flat_map(|b| b.state.ang_vel.to_vec()).collect())))
    }
    /// Masses as an (N, 1) array.
    fn masses(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(
            py,
            |g| crate::with_scene!(g, s, D => (s.bodies.len(), 1, s.bodies.iter().map(|b| b.state.mass).collect())),
        )
    }
    /// Set all positions from an (N, dim) array.
    #[pyo3(name = "setPositions")]
    fn set_positions(&self, py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_bulk(py, as_f64_2d(py, a, "positions")?.extract()?, "positions", true)
    }
    /// Set all velocities from an (N, dim) array.
    #[pyo3(name = "setVelocities")]
    fn set_velocities(&self, py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_bulk(py, as_f64_2d(py, a, "velocities")?.extract()?, "velocities", false)
    }
}

/// Any array-like as a 2-D float64 numpy array.
fn as_f64_2d<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (a, "float64"))
        .map_err(|_| PyTypeError::new_err(format!("{what}: expected an (N, dim) array of numbers")))?;
    if arr.getattr("ndim")?.extract::<usize>()? != 2 {
        return Err(PyValueError::new_err(format!("{what}: expected a 2-D (N, dim) array")));
    }
    Ok(arr)
}

impl BodyContainer {
    fn set_bulk(&self, py: Python<'_>, a: PyReadonlyArray2<'_, f64>, what: &str, pos: bool) -> PyResult<()> {
        let a = a.as_array();
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            if a.shape() != [s.bodies.len(), D::N] {
                return Err(PyValueError::new_err(format!("{what}: expected shape ({}, {}), got {:?}", s.bodies.len(), D::N, a.shape())));
            }
            if a.iter().any(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!("{what}: values must be finite")));
            }
            for (b, row) in s.bodies.iter_mut().zip(a.rows()) {
                let v = <D as Dim>::V::from_slice(row.as_slice().unwrap_or(&row.to_vec()));
                if pos { b.state.pos = v } else { b.state.vel = v }
            }
            Ok(())
        })
    }
}

/// `O.materials`.
#[pyclass(name = "MaterialContainer", module = "sudodem._core")]
pub struct MaterialContainer {
    h: Arc<SceneHandle>,
}

impl MaterialContainer {
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        MaterialContainer { h }
    }
}

impl MaterialContainer {
    fn append_obj(&self, py: Python<'_>, pm: &Bound<'_, PyMaterial>) -> PyResult<usize> {
        let b = pm.borrow();
        let (m, label) = match &*b.inner.lock().unwrap() {
            MatInner::Detached(m, l) => (m.clone(), l.clone()),
            MatInner::Attached(_, id) => {
                return Err(PyValueError::new_err(format!("this material is already in O.materials as #{id}")))
            }
        };
        let id = add_material(py, &self.h, m, label, Some(pm.clone().into_any().unbind()))?;
        *b.inner.lock().unwrap() = MatInner::Attached(self.h.clone(), id);
        Ok(id)
    }
}

#[pymethods]
impl MaterialContainer {
    /// Append a material; returns its id.
    fn append(&self, py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<usize> {
        let pm = m.cast::<PyMaterial>().map_err(|_| {
            PyTypeError::new_err(format!("O.materials.append: expected a Material, got {}", type_name(m)))
        })?;
        self.append_obj(py, pm)
    }
    fn __len__(&self) -> usize {
        self.h.py_materials.lock().unwrap().len()
    }
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let mats = self.h.py_materials.lock().unwrap();
        if let Ok(label) = key.extract::<String>() {
            drop(mats);
            let i = self.index(py, &label)?;
            return Ok(self.h.py_materials.lock().unwrap()[i].clone_ref(py));
        }
        let i: isize = key.extract()?;
        let n = mats.len() as isize;
        let k = if i < 0 { i + n } else { i };
        if !(0..n).contains(&k) {
            return Err(PyIndexError::new_err(format!("material id {i} out of range (O has {n} materials)")));
        }
        Ok(mats[k as usize].clone_ref(py))
    }
    /// Id of the material with this label.
    fn index(&self, py: Python<'_>, label: &str) -> PyResult<usize> {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.material_labels.iter().position(|l| l == label))
            .ok_or_else(|| PyKeyError::new_err(format!("no material labelled '{label}'")))
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let l: Vec<Py<PyAny>> = self.h.py_materials.lock().unwrap().iter().map(|m| m.clone_ref(py)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
}

/// `O.forces`.
#[pyclass(name = "ForceContainer", module = "sudodem._core")]
pub struct ForceContainer {
    h: Arc<SceneHandle>,
}

impl ForceContainer {
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        ForceContainer { h }
    }
}

fn check_id(id: i64, n: usize) -> PyResult<usize> {
    if id < 0 || id as usize >= n {
        return Err(PyIndexError::new_err(format!("body id {id} out of range (O has {n} bodies)")));
    }
    Ok(id as usize)
}

#[pymethods]
impl ForceContainer {
    /// Force on body `id` (of the last step).
    fn f(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::v_to_py(py, &s.forces.fb[k].0)
        })
    }
    /// Torque on body `id` (of the last step).
    fn t(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::a_to_py(py, &s.forces.fb[k].1)
        })
    }
    /// Add a force to body `id` for this step (or every step if `permanent`).
    #[pyo3(name = "addF", signature = (id, f, permanent = false))]
    fn add_f(&self, py: Python<'_>, id: &Bound<'_, PyAny>, f: &Bound<'_, PyAny>, permanent: bool) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            let v = <D as DimPy>::v_from_py(f, "force")?;
            s.forces.resize(s.bodies.len());
            s.forces.add_force(k, v, permanent);
            Ok(())
        })
    }
    /// Add a torque to body `id` for this step (or every step if `permanent`).
    #[pyo3(name = "addT", signature = (id, t, permanent = false))]
    fn add_t(&self, py: Python<'_>, id: &Bound<'_, PyAny>, t: &Bound<'_, PyAny>, permanent: bool) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            let v = <D as DimPy>::a_from_py(t, "torque")?;
            s.forces.resize(s.bodies.len());
            s.forces.add_torque(k, v, permanent);
            Ok(())
        })
    }
    /// Permanent force of body `id`.
    #[pyo3(name = "permF")]
    fn perm_f(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::v_to_py(py, &s.forces.perm[k].0)
        })
    }
    /// Permanent torque of body `id`.
    #[pyo3(name = "permT")]
    fn perm_t(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::a_to_py(py, &s.forces.perm[k].1)
        })
    }
    /// Forces on all bodies as an (N, dim) array.
    #[pyo3(name = "forceArray")]
    fn force_array(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        let (n, d, data) = crate::with_scene!(&mut *self.h.lock(py), s, D => {
            s.forces.resize(s.bodies.len());
            (s.bodies.len(), D::N, s.forces.fb.iter().flat_map(|x| x.0.to_vec()).collect::<Vec<f64>>())
        });
        Array2::from_shape_vec((n, d), data).unwrap().into_pyarray(py).unbind()
    }
}

/// `O.interactions`.
#[pyclass(name = "InteractionContainer", module = "sudodem._core")]
pub struct InteractionContainer {
    pub(crate) h: Arc<SceneHandle>,
}

impl InteractionContainer {
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        InteractionContainer { h }
    }
}

fn real_pairs(g: &mut AnyScene, filter: Option<u32>) -> Vec<(u32, u32)> {
    crate::with_scene!(g, s, D => s.interactions.list.iter()
        .filter(|i| i.is_real() && filter.is_none_or(|id| i.id1 == id || i.id2 == id))
        .map(|i| (i.id1, i.id2)).collect())
}

#[pymethods]
impl InteractionContainer {
    fn __len__(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.len())
    }
    /// Number of real (touching) interactions.
    #[pyo3(name = "countReal")]
    fn count_real(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.count_real())
    }
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyTuple>) -> PyResult<PyInteraction> {
        let (a, b): (u32, u32) = key.extract()?;
        let found = crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.get(a, b).map(|i| (i.id1, i.id2)));
        let (a, b) = found.ok_or_else(|| PyIndexError::new_err(format!("no interaction between #{a} and #{b}")))?;
        Ok(PyInteraction::new(self.h.clone(), a, b))
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pairs = real_pairs(&mut self.h.lock(py), None);
        let l: Vec<PyInteraction> = pairs.into_iter().map(|(a, b)| PyInteraction::new(self.h.clone(), a, b)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
    /// Real interactions of body `id`.
    #[pyo3(name = "withBody")]
    fn with_body(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Vec<PyInteraction>> {
        let id = super::values::arg_int(id, "id", 0, u32::MAX as i64)? as u32;
        Ok(real_pairs(&mut self.h.lock(py), Some(id))
            .into_iter()
            .map(|(a, b)| PyInteraction::new(self.h.clone(), a, b))
            .collect())
    }
    /// Remove the interaction of a pair.
    fn erase(&self, py: Python<'_>, id1: &Bound<'_, PyAny>, id2: &Bound<'_, PyAny>) -> PyResult<bool> {
        let id1 = super::values::arg_int(id1, "id1", 0, u32::MAX as i64)? as u32;
        let id2 = super::values::arg_int(id2, "id2", 0, u32::MAX as i64)? as u32;
        Ok(crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.erase(id1, id2)))
    }
    /// Remove all interactions (the collider re-creates the potential ones).
    fn clear(&self, py: Python<'_>) {
        crate::with_scene!(&mut *self.h.lock(py), s, D => {
            s.interactions.clear();
            s.bodies_changed();
        })
    }
}

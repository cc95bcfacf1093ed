//! `Body`, `State` and shape objects. A body object either owns its data (made by
//! `utils.sphere(...)` and not yet appended) or is a view on body `id` of a scene.

use super::handle::{sim_err, AnyScene, DimPy, SceneHandle};
use crate::body::{Body, State};
use crate::math::{Dim, Linear, D2, D3};
use crate::shape::{Shape2, Shape3, ShapeSet};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use crate::space::Space;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// Where a body's data lives.
pub enum BodyInner {
    /// A 3D body not yet in a scene, with the material object it was made with.
    Own3(Body<D3>, Option<Py<PyAny>>),
    /// A 2D body not yet in a scene.
    Own2(Body<D2>, Option<Py<PyAny>>),
    /// Body `id` of a scene, made in the scene's generation given (see `SceneHandle::generation`).
    Attached(Arc<SceneHandle>, usize, u64),
}

/// A particle or boundary body (SudoDEM `Body`).
#[pyclass(name = "Body", module = "sudodem._core")]
pub struct PyBody {
    /// The data.
    pub inner: Mutex<BodyInner>,
}

/// Run `$body` with `$b: &mut Body<$D>`; for attached bodies the scene is locked meanwhile.
macro_rules! body_do {
    ($slf:expr, $py:expr, $b:ident, $D:ident => $body:expr) => {{
        let mut g = $slf.inner.lock().unwrap();
        let att = match &*g {
            BodyInner::Attached(h, id, gen) => Some((h.clone(), *id, *gen)),
            _ => None,
        };
        match att {
            Some((h, id, gen)) => {
                drop(g);
                crate::python::body::check_generation(&h, id, gen)?;
                let mut sg = h.lock($py);
                match &mut *sg {
                    AnyScene::D3(s) => {
                        #[allow(dead_code)]
                        type $D = D3;
                        let n = s.bodies.len();
                        let $b = s.bodies.get_mut(id).ok_or_else(|| {
                            PyIndexError::new_err(format!("body #{id} no longer exists (O has {n} bodies)"))
                        })?;
                        $body
                    }
                    AnyScene::D2(s) => {
                        #[allow(dead_code)]
                        type $D = D2;
                        let n = s.bodies.len();
                        let $b = s.bodies.get_mut(id).ok_or_else(|| {
                            PyIndexError::new_err(format!("body #{id} no longer exists (O has {n} bodies)"))
                        })?;
                        $body
                    }
                }
            }
            None => match &mut *g {
                BodyInner::Own3($b, _) => {
                    #[allow(dead_code)]
                    type $D = D3;
                    $body
                }
                BodyInner::Own2($b, _) => {
                    #[allow(dead_code)]
                    type $D = D2;
                    $body
                }
                BodyInner::Attached(..) => unreachable!(),
            },
        }
    }};
}
pub(crate) use body_do;

/// A body view made before `O.reset()`/`O.load` must not act on the new scene's body of that id.
pub fn check_generation(h: &SceneHandle, id: usize, gen: u64) -> PyResult<()> {
    if h.generation.load(std::sync::atomic::Ordering::SeqCst) != gen {
        return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
            "this Body object refers to body #{id} of a scene that has since been reset or replaced by O.load; \
             get the body again with O.bodies[{id}]"
        )));
    }
    Ok(())
}

impl PyBody {
    /// Tell the scene (if any) that the body changed how it is bounded or integrated.
    pub fn bump(&self, py: Python<'_>) {
        let h = match &*self.inner.lock().unwrap() {
            BodyInner::Attached(h, _, _) => Some(h.clone()),
            _ => None,
        };
        if let Some(h) = h {
            let mut g = h.lock(py);
            crate::with_scene!(&mut *g, s, D => s.bodies_changed());
        }
    }
    /// A view on body `id` of a scene.
    pub fn attached(h: Arc<SceneHandle>, id: usize) -> Self {
        let gen = h.generation.load(std::sync::atomic::Ordering::SeqCst);
        PyBody { inner: Mutex::new(BodyInner::Attached(h, id, gen)) }
    }
}

#[pymethods]
impl PyBody {
    /// Body id (-1 if not in a scene).
    #[getter]
    fn id(&self) -> i64 {
        match &*self.inner.lock().unwrap() {
            BodyInner::Attached(_, id, _) => *id as i64,
            _ => -1,
        }
    }
    /// The dynamic state.
    #[getter]
    fn state(slf: Bound<'_, Self>) -> PyState {
        PyState { body: slf.unbind() }
    }
    /// The shape (`Sphere`, `Wall`, `Disk`).
    #[getter]
    fn shape(slf: Bound<'_, Self>) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let kind = {
            let b = slf.borrow();
            body_do!(b, py, body, D => Ok::<_, PyErr>(body.shape.kind()))?
        };
        let owner = slf.unbind();
        Ok(match kind {
            crate::shape::ShapeKind::Sphere => Py::new(py, PySphere { body: owner })?.into_any(),
            crate::shape::ShapeKind::Disk => Py::new(py, PyDisk { body: owner })?.into_any(),
            crate::shape::ShapeKind::Wall => Py::new(py, PyWall { body: owner })?.into_any(),
            crate::shape::ShapeKind::Superellipsoid => {
                Py::new(py, super::superquadrics::PySuperquadrics { body: owner })?.into_any()
            }
            crate::shape::ShapeKind::PolySuperellipsoid => {
                Py::new(py, super::superquadrics::PyPolySuperellipsoid { body: owner })?.into_any()
            }
            crate::shape::ShapeKind::GjkParticle => Py::new(py, super::gjk::PyGjkParticle { body: owner })?.into_any(),
            crate::shape::ShapeKind::Facet => Py::new(py, super::gjk::PyFacet { body: owner })?.into_any(),
            crate::shape::ShapeKind::Capsule => Py::new(py, super::capsule::PyCapsule { body: owner })?.into_any(),
            crate::shape::ShapeKind::Fwall => Py::new(py, super::fwall::PyFwall { body: owner })?.into_any(),
            crate::shape::ShapeKind::Superellipse => {
                Py::new(py, super::superellipse::PySuperellipse { body: owner })?.into_any()
            }
            crate::shape::ShapeKind::Clump => Py::new(py, super::clump::PyClump { body: owner })?.into_any(),
            crate::shape::ShapeKind::TriElement => Py::new(py, super::fem::PyTriElement { body: owner })?.into_any(),
        })
    }
    /// Material id in `O.materials`.
    #[getter]
    fn material(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let h_id = match &*self.inner.lock().unwrap() {
            BodyInner::Attached(h, id, gen) => {
                check_generation(h, *id, *gen)?;
                Some((h.clone(), *id))
            }
            BodyInner::Own3(_, m) | BodyInner::Own2(_, m) => {
                return Ok(m.as_ref().map(|m| m.clone_ref(py)).unwrap_or_else(|| py.None()))
            }
        };
        let (h, id) = h_id.unwrap();
        let mid = {
            let mut g = h.lock(py);
            crate::with_scene!(&mut *g, s, D => s.bodies.get(id).map(|b| b.material))
        };
        let mats = h.py_materials.lock().unwrap();
        Ok(mid.and_then(|m| mats.get(m)).map(|m| m.clone_ref(py)).unwrap_or_else(|| py.None()))
    }
    /// Alias of `material`.
    #[getter]
    fn mat(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.material(py)
    }
    /// Integrated by the Newton integrator.
    #[getter]
    fn dynamic(&self, py: Python<'_>) -> PyResult<bool> {
        body_do!(self, py, b, D => Ok(b.dynamic))
    }
    #[setter]
    fn set_dynamic(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = super::values::arg_bool(v, "Body.dynamic")?;
        body_do!(self, py, b, D => {
            if v && b.shape.deforms() {
                return Err(PyValueError::new_err(
                    "dynamic = True: a membrane triangle cannot be dynamic (FEMdriver moves its nodes)",
                ));
            }
            if v && !(b.state.mass > 0.0) {
                return Err(PyValueError::new_err("dynamic = True needs a body with mass > 0"));
            }
            b.dynamic = v;
            Ok::<(), PyErr>(())
        })?;
        self.bump(py);
        Ok(())
    }
    /// Group mask (bodies interact when their masks share a bit).
    #[getter]
    fn mask(&self, py: Python<'_>) -> PyResult<i32> {
        body_do!(self, py, b, D => Ok(b.mask))
    }
    #[setter]
    fn set_mask(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = super::values::arg_int(v, "Body.mask", i32::MIN as i64, i32::MAX as i64)? as i32;
        body_do!(self, py, b, D => { b.mask = v; Ok::<(), PyErr>(()) })?;
        self.bump(py);
        Ok(())
    }
    /// Alias of `mask`.
    #[getter]
    #[pyo3(name = "groupMask")]
    fn group_mask(&self, py: Python<'_>) -> PyResult<i32> {
        self.mask(py)
    }
    /// Takes part in contact detection.
    #[getter]
    fn bounded(&self, py: Python<'_>) -> PyResult<bool> {
        body_do!(self, py, b, D => Ok(b.bounded))
    }
    #[setter]
    fn set_bounded(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = super::values::arg_bool(v, "Body.bounded")?;
        body_do!(self, py, b, D => { b.bounded = v; Ok::<(), PyErr>(()) })?;
        self.bump(py);
        Ok(())
    }
    /// Rotation integrated with the full Euler equations.
    #[getter]
    fn aspherical(&self, py: Python<'_>) -> PyResult<bool> {
        body_do!(self, py, b, D => Ok(b.aspherical))
    }
    #[setter]
    fn set_aspherical(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = super::values::arg_bool(v, "Body.aspherical")?;
        body_do!(self, py, b, D => { b.aspherical = v; Ok(()) })
    }
    /// Whether the body is a clump (its shape is a `Clump`).
    #[getter]
    #[pyo3(name = "isClump")]
    fn is_clump(&self, py: Python<'_>) -> PyResult<bool> {
        body_do!(self, py, b, D => Ok::<_, PyErr>(b.shape.kind() == crate::shape::ShapeKind::Clump))
    }
    /// Whether the body is a member of a clump.
    #[getter]
    #[pyo3(name = "isClumpMember")]
    fn is_clump_member(&self, py: Python<'_>) -> PyResult<bool> {
        body_do!(self, py, b, D => Ok::<_, PyErr>(b.clump.is_some()))
    }
    /// Neither a clump nor a clump member.
    #[getter]
    #[pyo3(name = "isStandalone")]
    fn is_standalone(&self, py: Python<'_>) -> PyResult<bool> {
        Ok(!self.is_clump(py)? && !self.is_clump_member(py)?)
    }
    /// Id of the clump this body belongs to; -1 (SudoDEM's `Body.ID_NONE`) for a standalone body;
    /// a clump's own id for a clump (as YADE).
    #[getter]
    #[pyo3(name = "clumpId")]
    fn clump_id(&self, py: Python<'_>) -> PyResult<i64> {
        body_do!(self, py, b, D => Ok::<_, PyErr>(match b.clump {
            Some(c) => c as i64,
            None if b.shape.kind() == crate::shape::ShapeKind::Clump => b.id as i64,
            None => -1,
        }))
    }
    /// The real interactions (touching contacts) of this body, as `Interaction` objects
    /// (`i.id1`, `i.id2`, `i.geom`, `i.phys`), as SudoDEM's `Body.intrs()`.
    fn intrs(&self, py: Python<'_>) -> PyResult<Vec<super::views::PyInteraction>> {
        let (h, id) = match &*self.inner.lock().unwrap() {
            BodyInner::Attached(h, id, gen) => {
                check_generation(h, *id, *gen)?;
                (h.clone(), *id as u32)
            }
            _ => return Ok(vec![]),
        };
        let pairs: Vec<(u32, u32)> = {
            let mut g = h.lock(py);
            crate::with_scene!(&mut *g, s, D => s.interactions.list.iter().filter(|i| i.is_real() && (i.id1 == id || i.id2 == id)).map(|i| (i.id1, i.id2)).collect())
        };
        Ok(pairs.into_iter().map(|(a, b)| super::views::PyInteraction::new(h.clone(), a, b)).collect())
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let id = self.id();
        body_do!(self, py, b, D => Ok(format!("<Body #{} {} at {:?}>", id, b.shape.kind().name(), b.state.pos.to_vec())))
    }
}

/// Dynamic state of a body (SudoDEM `State`); `pos` is the mass centre.
#[pyclass(name = "State", module = "sudodem._core")]
pub struct PyState {
    body: Py<PyBody>,
}

const STATE_ATTRS: &[&str] =
    &["pos", "vel", "angVel", "ori", "refPos", "refOri", "inertia", "angMom", "mass", "blockedDOFs", "isDamped"];

fn state_get<D: DimPy>(py: Python<'_>, st: &State<D>, name: &str) -> PyResult<Option<Py<PyAny>>> {
    Ok(Some(match name {
        "pos" => D::v_to_py(py, &st.pos)?,
        "vel" => D::v_to_py(py, &st.vel)?,
        "angVel" => D::a_to_py(py, &st.ang_vel)?,
        "ori" => D::r_to_py(py, &st.ori)?,
        "refPos" => D::v_to_py(py, &st.ref_pos)?,
        "refOri" => D::r_to_py(py, &st.ref_ori)?,
        "inertia" => D::a_to_py(py, &st.inertia)?,
        "angMom" => D::a_to_py(py, &st.angular_momentum())?,
        "mass" => st.mass.into_pyobject(py)?.into_any().unbind(),
        "blockedDOFs" => st.blocked_string().into_pyobject(py)?.into_any().unbind(),
        "isDamped" => st.is_damped.into_pyobject(py)?.to_owned().into_any().unbind(),
        _ => return Ok(None),
    }))
}

fn state_set<D: DimPy>(st: &mut State<D>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let what = format!("State.{name}");
    match name {
        "pos" => st.pos = D::v_from_py(v, &what)?,
        "vel" => st.vel = D::v_from_py(v, &what)?,
        "angVel" => st.ang_vel = D::a_from_py(v, &what)?,
        "ori" => st.ori = D::r_from_py(v, &what)?,
        "refPos" => st.ref_pos = D::v_from_py(v, &what)?,
        "refOri" => st.ref_ori = D::r_from_py(v, &what)?,
        "inertia" => {
            let i = D::a_from_py(v, &what)?;
            for k in 0..<<D as Dim>::A as Linear>::LEN {
                if !(i.get(k) > 0.0) {
                    return Err(PyValueError::new_err(format!(
                        "State.inertia component {} = {} is out of range: must be > 0",
                        k,
                        i.get(k)
                    )));
                }
            }
            st.inertia = i;
        }
        "mass" => {
            let m = super::values::arg_f64(v, "State.mass")?;
            if !(m.is_finite() && m > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "State.mass = {m} is out of range: must be a finite number > 0"
                )));
            }
            st.mass = m;
        }
        "blockedDOFs" => {
            let s: String = v.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "State.blockedDOFs must be a string of the letters '{}', got {}",
                    D::DOF_LETTERS,
                    super::values::type_name(v)
                ))
            })?;
            st.blocked = State::<D>::parse_blocked(&s).map_err(sim_err)?
        }
        "isDamped" => st.is_damped = super::values::arg_bool(v, "State.isDamped")?,
        _ => return Ok(false),
    }
    Ok(true)
}

#[pymethods]
impl PyState {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => state_get::<D>(py, &body.state, name))?
            .ok_or_else(|| pyo3::exceptions::PyAttributeError::new_err(format!("State has no attribute '{name}'")))
    }
    fn __setattr__(&self, py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let b = self.body.borrow(py);
        if body_do!(b, py, body, D => state_set::<D>(&mut body.state, name, v))? {
            Ok(())
        } else {
            Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "State has no attribute '{name}' (allowed: {})",
                STATE_ATTRS.join(", ")
            )))
        }
    }
    fn __dir__(&self) -> Vec<&'static str> {
        let mut v = STATE_ATTRS.to_vec();
        v.push("displ");
        v.push("rot");
        v
    }
    /// Rotation from `refOri` as a rotation vector (axis·angle; the angle in 2D).
    fn rot(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => <D as DimPy>::rot_delta_py(py, &body.state.ori, &body.state.ref_ori))
    }
    /// Displacement from `refPos`.
    fn displ(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => <D as DimPy>::v_to_py(py, &(body.state.pos - body.state.ref_pos)))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => Ok(format!("<State pos={:?} vel={:?} mass={}>", body.state.pos.to_vec(), body.state.vel.to_vec(), body.state.mass)))
    }
}

/// Sphere shape (view on a body).
#[pyclass(name = "Sphere", module = "sudodem._core")]
pub struct PySphere {
    pub(crate) body: Py<PyBody>,
}
/// Disk shape, 2D (view on a body).
#[pyclass(name = "Disk", module = "sudodem._core")]
pub struct PyDisk {
    pub(crate) body: Py<PyBody>,
}
/// Infinite axis-aligned wall (view on a body).
#[pyclass(name = "Wall", module = "sudodem._core")]
pub struct PyWall {
    pub(crate) body: Py<PyBody>,
}

fn radius_of<D: Space>(b: &Body<D>) -> PyResult<f64> {
    b.shape.equivalent_radius().ok_or_else(|| PyValueError::new_err("shape has no radius"))
}

macro_rules! ball_shape {
    ($t:ident) => {
        #[pymethods]
        impl $t {
            /// Radius.
            #[getter]
            fn radius(&self, py: Python<'_>) -> PyResult<f64> {
                let b = self.body.borrow(py);
                body_do!(b, py, body, D => radius_of(body))
            }
            #[setter]
            fn set_radius(&self, py: Python<'_>, r: &Bound<'_, PyAny>) -> PyResult<()> {
                let r = super::values::arg_f64(r, "radius")?;
                if !(r.is_finite() && r > 0.0) {
                    return Err(PyValueError::new_err(format!("radius = {r} is out of range: must be a finite number > 0")));
                }
                let b = self.body.borrow(py);
                body_do!(b, py, body, D => {
                    set_ball_radius(&mut body.shape, r);
                    Ok::<(), PyErr>(())
                })?;
                b.bump(py);
                Ok(())
            }
        }
    };
}
ball_shape!(PySphere);
ball_shape!(PyDisk);

/// Change the radius of a ball shape (sphere or disk).
pub trait BallRadius {
    /// Set the radius if the shape is a ball.
    fn set_ball(&mut self, r: f64);
}
impl BallRadius for Shape3 {
    fn set_ball(&mut self, r: f64) {
        if let Shape3::Sphere(s) = self {
            s.radius = r;
        }
    }
}
impl BallRadius for Shape2 {
    fn set_ball(&mut self, r: f64) {
        if let Shape2::Disk(s) = self {
            s.radius = r;
        }
    }
}
fn set_ball_radius<S: BallRadius>(s: &mut S, r: f64) {
    s.set_ball(r)
}

/// The wall of a shape, if it is one.
pub trait AsWall {
    /// Wall parameters (axis, sense).
    fn wall(&self) -> Option<(usize, i32)>;
}
impl AsWall for Shape3 {
    fn wall(&self) -> Option<(usize, i32)> {
        match self {
            Shape3::Wall(w) => Some((w.axis, w.sense)),
            _ => None,
        }
    }
}
impl AsWall for Shape2 {
    fn wall(&self) -> Option<(usize, i32)> {
        match self {
            Shape2::Wall(w) => Some((w.axis, w.sense)),
            _ => None,
        }
    }
}

#[pymethods]
impl PyWall {
    /// Normal axis (0, 1, 2).
    #[getter]
    fn axis(&self, py: Python<'_>) -> PyResult<usize> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => Ok(body.shape.wall().map(|w| w.0).unwrap_or(0)))
    }
    /// Interacting side (-1, 0, +1).
    #[getter]
    fn sense(&self, py: Python<'_>) -> PyResult<i32> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => Ok(body.shape.wall().map(|w| w.1).unwrap_or(0)))
    }
}

/// Shared body options of the `utils` constructors.
pub fn finish_body<D: Space>(
    b: &mut Body<D>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<()> {
    check_mass(b)?;
    b.dynamic = dynamic.unwrap_or(!fixed);
    if fixed {
        b.dynamic = false;
    }
    b.mask = mask;
    b.shape.set_color(match color {
        Some(c) => [c.0, c.1, c.2],
        None => super::display::random_color(),
    });
    Ok(())
}

/// A particle made from sizes that pass their own checks (finite, > 0) can still get a mass or
/// inertia that is not a finite positive number (a radius of 1e300 overflows, 1e-300 underflows,
/// an aspect ratio of 1e10 loses a moment of inertia): refuse it here, naming what went wrong,
/// instead of letting a body with NaN or zero inertia into a scene.
fn check_mass<D: Space>(b: &Body<D>) -> PyResult<()> {
    use crate::shape::ShapeGeometry;
    let k = b.shape.kind();
    if k.is_boundary() {
        return Ok(());
    }
    let st = &b.state;
    let what = k.name();
    if !(st.mass.is_finite() && st.mass > 0.0) {
        return Err(PyValueError::new_err(format!(
            "this {what}'s sizes and the material's density give a mass of {}: they must give a finite mass > 0 \
             (sizes far from 1e-100..1e100 m over- or underflow)",
            st.mass
        )));
    }
    for i in 0..<D::A as Linear>::LEN {
        let x = st.inertia.get(i);
        if !(x.is_finite() && x > 0.0) {
            return Err(PyValueError::new_err(format!(
                "this {what}'s sizes give a principal moment of inertia of {x}: every moment must be finite and > 0 \
                 (sizes of very different magnitudes, e.g. an aspect ratio above ~1e8, lose a moment)"
            )));
        }
    }
    if !D::rot_is_finite(&st.ori) {
        return Err(PyValueError::new_err(format!(
            "this {what}'s principal axes could not be computed (its inertia is not finite)"
        )));
    }
    Ok(())
}

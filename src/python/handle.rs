//! The shared scene behind `O`: a mutex-protected 2D or 3D scene plus the state of a
//! background run, and the dimension-specific conversions of values to and from Python.

use super::values::{extract_arr, extract_quat, Quaternion, Vector2, Vector3};
use crate::error::SimError;
use crate::math::{Real, D2, D3};
use crate::scene::Scene;
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use crate::space::Space;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

/// A 2D or 3D scene.
pub enum AnyScene {
    /// 3D.
    D3(Scene<D3>),
    /// 2D.
    D2(Scene<D2>),
}

/// Run `$body` with `$s` bound to the scene and `$D` to its dimension type.
#[macro_export]
macro_rules! with_scene {
    ($any:expr, $s:ident, $D:ident => $body:expr) => {
        match $any {
            $crate::python::handle::AnyScene::D3($s) => {
                #[allow(dead_code)]
                type $D = $crate::math::D3;
                $body
            }
            $crate::python::handle::AnyScene::D2($s) => {
                #[allow(dead_code)]
                type $D = $crate::math::D2;
                $body
            }
        }
    };
}

/// The scene shared by `O`, the body/material/engine proxies and the run thread.
pub struct SceneHandle {
    /// The scene.
    pub scene: Mutex<AnyScene>,
    /// Set to ask a running loop to stop at the end of the current step.
    pub stop: AtomicBool,
    /// A run is in progress.
    pub running: AtomicBool,
    /// Threads waiting for the scene lock (the run loop lets them in between slices).
    pub waiters: AtomicUsize,
    /// The background run thread.
    pub thread: Mutex<Option<JoinHandle<()>>>,
    /// Error raised by a background run, re-raised by `O.wait()`.
    pub error: Mutex<Option<PyErr>>,
    /// The Python engine objects, in the order of the scene's engine list.
    pub py_engines: Mutex<Vec<Py<PyAny>>>,
    /// An engine list assigned from inside the running loop (a PyRunner or a `doneHook`): the
    /// Python objects, applied by the driver at the end of the current step (as YADE does).
    pub pending_engines: Mutex<Option<Vec<Py<PyAny>>>>,
    /// The Python material objects, by material id.
    pub py_materials: Mutex<Vec<Py<PyAny>>>,
    /// Bumped when the scene is replaced (`O.reset()`, `O.load`): body and interaction views made
    /// before refuse to act on the new scene's bodies of the same ids.
    pub generation: std::sync::atomic::AtomicU64,
    /// Iteration at which the current run ends (`u64::MAX`: unbounded or no run).
    pub run_target: std::sync::atomic::AtomicU64,
    /// 2 or 3.
    pub dim: usize,
}

impl SceneHandle {
    /// A handle on an empty scene of dimension `dim`.
    pub fn new(dim: usize) -> Arc<Self> {
        let scene = if dim == 2 { AnyScene::D2(Scene::new()) } else { AnyScene::D3(Scene::new()) };
        Arc::new(SceneHandle {
            scene: Mutex::new(scene),
            stop: AtomicBool::new(false),
            running: AtomicBool::new(false),
            waiters: AtomicUsize::new(0),
            thread: Mutex::new(None),
            error: Mutex::new(None),
            py_engines: Mutex::new(vec![]),
            pending_engines: Mutex::new(None),
            py_materials: Mutex::new(vec![]),
            run_target: std::sync::atomic::AtomicU64::new(u64::MAX),
            generation: std::sync::atomic::AtomicU64::new(0),
            dim,
        })
    }

    /// Lock the scene from a thread holding the GIL, releasing the GIL while waiting.
    pub fn lock<'a>(&'a self, py: Python<'_>) -> MutexGuard<'a, AnyScene> {
        if let Ok(g) = self.scene.try_lock() {
            return g;
        }
        self.waiters.fetch_add(1, Ordering::SeqCst);
        let g = loop {
            match self.scene.try_lock() {
                Ok(g) => break g,
                Err(std::sync::TryLockError::Poisoned(p)) => break p.into_inner(),
                Err(_) => py.detach(|| std::thread::sleep(Duration::from_micros(50))),
            }
        };
        self.waiters.fetch_sub(1, Ordering::SeqCst);
        g
    }

    /// Lock the scene from a thread that does not hold the GIL.
    pub fn lock_nogil(&self) -> MutexGuard<'_, AnyScene> {
        self.scene.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// Turn an engine error into a Python exception.
pub fn sim_err(e: SimError) -> PyErr {
    let e = match e {
        SimError::OutOfRange { name, value, allowed } if name == "dt" => {
            SimError::OutOfRange { name: "O.dt".into(), value, allowed }
        }
        e => e,
    };
    // The core speaks of the scene's materials; scripts know them as O.materials.
    let msg = e
        .to_string()
        .replace("a material of the scene", "a material in O.materials")
        .replace("but the scene has ", "but O.materials has ");
    match e {
        SimError::NonFinite(_) => PyRuntimeError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// Dimension-specific conversions between engine values and Python objects.
pub trait DimPy: Space {
    /// A position-like vector to Python (`Vector3` / `Vector2`).
    fn v_to_py(py: Python<'_>, v: &Self::V) -> PyResult<Py<PyAny>>;
    /// A position-like vector from Python.
    fn v_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::V>;
    /// An angular quantity to Python (`Vector3` / float).
    fn a_to_py(py: Python<'_>, a: &Self::A) -> PyResult<Py<PyAny>>;
    /// An angular quantity from Python.
    fn a_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::A>;
    /// An orientation to Python (`Quaternion` / angle in radians).
    fn r_to_py(py: Python<'_>, r: &Self::R) -> PyResult<Py<PyAny>>;
    /// An orientation from Python.
    fn r_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::R>;
    /// Rotation from `r0` to `r` as a rotation vector (3D: axis·angle; 2D: the angle).
    fn rot_delta_py(py: Python<'_>, r: &Self::R, r0: &Self::R) -> PyResult<Py<PyAny>>;
    /// Components of a vector as a slice-like array of length 3 (2D pads with 0).
    fn v3(v: &Self::V) -> [Real; 3];
    /// Components of an angular quantity padded to 3 (2D: (0, 0, w)).
    fn a3(a: &Self::A) -> [Real; 3];
}

impl DimPy for D3 {
    fn v_to_py(py: Python<'_>, v: &Self::V) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, Vector3::from_arr([v.x, v.y, v.z]))?.into_any())
    }
    fn v_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::V> {
        Ok(extract_arr::<3>(obj, what)?.into())
    }
    fn a_to_py(py: Python<'_>, a: &Self::A) -> PyResult<Py<PyAny>> {
        Self::v_to_py(py, a)
    }
    fn a_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::A> {
        Self::v_from_py(obj, what)
    }
    fn r_to_py(py: Python<'_>, r: &Self::R) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, Quaternion { q: *r })?.into_any())
    }
    fn r_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::R> {
        extract_quat(obj, what)
    }
    fn rot_delta_py(py: Python<'_>, r: &Self::R, r0: &Self::R) -> PyResult<Py<PyAny>> {
        let d = (r * r0.inverse()).scaled_axis();
        Self::v_to_py(py, &d)
    }
    fn v3(v: &Self::V) -> [Real; 3] {
        [v.x, v.y, v.z]
    }
    fn a3(a: &Self::A) -> [Real; 3] {
        [a.x, a.y, a.z]
    }
}

impl DimPy for D2 {
    fn v_to_py(py: Python<'_>, v: &Self::V) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, Vector2::from_arr([v.x, v.y]))?.into_any())
    }
    fn v_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::V> {
        Ok(extract_arr::<2>(obj, what)?.into())
    }
    fn a_to_py(py: Python<'_>, a: &Self::A) -> PyResult<Py<PyAny>> {
        Ok(a.into_pyobject(py)?.into_any().unbind())
    }
    fn a_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::A> {
        let x: f64 = obj
            .extract()
            .map_err(|_| pyo3::exceptions::PyTypeError::new_err(format!("{what}: expected a number (2D)")))?;
        super::values::finite(x, what)
    }
    fn r_to_py(py: Python<'_>, r: &Self::R) -> PyResult<Py<PyAny>> {
        Ok(r.angle().into_pyobject(py)?.into_any().unbind())
    }
    fn r_from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Self::R> {
        let x: f64 = obj.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!("{what}: expected an angle in radians (2D)"))
        })?;
        Ok(nalgebra::UnitComplex::new(super::values::finite(x, what)?))
    }
    fn rot_delta_py(py: Python<'_>, r: &Self::R, r0: &Self::R) -> PyResult<Py<PyAny>> {
        Ok((r * r0.inverse()).angle().into_pyobject(py)?.into_any().unbind())
    }
    fn v3(v: &Self::V) -> [Real; 3] {
        [v.x, v.y, 0.0]
    }
    fn a3(a: &Self::A) -> [Real; 3] {
        [0.0, 0.0, *a]
    }
}

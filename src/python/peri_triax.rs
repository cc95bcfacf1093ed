//! `PeriTriaxController` seen from Python: YADE's and SudoDEM2D's attribute names over
//! [`crate::engine::PeriTriaxController`]; its `doneHook` runs in the namespace of the script
//! that created the controller.

use super::compression::nonneg;
use super::engines::{caller_globals, detached, vec_arg, vec_to_py, PyEngine};
use super::values::{arg_bool, arg_f64, arg_int};
use crate::engine::{Engine, PeriIsoCompressor, PeriTriaxController};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::IntoPyObjectExt;

/// The value of attribute `name` (None: no such attribute).
pub(crate) fn get_attr(py: Python<'_>, c: &PeriTriaxController, dim: usize, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let o = |x: Py<PyAny>| Ok(Some(x));
    match name {
        "dynCell" => o(c.dyn_cell.into_py_any(py)?),
        "goal" => o(vec_to_py(py, &c.goal, dim)?),
        "stressMask" => o(c.stress_mask.into_py_any(py)?),
        "maxStrainRate" => o(vec_to_py(py, &c.max_strain_rate, dim)?),
        "maxUnbalanced" => o(c.max_unbalanced.into_py_any(py)?),
        "absStressTol" => o(c.abs_stress_tol.into_py_any(py)?),
        "relStressTol" => o(c.rel_stress_tol.into_py_any(py)?),
        "growDamping" => o(c.grow_damping.into_py_any(py)?),
        "globUpdate" => o(c.glob_update.into_py_any(py)?),
        "doneHook" => o(c.done_hook.as_str().into_py_any(py)?),
        "z_dim" => o(c.z_dim.into_py_any(py)?),
        "stress" => o(vec_to_py(py, &c.stress, dim)?),
        "strain" => o(vec_to_py(py, &c.strain, dim)?),
        "strainRate" => o(vec_to_py(py, &c.strain_rate, dim)?),
        "stiff" => o(vec_to_py(py, &c.stiff, dim)?),
        "currUnbalanced" => o(c.curr_unbalanced.into_py_any(py)?),
        "externalWork" => o(c.external_work.into_py_any(py)?),
        "stressTensor" => {
            let m = py.import("sudodem.minieigen")?;
            let t = &c.stress_tensor;
            let v = if dim == 2 {
                m.getattr("Matrix2")?.call1((t[0][0], t[0][1], t[1][0], t[1][1]))?
            } else {
                let flat: Vec<f64> = t.iter().flatten().copied().collect();
                m.getattr("Matrix3")?.call1(pyo3::types::PyTuple::new(py, flat)?)?
            };
            o(v.unbind())
        }
        "mass" => o(f64::NAN.into_py_any(py)?),
        _ => Ok(None),
    }
}

/// Set attribute `name` (false: no such settable attribute).
pub(crate) fn set_attr(c: &mut PeriTriaxController, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match name {
        "dynCell" => c.dyn_cell = arg_bool(v, name)?,
        "goal" => c.goal = vec_arg(v, name)?,
        "stressMask" => c.stress_mask = arg_int(v, name, 0, 7)? as u32,
        "maxStrainRate" => {
            let r = vec_arg(v, name)?;
            if r.iter().any(|x| *x < 0.0) {
                return Err(PyValueError::new_err(format!("maxStrainRate = {r:?} is out of range: must be >= 0")));
            }
            c.max_strain_rate = r;
        }
        "maxUnbalanced" => c.max_unbalanced = nonneg(v, name)?,
        "absStressTol" => c.abs_stress_tol = nonneg(v, name)?,
        "relStressTol" => c.rel_stress_tol = nonneg(v, name)?,
        "growDamping" => {
            let x = arg_f64(v, name)?;
            if !(0.0..1.0).contains(&x) {
                return Err(PyValueError::new_err(format!("growDamping = {x} is out of range: must be in [0, 1)")));
            }
            c.grow_damping = x;
        }
        "globUpdate" => c.glob_update = arg_int(v, name, 1, i64::MAX)? as u64,
        "doneHook" => {
            let s: String = v.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "doneHook must be a string (Python code), got {}",
                    super::values::type_name(v)
                ))
            })?;
            v.py().import("builtins")?.getattr("compile")?.call1((s.as_str(), "<doneHook>", "exec"))?;
            c.done_hook = s;
            c.reached = false;
        }
        "z_dim" => {
            let x = arg_f64(v, name)?;
            if !(x.is_finite() && x > 0.0) {
                return Err(PyValueError::new_err(format!("z_dim = {x} is out of range: must be a finite number > 0")));
            }
            c.z_dim = x;
        }
        "mass" | "maxBodySpan" => {} // accepted: the controller needs no cell mass (module docs)
        _ => return Ok(false),
    }
    Ok(true)
}

/// `PeriTriaxController(dynCell=False, goal=0, stressMask=0, maxStrainRate=1, maxUnbalanced=1e-4,
/// absStressTol=1e3, relStressTol=3e-5, growDamping=0.25, globUpdate=5, doneHook='', z_dim=1)`:
/// stress (compression negative) or true-strain control of the periodic cell along its axes;
/// `doneHook` runs (in the creating script's namespace) when the goals are reached. Read-only:
/// `stress`, `strain`, `strainRate`, `stiff`, `stressTensor`, `currUnbalanced`, `externalWork`.
/// The servo: the crate's `sudodem::engine::PeriTriaxController` documentation.
#[pyclass(name = "PeriTriaxController", module = "sudodem._core", extends = PyEngine)]
pub struct PyPeriTriaxController {
    globals: Py<PyDict>,
}

#[pymethods]
impl PyPeriTriaxController {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::PeriTriax(Box::default());
        let globals = caller_globals(py)?;
        Ok(PyClassInitializer::from(detached(e, kwargs, "PeriTriaxController", vec![], &[])?)
            .add_subclass(Self { globals }))
    }
}

/// Run the `doneHook` of a periodic controller (from the simulation loop), in the namespace of
/// the script that created it; false when `e` is not one.
pub fn run_hook(e: &Bound<'_, PyAny>) -> PyResult<bool> {
    let py = e.py();
    let (base, globals) = if let Ok(c) = e.cast::<PyPeriTriaxController>() {
        (c.as_super().clone(), c.borrow().globals.clone_ref(py))
    } else if let Ok(c) = e.cast::<PyPeriIsoCompressor>() {
        (c.as_super().clone(), c.borrow().globals.clone_ref(py))
    } else if let Ok(c) = e.cast::<super::peri3d::PyPeri3dController>() {
        (c.as_super().clone(), c.borrow().globals.clone_ref(py))
    } else {
        return Ok(false);
    };
    let hook = base.borrow().with(py, |s, _| match &s.engine {
        Engine::PeriTriax(c) => Ok(c.done_hook.clone()),
        Engine::PeriIso(c) => Ok(c.servo.done_hook.clone()),
        Engine::Peri3d(c) => Ok(c.done_hook.clone()),
        _ => Ok(String::new()),
    })?;
    if !hook.is_empty() {
        let code = py.import("builtins")?.getattr("compile")?.call1((hook.as_str(), "<doneHook>", "exec"))?;
        py.import("builtins")?.getattr("exec")?.call1((code, globals))?;
    }
    Ok(true)
}

/// The value of a `PeriIsoCompressor` attribute (None: no such attribute).
pub(crate) fn iso_get_attr(
    py: Python<'_>,
    c: &PeriIsoCompressor,
    dim: usize,
    name: &str,
) -> PyResult<Option<Py<PyAny>>> {
    let o = |x: Py<PyAny>| Ok(Some(x));
    match name {
        "stresses" => o(c.stresses.clone().into_py_any(py)?),
        "state" => o(c.state.into_py_any(py)?),
        "keepProportions" => o(c.keep_proportions.into_py_any(py)?),
        "sigma" => o(c.sigma.into_py_any(py)?),
        "maxStrainRate" => o(c.servo.max_strain_rate[0].into_py_any(py)?),
        "globalUpdateInt" => o(c.servo.glob_update.into_py_any(py)?),
        "charLen" | "maxSpan" => o((-1.0f64).into_py_any(py)?),
        "avgStiffness" => o((c.servo.stiff[..dim].iter().sum::<f64>() / dim as f64).into_py_any(py)?),
        "dynCell" | "goal" | "stressMask" | "strainRate" | "strain" => Ok(None),
        _ => get_attr(py, &c.servo, dim, name),
    }
}

/// Set a `PeriIsoCompressor` attribute (false: no such settable attribute).
pub(crate) fn iso_set_attr(c: &mut PeriIsoCompressor, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match name {
        "stresses" => {
            let s: Vec<f64> = v.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "stresses must be a list of numbers [Pa], got {}",
                    super::values::type_name(v)
                ))
            })?;
            if s.iter().any(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "stresses = {s:?} must be finite numbers [Pa] (compression negative)"
                )));
            }
            c.stresses = s;
            c.state = 0;
        }
        "state" => c.state = arg_int(v, name, 0, i64::MAX)? as usize,
        "keepProportions" => c.keep_proportions = arg_bool(v, name)?,
        "maxStrainRate" => {
            let x = arg_f64(v, name)?;
            if !(x.is_finite() && x > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "maxStrainRate = {x} is out of range: must be a finite number > 0 [1/s]"
                )));
            }
            c.servo.max_strain_rate = [x; 3];
        }
        "globalUpdateInt" => c.servo.glob_update = arg_int(v, name, 1, i64::MAX)? as u64,
        "charLen" | "maxSpan" => {
            arg_f64(v, name)?; // accepted: the strain rate is capped by maxStrainRate
        }
        "goal" | "stressMask" | "dynCell" => return Ok(false),
        _ => return set_attr(&mut c.servo, name, v),
    }
    Ok(true)
}

/// `PeriIsoCompressor(stresses=[], keepProportions=True, maxUnbalanced=1e-4, doneHook='',
/// maxStrainRate=0.5, relStressTol=1e-3, growDamping=0.25, globalUpdateInt=5, z_dim=1)`: YADE's
/// isotropic compression of the periodic cell through `stresses` (Pa, compression negative), the
/// next once the current holds within `relStressTol` with the unbalanced force below
/// `maxUnbalanced`; `doneHook` after the last. Read-only `state`, `sigma` (mean stress),
/// `currUnbalanced`, `stress`, `avgStiffness`. `charLen`, `maxSpan` are accepted (the rate is
/// capped by `maxStrainRate`, our attribute).
#[pyclass(name = "PeriIsoCompressor", module = "sudodem._core", extends = PyEngine)]
pub struct PyPeriIsoCompressor {
    globals: Py<PyDict>,
}

#[pymethods]
impl PyPeriIsoCompressor {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::PeriIso(Box::default());
        let globals = caller_globals(py)?;
        Ok(PyClassInitializer::from(detached(e, kwargs, "PeriIsoCompressor", vec![], &[])?)
            .add_subclass(Self { globals }))
    }
}

//! `Peri3dController` seen from Python: YADE's attribute names over
//! [`crate::engine::Peri3dController`]; its `doneHook` runs in the namespace of the script that
//! created the controller.

use super::compression::nonneg;
use super::engines::{caller_globals, detached, PyEngine};
use super::values::{arg_f64, arg_int, extract_arr, type_name};
use crate::engine::peri3d::Voigt6;
use crate::engine::{Engine, Peri3dController};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use pyo3::IntoPyObjectExt;

const PATHS: [&str; 6] = ["xxPath", "yyPath", "zzPath", "yzPath", "zxPath", "xyPath"];

fn vector6(py: Python<'_>, v: &Voigt6) -> PyResult<Py<PyAny>> {
    let m = py.import("sudodem.minieigen")?;
    Ok(m.getattr("Vector6")?.call1(PyTuple::new(py, v)?)?.unbind())
}

fn vector6i(py: Python<'_>, v: [i64; 6]) -> PyResult<Py<PyAny>> {
    let m = py.import("sudodem.minieigen")?;
    Ok(m.getattr("Vector6i")?.call1(PyTuple::new(py, v)?)?.unbind())
}

/// The path's couples as minieigen `Vector2`s.
fn path_to_py(py: Python<'_>, p: &[(f64, f64)]) -> PyResult<Py<PyAny>> {
    let v2 = py.import("sudodem.minieigen")?.getattr("Vector2")?;
    let items: Vec<Bound<'_, PyAny>> = p.iter().map(|&(t, v)| v2.call1((t, v))).collect::<PyResult<_>>()?;
    items.into_py_any(py)
}

/// The value of attribute `name` (None: no such attribute).
pub(crate) fn get_attr(py: Python<'_>, c: &Peri3dController, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let o = |x: Py<PyAny>| Ok(Some(x));
    let masked = |stress: bool| -> Voigt6 {
        std::array::from_fn(|i| if c.stress_controlled(i) == stress { c.goal[i] } else { 0.0 })
    };
    let (ps, pe): (Vec<usize>, Vec<usize>) = (0..6).partition(|&i| c.stress_controlled(i));
    let padded = |v: &[usize]| -> [i64; 6] { std::array::from_fn(|k| v.get(k).map_or(0, |&x| x as i64)) };
    match name {
        "goal" => o(vector6(py, &c.goal)?),
        "stressMask" => o(c.stress_mask.into_py_any(py)?),
        "nSteps" => o(c.n_steps.into_py_any(py)?),
        "mod" => o(c.modifier.into_py_any(py)?),
        "maxStrainRate" => o(c.max_strain_rate.into_py_any(py)?),
        "maxStrain" => o(c.max_strain.into_py_any(py)?),
        "youngEstimation" => o(c.young_estimation.into_py_any(py)?),
        "poissonEstimation" => o(c.poisson_estimation.into_py_any(py)?),
        "doneHook" => o(c.done_hook.as_str().into_py_any(py)?),
        "stress" => o(vector6(py, &c.stress)?),
        "strain" => o(vector6(py, &c.strain)?),
        "strainRate" => o(vector6(py, &c.strain_rate)?),
        "stressRate" => o(vector6(py, &c.stress_rate)?),
        "stressIdeal" => o(vector6(py, &c.stress_ideal)?),
        "progress" => o(c.progress.into_py_any(py)?),
        "stressGoal" => o(vector6(py, &masked(true))?),
        "strainGoal" => o(vector6(py, &masked(false))?),
        "ps" => o(vector6i(py, padded(&ps))?),
        "pe" => o(vector6i(py, padded(&pe))?),
        "lenPs" => o(ps.len().into_py_any(py)?),
        "lenPe" => o(pe.len().into_py_any(py)?),
        "pathSizes" => o(vector6i(py, std::array::from_fn(|i| c.paths[i].len().max(1) as i64))?),
        "pathsCounter" => {
            // the index of the segment each path is in at the current progress
            let k = std::array::from_fn(|i| {
                let p = &c.paths[i];
                let t_end = p.last().map_or(1.0, |x| x.0);
                p.iter().take_while(|x| x.0 / t_end < c.progress).count() as i64
            });
            o(vector6i(py, k)?)
        }
        _ => match PATHS.iter().position(|p| *p == name) {
            Some(i) => {
                let p = if c.paths[i].is_empty() { vec![(1.0, 1.0)] } else { c.paths[i].clone() };
                o(path_to_py(py, &p)?)
            }
            None => Ok(None),
        },
    }
}

/// A path: a sequence of couples (t, v), t non-decreasing and ≥ 0, the last t > 0 and v ≠ 0.
fn path_arg(v: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<(f64, f64)>> {
    let err = || {
        PyTypeError::new_err(format!(
            "{name} must be a sequence of couples (t, value), e.g. [(0.5, 1), (1, 0.2)], got {}",
            type_name(v)
        ))
    };
    let items: Vec<Bound<'_, PyAny>> = v.try_iter().map_err(|_| err())?.collect::<PyResult<_>>()?;
    let mut p = Vec::with_capacity(items.len());
    for it in &items {
        let [t, x] = extract_arr::<2>(it, name)?;
        p.push((t, x));
    }
    let bad = |why: &str| Err(PyValueError::new_err(format!("{name} = {p:?} is out of range: {why}")));
    if p.is_empty() {
        return bad("needs at least one couple (t, value)");
    }
    if p.iter().any(|x| x.0 < 0.0) || p.windows(2).any(|w| w[1].0 < w[0].0) {
        return bad("the times must be >= 0 and non-decreasing");
    }
    let (t_end, v_end) = *p.last().unwrap();
    if t_end <= 0.0 || v_end == 0.0 {
        return bad("the last couple is the end state (nSteps, goal): its time must be > 0 and its value non-zero");
    }
    Ok(p)
}

/// Set attribute `name` (false: no such settable attribute).
pub(crate) fn set_attr(c: &mut Peri3dController, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match name {
        "goal" => c.goal = extract_arr::<6>(v, name)?,
        "stressMask" => c.stress_mask = arg_int(v, name, 0, 63)? as u32,
        "nSteps" => c.n_steps = arg_int(v, name, 1, i64::MAX)? as u64,
        "mod" => {
            let x = arg_f64(v, name)?;
            if !(0.0..1.0).contains(&x) {
                return Err(PyValueError::new_err(format!("mod = {x} is out of range: must be in [0, 1)")));
            }
            c.modifier = x;
        }
        "maxStrainRate" | "youngEstimation" => {
            let x = arg_f64(v, name)?;
            if !(x > 0.0) {
                return Err(PyValueError::new_err(format!("{name} = {x} is out of range: must be > 0")));
            }
            if name == "maxStrainRate" {
                c.max_strain_rate = x;
            } else {
                c.young_estimation = x;
            }
        }
        "maxStrain" => c.max_strain = nonneg(v, name)?,
        "poissonEstimation" => {
            let x = arg_f64(v, name)?;
            if !(-1.0 < x && x < 0.5) {
                return Err(PyValueError::new_err(format!(
                    "poissonEstimation = {x} is out of range: must be in (-1, 0.5)"
                )));
            }
            c.poisson_estimation = x;
        }
        "doneHook" => {
            let s: String = v.extract().map_err(|_| {
                PyTypeError::new_err(format!("doneHook must be a string (Python code), got {}", type_name(v)))
            })?;
            v.py().import("builtins")?.getattr("compile")?.call1((s.as_str(), "<doneHook>", "exec"))?;
            c.done_hook = s;
        }
        "progress" => {
            // YADE lets a script restart the path: progress = 0 rewinds it
            let x = arg_f64(v, name)?;
            if !(0.0..=1.0).contains(&x) {
                return Err(PyValueError::new_err(format!("progress = {x} is out of range: must be in [0, 1]")));
            }
            c.steps = (x * c.n_steps as f64).round() as u64;
            c.progress = x;
            c.done = false;
        }
        _ => match PATHS.iter().position(|p| *p == name) {
            Some(i) => c.paths[i] = path_arg(v, name)?,
            None => return Ok(false),
        },
    }
    Ok(true)
}

/// `Peri3dController(goal=Vector6.Zero, stressMask=0, nSteps=1000, mod=0.1, maxStrainRate=1e3,
/// maxStrain=1e6, youngEstimation=1e20, poissonEstimation=0.25, xxPath..xyPath=[(1, 1)],
/// doneHook='')`: YADE's control of the six components (xx, yy, zz, yz, zx, xy; engineering
/// shear strains) of the stress (compression negative) or strain of a 3D periodic cell along
/// piecewise-linear paths over `nSteps` steps; bit I of `stressMask` makes component I a stress.
/// Read-only: `stress`, `strain`, `strainRate`, `stressRate`, `stressIdeal`, `progress`,
/// `stressGoal`, `strainGoal`, `ps`, `pe`, `lenPs`, `lenPe`, `pathSizes`, `pathsCounter`. The
/// predictor: the crate's `sudodem::engine::peri3d` documentation.
#[pyclass(name = "Peri3dController", module = "sudodem._core", extends = PyEngine)]
pub struct PyPeri3dController {
    pub(crate) globals: Py<PyDict>,
}

#[pymethods]
impl PyPeri3dController {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::Peri3d(Box::default());
        let globals = caller_globals(py)?;
        Ok(PyClassInitializer::from(detached(e, kwargs, "Peri3dController", vec![], &[])?)
            .add_subclass(Self { globals }))
    }
}

//! `CompressionEngine` seen from Python: SudoDEM's attribute names over
//! [`crate::engine::CompressionEngine`].

use super::engines::{detached, PyEngine};
use super::values::{arg_bool, arg_f64, arg_int, Vector3};
use crate::engine::{CompressionEngine, Engine};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// SudoDEM's names of the `*_wall_activated` flags, in body order.
const ACTIVATED: [&str; 6] = [
    "left_wall_activated",
    "right_wall_activated",
    "front_wall_activated",
    "back_wall_activated",
    "bottom_wall_activated",
    "top_wall_activated",
];

const GOALS: [&str; 3] = ["goalx", "goaly", "goalz"];
const SIZE0: [&str; 3] = ["width0", "depth0", "height0"];
const SIZE: [&str; 3] = ["width", "depth", "height"];

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, x: T) -> PyResult<Option<Py<PyAny>>> {
    use pyo3::IntoPyObjectExt;
    Ok(Some(x.into_py_any(py)?))
}

/// The value of attribute `name` (None: no such attribute).
pub(crate) fn get_attr(py: Python<'_>, c: &CompressionEngine, name: &str) -> PyResult<Option<Py<PyAny>>> {
    if let Some(a) = GOALS.iter().position(|&n| n == name) {
        return obj(py, c.goal[a]);
    }
    if let Some(a) = SIZE0.iter().position(|&n| n == name) {
        return obj(py, c.size0[a]);
    }
    if let Some(a) = SIZE.iter().position(|&n| n == name) {
        return obj(py, c.size[a]);
    }
    if let Some(k) = ACTIVATED.iter().position(|&n| n == name) {
        return obj(py, c.wall_activated[k]);
    }
    match name {
        "gain_alpha" => obj(py, c.gain_alpha),
        "max_vel" => obj(py, c.max_vel),
        "f_threshold" => obj(py, c.f_threshold),
        "fmin_threshold" => obj(py, c.fmin_threshold),
        "unbf_tol" => obj(py, c.unbf_tol),
        "iterate_num_max" => obj(py, c.iterate_num_max),
        "solve_num_max" => obj(py, c.solve_num_max),
        "z_servo" => obj(py, c.z_servo),
        "shearMode" => obj(py, c.shear_mode),
        "target_strain" => obj(py, c.target_strain),
        "ramp_interval" => obj(py, c.ramp_interval),
        "ramp_chunks" => obj(py, c.ramp_chunks),
        "continueFlag" => obj(py, c.continue_flag),
        "echo_interval" => obj(py, c.echo_interval),
        "savedata_interval" => obj(py, c.savedata_interval),
        "file" => obj(py, c.file.as_str()),
        "hydroStrain" => obj(py, c.hydro_strain),
        "hydroStrainRate" => obj(py, c.hydro_strain_rate),
        "UnbalancedForce" => obj(py, c.unbalanced_force),
        "externalWork" => obj(py, c.external_work),
        "cubic_specimen" => obj(py, true),
        "interStressControl" => obj(py, false),
        _ => Ok(None),
    }
}

/// A number ≥ 0 (finite).
pub(crate) fn nonneg(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let x = arg_f64(v, what)?;
    if !(x.is_finite() && x >= 0.0) {
        return Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be a finite number >= 0")));
    }
    Ok(x)
}

/// A number > 0 (finite).
fn positive(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let x = arg_f64(v, what)?;
    if !(x.is_finite() && x > 0.0) {
        return Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be a finite number > 0")));
    }
    Ok(x)
}

/// Set attribute `name` (false: no such settable attribute).
pub(crate) fn set_attr(c: &mut CompressionEngine, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let count = |what: &str| arg_int(v, what, 0, i64::MAX).map(|x| x as u64);
    if let Some(a) = GOALS.iter().position(|&n| n == name) {
        let x = arg_f64(v, name)?;
        if a == 2 && !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "goalz = {x} is out of range: must be finite (the goal stress [Pa], compression positive, while \
                 z_servo = True; the axial strain rate [1/s] when z_servo = False)"
            )));
        }
        if !x.is_finite() || (a < 2 && x < 0.0) {
            return Err(PyValueError::new_err(format!(
                "{name} = {x} is out of range: must be a finite stress >= 0 [Pa]; CompressionEngine takes compression \
                 as positive (e.g. {name} = 1e5 for 100 kPa)"
            )));
        }
        c.goal[a] = x;
        return Ok(true);
    }
    if let Some(a) = SIZE0.iter().position(|&n| n == name) {
        c.size0[a] = nonneg(v, name)?;
        return Ok(true);
    }
    if let Some(k) = ACTIVATED.iter().position(|&n| n == name) {
        c.wall_activated[k] = arg_bool(v, name)?;
        return Ok(true);
    }
    match name {
        "gain_alpha" => {
            let x = positive(v, name)?;
            if x > 1.0 {
                return Err(PyValueError::new_err(format!("gain_alpha = {x} is out of range: must be in (0, 1]")));
            }
            c.gain_alpha = x;
        }
        "max_vel" => c.max_vel = positive(v, name)?,
        "f_threshold" => c.f_threshold = positive(v, name)?,
        "fmin_threshold" => c.fmin_threshold = positive(v, name)?,
        "unbf_tol" => c.unbf_tol = positive(v, name)?,
        "iterate_num_max" => c.iterate_num_max = arg_int(v, name, 1, i64::MAX)? as u64,
        "solve_num_max" => c.solve_num_max = count(name)?,
        "z_servo" => c.z_servo = arg_bool(v, name)?,
        "shearMode" => c.shear_mode = arg_int(v, name, 1, 2)? as u32,
        "target_strain" => c.target_strain = positive(v, name)?,
        "ramp_interval" => c.ramp_interval = count(name)?,
        "ramp_chunks" => c.ramp_chunks = arg_int(v, name, 1, i64::MAX)? as u64,
        "continueFlag" => c.continue_flag = arg_bool(v, name)?,
        "echo_interval" => c.echo_interval = count(name)?,
        "savedata_interval" => c.savedata_interval = count(name)?,
        "file" => {
            c.file = v.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "file must be a string (a file name), got {}",
                    super::values::type_name(v)
                ))
            })?
        }
        "hydroStrain" => c.hydro_strain = arg_bool(v, name)?,
        "hydroStrainRate" => c.hydro_strain_rate = super::values::finite(arg_f64(v, name)?, name)?,
        "cubic_specimen" => {
            if !arg_bool(v, name)? {
                return Err(PyValueError::new_err(
                    "cubic_specimen = False (the cylindrical specimen with wall_radius) is not available in sudodem yet: \
                     only the box of six walls",
                ));
            }
        }
        "interStressControl" => {
            if arg_bool(v, name)? {
                return Err(PyValueError::new_err("interStressControl = True is not available in sudodem yet"));
            }
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// `CompressionEngine(goalx=0, goaly=0, goalz=0, gain_alpha=0.5, max_vel=1, f_threshold=0.01,
/// fmin_threshold=0.01, unbf_tol=0.01, iterate_num_max=100, solve_num_max=2000, z_servo=True,
/// shearMode=1, target_strain=0.15, ramp_interval=10000, ramp_chunks=400, continueFlag=False,
/// *_wall_activated=True, echo_interval=1000, savedata_interval=12, file='recordData',
/// hydroStrain=False, hydroStrainRate=0)`: SudoDEM's servo-controlled box of the walls 0–5
/// (left x, right x, front y, back y, bottom z, top z). Stresses and strains are compression
/// positive. Consolidation servoes the walls to `goalx, goaly, goalz` \[Pa\] and stops the run
/// (saving `final_con.xml.bz2`) when consolidated; with `z_servo=False`, `goalz` is the axial
/// strain rate \[1/s\] of a drained (`shearMode=1`) or constant-volume (`shearMode=2`) triaxial
/// compression that stops at `target_strain`. Read-only: `width, depth, height`,
/// `UnbalancedForce`, `externalWork`. Place it between `InteractionLoop` and `NewtonIntegrator`.
/// Formulas: the crate's `sudodem::engine::CompressionEngine` documentation.
#[pyclass(name = "CompressionEngine", module = "sudodem._core", extends = PyEngine)]
pub struct PyCompressionEngine;

#[pymethods]
impl PyCompressionEngine {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::Compression(Box::default());
        Ok(PyClassInitializer::from(detached(e, kwargs, "CompressionEngine", vec![], &[])?).add_subclass(Self))
    }

    /// The mean stress on the two walls of each axis, `Vector3(σx, σy, σz)` \[Pa\], compression
    /// positive (measured at the engine's last step).
    #[pyo3(name = "getStress")]
    fn get_stress(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Vector3> {
        slf.as_super().with(py, |s, _| match &s.engine {
            Engine::Compression(c) => Ok(Vector3::from_arr(c.axis_stress())),
            _ => Err(PyValueError::new_err("not a CompressionEngine")),
        })
    }
}

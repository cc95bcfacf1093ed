//! `FlexCompressionEngine` seen from Python: SudoDEM's attribute names over
//! [`crate::engine::FlexCompressionEngine`].

use super::engines::{detached, PyEngine};
use super::values::{arg_bool, arg_f64, arg_int, finite, Vector3};
use crate::engine::{Engine, FlexCompressionEngine};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// SudoDEM attributes accepted for compatibility that have no effect in sudodem's flexible-membrane
/// test (they belong to its rigid-cylinder mode or its internal bookkeeping).
const NO_EFFECT: [&str; 16] = [
    "wall_radius",
    "wall_fix",
    "keepRigid",
    "stiffnessUpdateInterval",
    "stressMask",
    "alpha",
    "wall_equal_tol",
    "majorF_tol",
    "wall_max_vel",
    "step_interval",
    "Sphere_on",
    "debug",
    "total_incr",
    "outinfo_interval",
    "Key",
    "frictionAngleDegree",
];

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, x: T) -> PyResult<Option<Py<PyAny>>> {
    use pyo3::IntoPyObjectExt;
    Ok(Some(x.into_py_any(py)?))
}

/// The value of attribute `name` (None: no such attribute).
pub(crate) fn get_attr(py: Python<'_>, c: &FlexCompressionEngine, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let e = c.strains();
    match name {
        "goalr" => obj(py, c.goalr),
        "goalz" => obj(py, c.goalz),
        "gain_alpha" => obj(py, c.gain_alpha),
        "max_vel" => obj(py, c.max_vel),
        "f_threshold" => obj(py, c.f_threshold),
        "unbf_tol" => obj(py, c.unbf_tol),
        "iterate_num_max" => obj(py, c.iterate_num_max),
        "solve_num_max" => obj(py, c.solve_num_max),
        "z_servo" => obj(py, c.z_servo),
        "target_strain" => obj(py, c.target_strain),
        "ramp_interval" => obj(py, c.ramp_interval),
        "ramp_chunks" => obj(py, c.ramp_chunks),
        "echo_interval" => obj(py, c.echo_interval),
        "savedata_interval" => obj(py, c.savedata_interval),
        "file" => obj(py, c.file.as_str()),
        "bottom_wall_activated" => obj(py, c.plate_activated[0]),
        "top_wall_activated" => obj(py, c.plate_activated[1]),
        "Confining" => obj(py, c.confining),
        "isFlexible" => obj(py, c.is_flexible),
        "height" => obj(py, c.height),
        "height0" => obj(py, c.start[0]),
        "wall_radius0" => obj(py, c.start[2]),
        "radius" => obj(py, c.radius),
        "UnbalancedForce" => obj(py, c.unbalanced_force),
        "externalWork" => obj(py, c.external_work),
        "strain" => obj(py, (e[0], e[1], e[2])),
        "hydroStrain" | "updateFrictionAngle" => obj(py, false),
        "hydroStrainRate" | "shearRate" | "currentStrainRate2" => obj(py, 0.0),
        _ => Ok(None),
    }
}

fn positive(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let x = arg_f64(v, what)?;
    if !(x.is_finite() && x > 0.0) {
        return Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be a finite number > 0")));
    }
    Ok(x)
}

/// Set attribute `name` (false: no such settable attribute).
pub(crate) fn set_attr(c: &mut FlexCompressionEngine, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let count = |what: &str| arg_int(v, what, 0, i64::MAX).map(|x| x as u64);
    if NO_EFFECT.contains(&name) {
        return Ok(true);
    }
    match name {
        "goalr" => {
            let x = finite(arg_f64(v, name)?, name)?;
            if x < 0.0 {
                return Err(PyValueError::new_err(format!(
                    "goalr = {x} is out of range: must be a confining pressure >= 0 [Pa] (compression positive)"
                )));
            }
            c.goalr = x;
        }
        "goalz" => c.goalz = finite(arg_f64(v, name)?, name)?,
        "gain_alpha" => {
            let x = positive(v, name)?;
            if x > 1.0 {
                return Err(PyValueError::new_err(format!("gain_alpha = {x} is out of range: must be in (0, 1]")));
            }
            c.gain_alpha = x;
        }
        "max_vel" => c.max_vel = positive(v, name)?,
        "f_threshold" => c.f_threshold = positive(v, name)?,
        "fmin_threshold" => {
            positive(v, name)?;
        }
        "unbf_tol" => c.unbf_tol = positive(v, name)?,
        "iterate_num_max" => c.iterate_num_max = arg_int(v, name, 1, i64::MAX)? as u64,
        "solve_num_max" => c.solve_num_max = count(name)?,
        "z_servo" => c.z_servo = arg_bool(v, name)?,
        "target_strain" => c.target_strain = positive(v, name)?,
        "ramp_interval" => c.ramp_interval = count(name)?,
        "ramp_chunks" => c.ramp_chunks = arg_int(v, name, 1, i64::MAX)? as u64,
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
        "bottom_wall_activated" => c.plate_activated[0] = arg_bool(v, name)?,
        "top_wall_activated" => c.plate_activated[1] = arg_bool(v, name)?,
        "Confining" => c.confining = arg_bool(v, name)?,
        "isFlexible" => c.is_flexible = arg_bool(v, name)?,
        "hydroStrain" | "updateFrictionAngle" => {
            if arg_bool(v, name)? {
                return Err(PyValueError::new_err(format!(
                    "{name} = True is not available in sudodem's FlexCompressionEngine (change the friction with \
                     utils.setContactFriction)"
                )));
            }
        }
        "hydroStrainRate" | "shearRate" | "currentStrainRate2" => {
            finite(arg_f64(v, name)?, name)?;
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// `FlexCompressionEngine(goalr=0, goalz=0, isFlexible=False, z_servo=True, gain_alpha=0.5,
/// max_vel=1, f_threshold=0.05, unbf_tol=0.5, iterate_num_max=100, target_strain=0.15,
/// ramp_interval=10000, ramp_chunks=400, echo_interval=10, savedata_interval=12,
/// file='recordData', bottom_wall_activated=True, top_wall_activated=True, Confining=True)`: the
/// triaxial test of a cylindrical specimen in a flexible membrane (set `isFlexible=True`; the
/// rigid-cylinder mode is not available). The specimen stands between two `utils.wall`s of axis z
/// inside a `CylindricalWall` membrane moved by a `FEMdriver`; `goalr` \[Pa\] is applied to the
/// membrane as a follower pressure; the plates servo the axial stress to `goalz` \[Pa\] and the run
/// stops when consolidated; with `z_servo=False`, `goalz` is the axial strain rate \[1/s\] of a
/// drained compression that stops at `target_strain`. Compression positive. `getStress()`,
/// `getBoxVolume()`, `getParticleVolume()`, `fix_wall()`, `free_wall()`; read-only `height`,
/// `height0`, `radius` (√(V/(πh))), `wall_radius0`, `strain` (axial, radial, volumetric),
/// `UnbalancedForce`, `externalWork`. Place it after `InteractionLoop`, before `FEMdriver`.
/// Formulas: the crate's `sudodem::engine::FlexCompressionEngine` documentation.
#[pyclass(name = "FlexCompressionEngine", module = "sudodem._core", extends = PyEngine)]
pub struct PyFlexCompressionEngine;

#[pymethods]
impl PyFlexCompressionEngine {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::FlexCompression(Box::default());
        Ok(PyClassInitializer::from(detached(e, kwargs, "FlexCompressionEngine", vec![], &[])?).add_subclass(Self))
    }
    /// `Vector3(σr, σr, σz)` \[Pa\], compression positive: the lateral stress the particles press
    /// the membrane with and the axial stress on the plates (measured at the engine's last step).
    #[pyo3(name = "getStress")]
    fn get_stress(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Vector3> {
        slf.as_super().with(py, |s, _| match &s.engine {
            Engine::FlexCompression(c) => Ok(Vector3::from_arr([c.stress[0], c.stress[0], c.stress[1]])),
            _ => Err(PyValueError::new_err("not a FlexCompressionEngine")),
        })
    }
    /// Volume enclosed by the membrane and the plates \[m³\] (at the engine's last step).
    #[pyo3(name = "getBoxVolume")]
    fn get_box_volume(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<f64> {
        slf.as_super().with(py, |s, _| match &s.engine {
            Engine::FlexCompression(c) => Ok(c.volume),
            _ => Err(PyValueError::new_err("not a FlexCompressionEngine")),
        })
    }
    /// Total volume of the particles of the scene \[m³\].
    #[pyo3(name = "getParticleVolume")]
    fn get_particle_volume(&self, py: Python<'_>) -> PyResult<f64> {
        let h = super::omega::global(3);
        let g = h.lock(py);
        match &*g {
            super::handle::AnyScene::D3(s) => Ok(FlexCompressionEngine::particle_volume(&s.bodies)),
            super::handle::AnyScene::D2(_) => Ok(0.0),
        }
    }
    /// Hold the plates still (the membrane keeps its pressure).
    fn fix_wall(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<()> {
        slf.as_super().with(py, |s, _| {
            if let Engine::FlexCompression(c) = &mut s.engine {
                c.plates_fixed = true;
            }
            Ok(())
        })
    }
    /// Let the plates move again.
    fn free_wall(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<()> {
        slf.as_super().with(py, |s, _| {
            if let Engine::FlexCompression(c) = &mut s.engine {
                c.plates_fixed = false;
            }
            Ok(())
        })
    }
}

//! Body constructors (`_sphere`, `_disk`, `_wall`) and module-level functions of `sudodem._core`
//! (`_unbalanced_force`, `_kinetic_energy`, `setNumThreads`).

use super::body::{finish_body, BodyInner, PyBody};
use super::handle::sim_err;
use super::material::PyMaterial;
use super::omega::global;
use super::values::{extract_arr, finite, type_name};
use crate::math::{Dim, Linear, D2, D3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Density of a Python material object (TypeError for anything else).
pub(crate) fn mat_density(py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<f64> {
    let pm = m
        .cast::<PyMaterial>()
        .map_err(|_| PyTypeError::new_err(format!("material must be a Material, got {}", type_name(m))))?;
    pm.borrow().with(py, |m, _| Ok(m.density()))
}

/// A sphere body (not yet in the scene): `_sphere(center, radius, material, ...)`.
#[pyfunction]
#[pyo3(signature = (center, radius, material, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _sphere(
    py: Python<'_>,
    center: &Bound<'_, PyAny>,
    radius: f64,
    material: &Bound<'_, PyAny>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let c = extract_arr::<3>(center, "center")?;
    let rho = mat_density(py, material)?;
    let shape = crate::shape::Sphere::new(radius).map_err(sim_err)?;
    let m = rho * shape.volume();
    let st = crate::body::State::<D3> {
        pos: c.into(),
        mass: m,
        inertia: nalgebra::Vector3::repeat(shape.sphere_inertia(m)),
        ..Default::default()
    };
    let mut b = crate::body::Body::new(crate::shape::Shape3::Sphere(shape), 0, st);
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

/// Many spheres at once, appended to the 3D scene (`utils.spheres`): centres an (n, 3) array,
/// radii an (n,) array or one number, one material (appended to `O.materials` if it is not
/// there); returns the new ids as an (n,) array. Every sphere gets the checks of `_sphere`; an
/// error names the row and leaves the scene unchanged.
#[pyfunction]
#[pyo3(signature = (centers, radii, material, fixed = false, mask = 1, color = None))]
pub fn _spheres<'py>(
    py: Python<'py>,
    centers: numpy::PyReadonlyArray2<'py, f64>,
    radii: &Bound<'py, PyAny>,
    material: &Bound<'py, PyAny>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, numpy::PyArray1<i64>>> {
    use numpy::{IntoPyArray, PyArrayMethods};
    let c = centers.as_array();
    if c.ncols() != 3 {
        return Err(PyValueError::new_err(format!("centers has shape {:?}: must be (n, 3)", c.shape())));
    }
    let n = c.nrows();
    let r: Vec<f64> = if let Ok(x) = radii.extract::<f64>() {
        vec![x; n]
    } else {
        let a = radii.cast::<numpy::PyArray1<f64>>().map_err(|_| {
            PyTypeError::new_err(format!("radii must be a number or a 1-d float array, got {}", type_name(radii)))
        })?;
        let v = a.readonly().as_array().to_vec();
        if v.len() != n {
            return Err(PyValueError::new_err(format!("radii has {} values for {n} centers", v.len())));
        }
        v
    };
    let rho = mat_density(py, material)?;
    let h = global(3);
    let mid = super::containers::material_index(py, &h, material)?;
    let mut bodies = Vec::with_capacity(n);
    for k in 0..n {
        let p = [c[(k, 0)], c[(k, 1)], c[(k, 2)]];
        if !p.iter().all(|x| x.is_finite()) {
            return Err(PyValueError::new_err(format!("centers[{k}] = {p:?} is not finite")));
        }
        let shape = crate::shape::Sphere::new(r[k])
            .map_err(|e| PyValueError::new_err(format!("radii[{k}]: {}", sim_err(e).value(py))))?;
        let m = rho * shape.volume();
        let st = crate::body::State::<D3> {
            pos: p.into(),
            mass: m,
            inertia: nalgebra::Vector3::repeat(shape.sphere_inertia(m)),
            ..Default::default()
        };
        let mut b = crate::body::Body::new(crate::shape::Shape3::Sphere(shape), mid, st);
        finish_body(&mut b, None, fixed, mask, color)
            .map_err(|e| PyValueError::new_err(format!("sphere {k}: {}", e.value(py))))?;
        bodies.push(b);
    }
    let mut g = h.lock(py);
    let super::handle::AnyScene::D3(s) = &mut *g else {
        return Err(PyTypeError::new_err("utils.spheres makes 3D spheres: this is a 2D scene"));
    };
    for b in &bodies {
        s.validate_body(b).map_err(sim_err)?;
    }
    let first = s.bodies.len() as i64;
    s.bodies.reserve(n);
    for b in bodies {
        s.add_body(b).map_err(sim_err)?;
    }
    Ok((first..first + n as i64).collect::<Vec<i64>>().into_pyarray(py))
}

/// A disk body, 2D (not yet in the scene).
#[pyfunction]
#[pyo3(signature = (center, radius, material, z_dim = 1.0, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _disk(
    py: Python<'_>,
    center: &Bound<'_, PyAny>,
    radius: f64,
    material: &Bound<'_, PyAny>,
    z_dim: f64,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let c = extract_arr::<2>(center, "center")?;
    if !(z_dim.is_finite() && z_dim > 0.0) {
        return Err(PyValueError::new_err(format!("z_dim = {z_dim} is out of range: must be a finite number > 0")));
    }
    let rho = mat_density(py, material)?;
    let shape = crate::shape::Sphere::new(radius).map_err(sim_err)?;
    let m = rho * shape.area() * z_dim;
    let st = crate::body::State::<D2> { pos: c.into(), mass: m, inertia: shape.disk_inertia(m), ..Default::default() };
    let mut b = crate::body::Body::new(crate::shape::Shape2::Disk(shape), 0, st);
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own2(b, Some(material.clone().unbind()))) })
}

/// A wall body (not yet in the scene); `dim` is 2 or 3.
#[pyfunction]
#[pyo3(signature = (position, axis, sense, material, dim = 3, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _wall(
    position: &Bound<'_, PyAny>,
    axis: i64,
    sense: i64,
    material: &Bound<'_, PyAny>,
    dim: usize,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    if !(0..dim as i64).contains(&axis) {
        return Err(PyValueError::new_err(format!("axis = {axis} is out of range: must be 0..{} ({dim}D)", dim - 1)));
    }
    if !(-1..=1).contains(&sense) {
        return Err(PyValueError::new_err(format!("sense = {sense} is out of range: must be -1, 0 or 1")));
    }
    let p: f64 = match position.extract::<f64>() {
        Ok(x) => x,
        Err(_) => {
            if dim == 3 {
                extract_arr::<3>(position, "position")?[axis as usize]
            } else {
                extract_arr::<2>(position, "position")?[axis as usize]
            }
        }
    };
    finite(p, "position")?;
    let inner = if dim == 3 {
        let mut b = crate::utils::wall3(p, axis as usize, sense as i32, 0).map_err(sim_err)?;
        finish_body(&mut b, Some(false), true, mask, color)?;
        BodyInner::Own3(b, Some(material.clone().unbind()))
    } else {
        let mut b = crate::utils::wall2(p, axis as usize, sense as i32, 0).map_err(sim_err)?;
        finish_body(&mut b, Some(false), true, mask, color)?;
        BodyInner::Own2(b, Some(material.clone().unbind()))
    };
    Ok(PyBody { inner: std::sync::Mutex::new(inner) })
}

/// Unbalanced force of the scene of dimension `dim` (see `Scene::unbalanced_force`).
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _unbalanced_force(py: Python<'_>, dim: usize) -> f64 {
    let h = global(dim);
    let mut g = h.lock(py);
    crate::with_scene!(&mut *g, s, D => { let gv = s.gravity().unwrap_or(<D as Dim>::V::zero()); s.unbalanced_force(&gv) })
}

/// Critical time step estimate of the scene of dimension `dim` and the body that gives it, or
/// None (see `Scene::critical_time_step`; `utils.PWaveTimeStep()` returns its value).
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _critical_time_step(py: Python<'_>, dim: usize) -> Option<(f64, usize)> {
    let h = global(dim);
    let g = h.lock(py);
    crate::with_scene!(&*g, s, D => s.critical_time_step())
}

/// The Rayleigh-wave time step estimate of the scene of dimension `dim` and the body giving it,
/// or None (see `Scene::rayleigh_time_step`; `utils.RayleighWaveTimeStep()` returns its value).
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _rayleigh_time_step(py: Python<'_>, dim: usize) -> Option<(f64, usize)> {
    let h = global(dim);
    let g = h.lock(py);
    crate::with_scene!(&*g, s, D => s.rayleigh_time_step())
}

/// Kinetic energy of the scene of dimension `dim`.
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _kinetic_energy(py: Python<'_>, dim: usize) -> f64 {
    let h = global(dim);
    let mut g = h.lock(py);
    crate::with_scene!(&mut *g, s, D => s.kinetic_energy())
}

/// Use `n` worker threads.
#[pyfunction]
#[pyo3(name = "setNumThreads")]
pub fn set_num_threads(n: i64) -> PyResult<()> {
    let max = crate::parallel::MAX_THREADS as i64;
    if !(1..=max).contains(&n) {
        return Err(PyValueError::new_err(format!("n = {n} is out of range: must be in [1, {max}] (worker threads)")));
    }
    crate::parallel::set_num_threads(n as usize).map_err(sim_err)
}

/// Love–Weber stress (Eq. 38, compression negative) of the scene of dimension `dim` as rows of a
/// 3×3 tensor (`volume <= 0`: the particles' box); None without particles.
#[pyfunction]
#[pyo3(signature = (dim = 3, volume = 0.0))]
pub fn _stress(py: Python<'_>, dim: usize, volume: f64) -> PyResult<Option<[[f64; 3]; 3]>> {
    if !volume.is_finite() {
        return Err(PyValueError::new_err(format!(
            "volume = {volume} is out of range: must be a finite number (<= 0: the particles' box)"
        )));
    }
    let h = global(dim);
    let g = h.lock(py);
    Ok(crate::with_scene!(&*g, s, D => crate::measure::love_weber_stress(s, Some(volume))))
}

/// Fabric tensors (all, strong, weak) of the particle contacts of the scene of dimension `dim`
/// (`threshold` NaN: the mean normal force); None without contacts.
#[pyfunction]
#[pyo3(signature = (dim = 3, threshold = f64::NAN))]
#[allow(clippy::type_complexity)]
pub fn _fabric(py: Python<'_>, dim: usize, threshold: f64) -> Option<([[f64; 3]; 3], [[f64; 3]; 3], [[f64; 3]; 3])> {
    let h = global(dim);
    let g = h.lock(py);
    crate::with_scene!(&*g, s, D => crate::measure::fabric_tensors(s, Some(threshold)))
}

/// Coordination number of the scene of dimension `dim` (see `measure::coordination_number`).
#[pyfunction]
#[pyo3(signature = (dim = 3, cutoff = 0.0, skip_free = false, consider_clumps = false))]
pub fn _coordination(
    py: Python<'_>,
    dim: usize,
    cutoff: f64,
    skip_free: bool,
    consider_clumps: bool,
) -> PyResult<Option<f64>> {
    if !(0.0..0.5).contains(&cutoff) {
        return Err(PyValueError::new_err(format!("cutoff = {cutoff} is out of range: must be in [0, 0.5)")));
    }
    let h = global(dim);
    let g = h.lock(py);
    Ok(crate::with_scene!(&*g, s, D => crate::measure::coordination_number_of(s, cutoff, skip_free, consider_clumps)))
}

/// Porosity of the scene of dimension `dim` in `volume` (`<= 0`: the particles' box).
#[pyfunction]
#[pyo3(signature = (dim = 3, volume = -1.0))]
pub fn _porosity(py: Python<'_>, dim: usize, volume: f64) -> PyResult<Option<f64>> {
    if !volume.is_finite() {
        return Err(PyValueError::new_err(format!(
            "volume = {volume} is out of range: must be a finite number (<= 0: the particles' box)"
        )));
    }
    let h = global(dim);
    let g = h.lock(py);
    Ok(crate::with_scene!(&*g, s, D => crate::measure::porosity(s, Some(volume))))
}

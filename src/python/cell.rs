//! `_core._cell_get` / `_core._cell_set` / `_core._cell_wrap`: the periodic cell of the 2D or
//! 3D scene (`O.cell`, a Python view in `sudodem._cell`; [`crate::cell`]).

use super::handle::sim_err;
use crate::cell::Mat3;
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn rows(m: &Mat3) -> Vec<Vec<f64>> {
    (0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect()).collect()
}

fn mat(v: &[f64], name: &str) -> PyResult<Mat3> {
    if v.len() != 9 {
        return Err(PyValueError::new_err(format!("{name} must have 9 entries (3×3 by rows), got {}", v.len())));
    }
    Ok(Mat3::from_row_slice(v))
}

/// The cell's state as a dict: `hSize`, `trsf`, `velGrad`, `prevVelGrad` (3×3 lists by rows),
/// `nextVelGrad` (or None), `refSize`, `homoDeform`, `periodic`.
#[pyfunction]
pub fn _cell_get<'py>(py: Python<'py>, dim: usize) -> PyResult<Bound<'py, PyDict>> {
    let h = super::omega::global(dim);
    let g = h.lock(py);
    let d = PyDict::new(py);
    crate::with_scene!(&*g, s, D => {
        let c = &s.cell;
        d.set_item("hSize", rows(&c.h))?;
        d.set_item("trsf", rows(&c.trsf))?;
        d.set_item("velGrad", rows(&c.vel_grad))?;
        d.set_item("prevVelGrad", rows(&c.prev_vel_grad))?;
        d.set_item("nextVelGrad", c.next_vel_grad.as_ref().map(rows))?;
        d.set_item("refSize", vec![c.ref_size.x, c.ref_size.y, c.ref_size.z])?;
        d.set_item("homoDeform", c.homo_deform)?;
        d.set_item("periodic", s.periodic)?;
    });
    Ok(d)
}

/// Set one attribute of the cell: `hSize`, `trsf`, `velGrad`, `nextVelGrad` (9 numbers by rows;
/// an empty list clears `nextVelGrad`), `box` (the `setBox` sizes), `refSize` (3 numbers),
/// `homoDeform` (one number), `periodic` (0/1).
#[pyfunction]
pub fn _cell_set(py: Python<'_>, dim: usize, name: &str, value: Vec<f64>) -> PyResult<()> {
    let h = super::omega::global(dim);
    let mut g = h.lock(py);
    crate::with_scene!(&mut *g, s, D => {
        // From a PyRunner or a doneHook (between two engines) the cell may change: the engines
        // after it see the new values, as in YADE.
        if name == "periodic" && s.mid_step() {
            return Err(PyValueError::new_err("cannot change O.periodic in the middle of a step"));
        }
        let c = &mut s.cell;
        match name {
            "hSize" => c.set_h(mat(&value, "hSize")?).map_err(sim_err)?,
            "trsf" => {
                let m = mat(&value, "trsf")?;
                if !(m.iter().all(|x| x.is_finite()) && m.determinant() > 0.0) {
                    return Err(PyValueError::new_err("trsf must be finite with a positive determinant"));
                }
                c.trsf = m;
            }
            "velGrad" => c.set_vel_grad(mat(&value, "velGrad")?).map_err(sim_err)?,
            "nextVelGrad" => {
                if value.is_empty() {
                    c.next_vel_grad = None;
                } else {
                    let keep = c.vel_grad;
                    c.set_vel_grad(mat(&value, "nextVelGrad")?).map_err(sim_err)?;
                    c.next_vel_grad = Some(c.vel_grad);
                    c.vel_grad = keep;
                }
            }
            "box" => c.set_box(&value).map_err(sim_err)?,
            "refSize" => {
                if value.len() != 3 || !value.iter().all(|x| x.is_finite() && *x > 0.0) {
                    return Err(PyValueError::new_err("refSize must be 3 finite numbers > 0"));
                }
                c.ref_size = crate::math::Vec3::new(value[0], value[1], value[2]);
            }
            "homoDeform" => {
                let v = value.first().copied().unwrap_or(f64::NAN);
                if !(v.fract() == 0.0 && (0.0..=3.0).contains(&v)) {
                    return Err(PyValueError::new_err(format!("homoDeform = {v} is out of range: must be 0, 1, 2 or 3")));
                }
                c.homo_deform = v as i32;
            }
            "periodic" => {
                let on = value.first().is_some_and(|v| *v != 0.0);
                if on != s.periodic {
                    s.periodic = on;
                    s.bodies_changed();
                }
            }
            _ => return Err(PyKeyError::new_err(format!("the cell has no attribute '{name}'"))),
        }
    });
    Ok(())
}

/// `O.cell.flipCell(flip)`: flip the cell to the basis H·M (`flip`: 9 integers by rows, or None
/// for the reduced basis); returns M by rows.
#[pyfunction]
#[pyo3(signature = (dim, flip=None))]
pub fn _cell_flip(py: Python<'_>, dim: usize, flip: Option<Vec<f64>>) -> PyResult<Vec<Vec<i64>>> {
    let m = match flip {
        None => None,
        Some(v) => {
            let m = mat(&v, "flip")?;
            if !m.iter().all(|x| x.fract() == 0.0 && x.abs() < 1e6) {
                return Err(PyValueError::new_err(format!("flip must be a matrix of integers, got {v:?}")));
            }
            Some(std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)] as i32)))
        }
    };
    let h = super::omega::global(dim);
    let mut g = h.lock(py);
    let m = crate::with_scene!(&mut *g, s, D => {
        if !s.periodic {
            return Err(PyValueError::new_err("flipCell needs a periodic scene (O.periodic = True)"));
        }
        s.flip_cell(m).map_err(sim_err)?
    });
    Ok(m.iter().map(|r| r.iter().map(|&x| x as i64).collect()).collect())
}

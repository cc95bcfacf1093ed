//! `_core._vtk_write`: the VTK files of the 3D or 2D scene (see `sudodem.vtk` and
//! [`crate::vtk`]); `_core._outlines2d`: the outlines of the 2D particles (PNG snapshots).

use super::handle::{sim_err, AnyScene};
use crate::vtk::{plane, record, Recorder};
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn check_resolution(resolution: i64) -> PyResult<usize> {
    if !(2..=1000).contains(&resolution) {
        return Err(PyValueError::new_err(format!("resolution = {resolution} is out of range: must be 2..1000")));
    }
    Ok(resolution as usize)
}

/// Write the VTK files of the scene of dimension `dim` (3 or 2): for each recorder
/// (`'particles'`/`'spheres'`, `'contacts'`, `'boundaries'`) `<prefix><stem>.<iteration>.<vtu|vtp>`,
/// added at `time` to the collection `<prefix><stem>.pvd`. `iteration` and `time` default to the
/// scene's `O.iter` and `O.time`. Returns the paths written.
#[pyfunction]
#[pyo3(signature = (prefix, recorders, resolution = 8, iteration = None, time = None, dim = 3))]
pub fn _vtk_write(
    py: Python<'_>,
    prefix: &str,
    recorders: Vec<String>,
    resolution: i64,
    iteration: Option<u64>,
    time: Option<f64>,
    dim: usize,
) -> PyResult<Vec<String>> {
    let resolution = check_resolution(resolution)?;
    if dim != 2 && dim != 3 {
        return Err(PyValueError::new_err(format!("dim = {dim} is out of range: must be 2 or 3")));
    }
    let recs = recorders.iter().map(|r| Recorder::parse(r)).collect::<Result<Vec<_>, _>>().map_err(sim_err)?;
    let h = super::omega::global(dim);
    let g = h.lock(py);
    let files = match &*g {
        AnyScene::D3(s) => {
            let (it, t) = (iteration.unwrap_or(s.iter), time.unwrap_or(s.time));
            py.detach(|| record(s, prefix, it, t, &recs, resolution))
        }
        AnyScene::D2(s) => {
            let (it, t) = (iteration.unwrap_or(s.iter), time.unwrap_or(s.time));
            py.detach(|| record(s, prefix, it, t, &recs, resolution))
        }
    }
    .map_err(sim_err)?;
    Ok(files.into_iter().map(|p| p.to_string_lossy().into_owned()).collect())
}

/// The outlines of the 2D scene's particles (walls left out): a list of `(id, vertices)` with
/// `vertices` an `(n, 2)` array, `n = 4·resolution`, counter-clockwise
/// ([`crate::vtk::plane::outline`]); wrapped into the cell of a periodic scene.
#[pyfunction]
#[pyo3(signature = (resolution = 16))]
pub fn _outlines2d(py: Python<'_>, resolution: i64) -> PyResult<Vec<(usize, Py<PyArray2<f64>>)>> {
    let n = plane::vertices_per_body(check_resolution(resolution)?);
    let h = super::omega::global(2);
    let g = h.lock(py);
    let AnyScene::D2(s) = &*g else { return Err(PyValueError::new_err("outlines are for the 2D scene")) };
    let mut out = vec![];
    for b in s.bodies.iter().filter(|b| !b.erased) {
        if let Some(poly) = plane::outline(&b.shape, &b.state, n) {
            let w = s.wrap_offset(&b.state.pos);
            let rows: Vec<Vec<f64>> = poly.iter().map(|p| vec![p.x + w.x, p.y + w.y]).collect();
            out.push((b.id, PyArray2::from_vec2(py, &rows)?.unbind()));
        }
    }
    Ok(out)
}

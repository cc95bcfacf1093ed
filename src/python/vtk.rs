//! `_core._vtk_write`: the VTK files of the 3D scene (see `sudodem.vtk` and [`crate::vtk`]).

use super::handle::{sim_err, AnyScene};
use crate::vtk::{record, Recorder};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Write the VTK files of the 3D scene: for each recorder (`'particles'`/`'spheres'`,
/// `'contacts'`, `'boundaries'`) `<prefix><stem>.<iteration>.<vtu|vtp>`, added at `time` to the
/// collection `<prefix><stem>.pvd`. `iteration` and `time` default to the scene's `O.iter` and
/// `O.time`. Returns the paths written.
#[pyfunction]
#[pyo3(signature = (prefix, recorders, resolution = 8, iteration = None, time = None))]
pub fn _vtk_write(
    py: Python<'_>,
    prefix: &str,
    recorders: Vec<String>,
    resolution: i64,
    iteration: Option<u64>,
    time: Option<f64>,
) -> PyResult<Vec<String>> {
    if !(2..=1000).contains(&resolution) {
        return Err(PyValueError::new_err(format!("resolution = {resolution} is out of range: must be 2..1000")));
    }
    let recs = recorders.iter().map(|r| Recorder::parse(r)).collect::<Result<Vec<_>, _>>().map_err(sim_err)?;
    let h = super::omega::global(3);
    let g = h.lock(py);
    let AnyScene::D3(s) = &*g else {
        return Err(PyValueError::new_err("VTK output is for the 3D scene"));
    };
    let (it, t) = (iteration.unwrap_or(s.iter), time.unwrap_or(s.time));
    let files = py.detach(|| record(s, prefix, it, t, &recs, resolution as usize)).map_err(sim_err)?;
    Ok(files.into_iter().map(|p| p.to_string_lossy().into_owned()).collect())
}

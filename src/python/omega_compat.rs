//! The parts of SudoDEM's `Omega` that scripts call beyond running and saving: `stopAtTime`,
//! `resetTime()`, `labeledEngine(label)`, `lsTmp()`, `tmpToFile(fileName, mark)`.

use super::omega::{tmp_store, write_atomically, Omega};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::Ordering;

#[pymethods]
impl Omega {
    /// Stop the run at the end of the first step whose time reaches this value (0: off).
    #[getter]
    #[pyo3(name = "stopAtTime")]
    fn stop_at_time(&self, py: Python<'_>) -> f64 {
        let g = self.h.lock(py);
        crate::with_scene!(&*g, s, D => s.stop_at_time)
    }
    #[setter]
    #[pyo3(name = "stopAtTime")]
    fn set_stop_at_time(&self, py: Python<'_>, t: &Bound<'_, PyAny>) -> PyResult<()> {
        let t = super::values::arg_f64(t, "O.stopAtTime")?;
        if !(t.is_finite() && t >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "stopAtTime = {t} is out of range: must be a finite number >= 0 (0: off)"
            )));
        }
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.stop_at_time = t);
        Ok(())
    }
    /// Set the iteration number and the simulated time back to 0 (bodies and contacts stay).
    #[pyo3(name = "resetTime")]
    fn reset_time(&self, py: Python<'_>) -> PyResult<()> {
        if self.h.running.load(Ordering::SeqCst) {
            return Err(PyRuntimeError::new_err(
                "O.resetTime() while the simulation is running: call O.pause() or O.wait() first",
            ));
        }
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            s.iter = 0;
            s.time = 0.0;
        });
        Ok(())
    }
    /// The engine of `O.engines` with this label (`KeyError` if none has it).
    #[pyo3(name = "labeledEngine")]
    fn labeled_engine(&self, py: Python<'_>, label: &str) -> PyResult<Py<PyAny>> {
        let engines: Vec<Py<PyAny>> = self.h.py_engines.lock().unwrap().iter().map(|e| e.clone_ref(py)).collect();
        for e in engines {
            let l: String = e.bind(py).getattr("label")?.extract()?;
            if l == label {
                return Ok(e);
            }
        }
        Err(PyKeyError::new_err(format!("no engine in O.engines has label {label:?}")))
    }
    /// The iteration at which the current run ends (None: no run, or an unbounded one).
    #[getter]
    #[pyo3(name = "_runTarget")]
    fn run_target(&self) -> Option<u64> {
        if !self.h.running.load(Ordering::SeqCst) {
            return None;
        }
        let t = self.h.run_target.load(Ordering::SeqCst);
        (t != u64::MAX).then_some(t)
    }
    /// Marks of the scenes saved in memory by `O.saveTmp(mark)` (of this dimension).
    #[pyo3(name = "lsTmp")]
    fn ls_tmp(&self) -> Vec<String> {
        let store = tmp_store().lock().unwrap();
        let mut marks: Vec<String> = store.keys().filter(|(d, _)| *d == self.h.dim).map(|(_, m)| m.clone()).collect();
        marks.sort();
        marks
    }
    /// Write the scene saved in memory under `mark` to `fileName` (a checkpoint `O.load` reads).
    #[pyo3(name = "tmpToFile", signature = (fileName, mark = ""))]
    #[allow(non_snake_case)]
    fn tmp_to_file(&self, fileName: &Bound<'_, PyAny>, mark: &str) -> PyResult<()> {
        let fileName = super::values::arg_path(fileName, "fileName")?;
        let bytes = tmp_store().lock().unwrap().get(&(self.h.dim, mark.to_string())).cloned();
        let bytes = bytes.ok_or_else(|| PyKeyError::new_err(format!("no scene saved by O.saveTmp({mark:?})")))?;
        write_atomically(&fileName, &bytes)
    }
}

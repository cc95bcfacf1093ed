//! Clumps from Python: the `Clump` shape view (`members`), `O.bodies.appendClumped`,
//! `O.bodies.clump` ([`crate::clump`]).

use super::body::{body_do, BodyInner, PyBody};
use super::handle::AnyScene;
use crate::body::Body;
use crate::math::{D2, D3};
use crate::shape::ShapeSet;
use crate::space::Space;
use pyo3::exceptions::{PyIndexError, PyTypeError};
use pyo3::prelude::*;

/// The shape of a clump body (view): `members` (ids of the member bodies, in the order their
/// forces are summed), `color`. A clump has no geometry of its own: its members take the contacts.
#[pyclass(name = "Clump", module = "sudodem._core")]
pub struct PyClump {
    /// The body.
    pub body: Py<PyBody>,
}

fn members_of<D: Space>(b: &Body<D>) -> Option<Vec<u32>> {
    b.shape.as_clump().map(|c| c.members.clone())
}

#[pymethods]
impl PyClump {
    /// Ids of the member bodies.
    #[getter]
    fn members(&self, py: Python<'_>) -> PyResult<Vec<u32>> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => members_of(&*body).ok_or_else(|| PyTypeError::new_err("not a clump")))
    }
    /// Display colour (the members are drawn with theirs).
    #[getter]
    fn color(&self, py: Python<'_>) -> PyResult<(f64, f64, f64)> {
        let b = self.body.borrow(py);
        let c = body_do!(b, py, body, D => Ok::<_, PyErr>(body.shape.color()))?;
        Ok((c[0], c[1], c[2]))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<Clump of {} members>", self.members(py)?.len()))
    }
}

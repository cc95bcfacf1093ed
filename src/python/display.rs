//! What every SudoDEM `Serializable` and `Shape` offers scripts beyond its own attributes:
//! `dict()` / `updateAttrs(d)` on every object, and the display attributes `color`, `wire`,
//! `highlight` on every shape. Display attributes are stored with the body (colour in the shape,
//! the two flags on the body) and used by the VTK and POV-Ray writers; they never change physics.

use super::body::BodyInner;
use super::handle::AnyScene;
use crate::math::{D2, D3};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use rand::{Rng, SeedableRng};
use std::sync::Mutex;

/// A random colour for a new body (SudoDEM gives each body a random colour at creation), from a
/// process-wide generator with a fixed seed, so that a script gives the same colours every run.
/// It is separate from the generator of random orientations: colours never change a simulation.
pub fn random_color() -> [f64; 3] {
    static RNG: Mutex<Option<rand_pcg::Pcg64>> = Mutex::new(None);
    let mut g = RNG.lock().unwrap();
    let rng = g.get_or_insert_with(|| rand_pcg::Pcg64::seed_from_u64(0x5eed_c010));
    [rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>()]
}

/// A colour argument: three finite components (each is clamped to [0, 1] by the writers).
pub fn extract_color(v: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    super::values::extract_arr::<3>(v, "color")
}

/// `dict()` and `updateAttrs(d)` on a class (SudoDEM's `Serializable` interface), implemented
/// once in `sudodem._serializable` from the object's public attributes.
macro_rules! serializable {
    ($t:ty) => {
        #[pymethods]
        impl $t {
            /// The object's public attributes as a dict (SudoDEM's `Serializable.dict()`).
            fn dict(slf: &Bound<'_, Self>) -> PyResult<Py<PyAny>> {
                let py = slf.py();
                Ok(py.import("sudodem._serializable")?.call_method1("as_dict", (slf,))?.unbind())
            }
            /// Set attributes from a dict (SudoDEM's `Serializable.updateAttrs(d)`); an unknown or
            /// read-only name raises `AttributeError` naming it, after the earlier ones were set.
            #[pyo3(name = "updateAttrs")]
            fn update_attrs(slf: &Bound<'_, Self>, d: &Bound<'_, PyAny>) -> PyResult<()> {
                let py = slf.py();
                py.import("sudodem._serializable")?.call_method1("update_attrs", (slf, d))?;
                Ok(())
            }
        }
    };
}
pub(crate) use serializable;

/// `color`, `wire`, `highlight` (and `dict`/`updateAttrs`) on a shape view with a `body` field.
macro_rules! shape_display {
    ($t:ty) => {
        #[pymethods]
        impl $t {
            /// Display colour (r, g, b), random per body at creation as in SudoDEM; written to the
            /// VTK point data (`color`) and the POV-Ray pigments.
            #[getter]
            fn color(&self, py: Python<'_>) -> PyResult<crate::python::values::Vector3> {
                use crate::shape::ShapeSet;
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => {
                    Ok(crate::python::values::Vector3::from_arr(body.shape.color()))
                })
            }
            #[setter]
            fn set_color(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
                use crate::shape::ShapeSet;
                let c = crate::python::display::extract_color(v)?;
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => {
                    body.shape.set_color(c);
                    Ok(())
                })
            }
            /// Draw as a wireframe (display only).
            #[getter]
            fn wire(&self, py: Python<'_>) -> PyResult<bool> {
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => Ok(body.wire))
            }
            #[setter]
            fn set_wire(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
                let v = crate::python::values::arg_bool(v, "wire")?;
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => {
                    body.wire = v;
                    Ok(())
                })
            }
            /// Draw highlighted (display only).
            #[getter]
            fn highlight(&self, py: Python<'_>) -> PyResult<bool> {
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => Ok(body.highlight))
            }
            #[setter]
            fn set_highlight(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
                let v = crate::python::values::arg_bool(v, "highlight")?;
                let b = self.body.borrow(py);
                crate::python::body::body_do!(b, py, body, D => {
                    body.highlight = v;
                    Ok(())
                })
            }
        }
        crate::python::display::serializable!($t);
    };
}

shape_display!(super::body::PySphere);
shape_display!(super::body::PyDisk);
shape_display!(super::body::PyWall);
shape_display!(super::superquadrics::PySuperquadrics);
shape_display!(super::superquadrics::PyPolySuperellipsoid);
shape_display!(super::gjk::PyGjkParticle);
shape_display!(super::gjk::PyFacet);
shape_display!(super::capsule::PyCapsule);
shape_display!(super::superellipse::PySuperellipse);
shape_display!(super::fwall::PyFwall);
shape_display!(super::clump::PyClump);
shape_display!(super::fem::PyTriElement);
serializable!(super::body::PyBody);
serializable!(super::body::PyState);
serializable!(super::material::PyMaterial);
serializable!(super::engines::PyEngine);
serializable!(super::engines::PyFunctor);
serializable!(super::views::PyInteraction);
serializable!(super::views::ScGeom);
serializable!(super::views::FrictPhys);

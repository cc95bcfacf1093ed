//! 2D superellipses from Python (SudoDEM2D's `Superellipse` view and the constructors behind
//! `sudodem._superellipse_utils`), and the scene-free 2D contact query `dim2.contact2d`.

use super::body::{body_do, finish_body, BodyInner, PyBody};
use super::constructors::mat_density;
use super::handle::{sim_err, AnyScene};
use super::values::{extract_arr, Vector2};
use crate::body::{Body, State};
use crate::contact::pcn2d::{self, Placed2};
use crate::math::{Real, Vec2, D2, D3};
use crate::shape::{Shape2, Superellipse};
use nalgebra::UnitComplex;
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Superellipse / poly-superellipse shape of Eqs. (10)–(11) (view on a 2D body).
#[pyclass(name = "Superellipse", module = "sudodem._core")]
pub struct PySuperellipse {
    /// The body.
    pub body: Py<PyBody>,
}

/// Access to the 2D body behind a generic body (3D bodies have none).
trait As2 {
    fn as2(&self) -> Option<&Body<D2>>;
}
impl As2 for Body<D2> {
    fn as2(&self) -> Option<&Body<D2>> {
        Some(self)
    }
}
impl As2 for Body<D3> {
    fn as2(&self) -> Option<&Body<D2>> {
        None
    }
}

impl PySuperellipse {
    fn get(&self, py: Python<'_>) -> PyResult<(Superellipse, State<D2>)> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => {
            let b2 = As2::as2(&*body).ok_or_else(|| PyTypeError::new_err("a 2D body is needed"))?;
            match &b2.shape {
                Shape2::Superellipse(s) => Ok::<_, PyErr>(((**s).clone(), b2.state.clone())),
                _ => Err(PyTypeError::new_err("not a superellipse")),
            }
        })
    }
}

#[pymethods]
impl PySuperellipse {
    /// Half-length along x (the + side).
    #[getter]
    fn rx(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.0.rxy()[0])
    }
    /// Half-length along y (the + side).
    #[getter]
    fn ry(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.0.rxy()[2])
    }
    /// Half-lengths `[rx+, rx-, ry+, ry-]`.
    #[getter]
    fn rxy(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        Ok(self.get(py)?.0.rxy().to_vec())
    }
    /// The same as `rxy` (SudoDEM's reference half-lengths; growth by `growParticles` is not tracked).
    #[getter]
    fn ref_rxy(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.rxy(py)
    }
    /// Squareness ε.
    #[getter]
    fn eps(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.0.eps())
    }
    /// Always False (a superellipse with ε = 1 and rx = ry is a circle, handled as a superellipse).
    #[getter(isSphere)]
    fn is_sphere(&self) -> bool {
        false
    }
    /// Area.
    #[pyo3(name = "getArea")]
    fn get_area(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.0.area())
    }
    /// `[rx+, rx-, ry+, ry-]`.
    #[pyo3(name = "getrxy")]
    fn getrxy(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.rxy(py)
    }
    /// Squareness ε.
    #[pyo3(name = "geteps")]
    fn geteps(&self, py: Python<'_>) -> PyResult<f64> {
        self.eps(py)
    }
    /// Polar second moment ∫ r² dA about the mass centre (density 1, unit thickness).
    #[pyo3(name = "getInertia")]
    fn get_inertia(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.0.polar_moment())
    }
    /// Orientation angle of the shape frame (rad).
    #[pyo3(name = "getOri")]
    fn get_ori(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.get(py)?.1.ori.angle())
    }
    /// Mass centre in the shape frame.
    #[pyo3(name = "getCentroid")]
    fn get_centroid(&self, py: Python<'_>) -> PyResult<Vector2> {
        let c = self.get(py)?.0.centroid();
        Ok(Vector2::from_arr([c.x, c.y]))
    }
    /// Support point along `direction` in the shape frame (the boundary point maximising n·x).
    fn support(&self, py: Python<'_>, direction: &Bound<'_, PyAny>) -> PyResult<Vector2> {
        let n = Vec2::from(extract_arr::<2>(direction, "direction")?);
        if !(n.norm() > 0.0) {
            return Err(PyValueError::new_err("direction must be a non-zero finite vector"));
        }
        let p = self.get(py)?.0.support(&n);
        Ok(Vector2::from_arr([p.x, p.y]))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (s, _) = self.get(py)?;
        Ok(format!("<Superellipse rxy={:?} eps={}>", s.rxy(), s.eps()))
    }
}

/// A 2D superellipse (`rxy` of 2: rx, ry) or poly-superellipse (4: rx+, rx-, ry+, ry-) body of
/// squareness `eps`, with its shape frame turned by `angle`; the state sits at the mass centre
/// (the origin), mass = density × area × `z_dim`, polar inertia = density × `z_dim` × ∫r²dA.
#[pyfunction]
#[pyo3(signature = (rxy, eps, material, angle = 0.0, z_dim = 1.0, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _superellipse(
    py: Python<'_>,
    rxy: Vec<f64>,
    eps: f64,
    material: &Bound<'_, PyAny>,
    angle: f64,
    z_dim: f64,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let shape = match rxy.len() {
        2 => Superellipse::new(rxy[0], rxy[1], eps),
        4 => Superellipse::poly([rxy[0], rxy[1], rxy[2], rxy[3]], eps),
        n => {
            return Err(PyValueError::new_err(format!(
                "rxy has {n} half-lengths: a superellipse needs 2 (rx, ry), a poly-superellipse 4 (rx+, rx-, ry+, ry-)"
            )))
        }
    }
    .map_err(sim_err)?;
    if !(z_dim.is_finite() && z_dim > 0.0) {
        return Err(PyValueError::new_err(format!("z_dim = {z_dim} is out of range: must be a finite number > 0")));
    }
    if !angle.is_finite() {
        return Err(PyValueError::new_err(format!("angle = {angle} is out of range: must be finite")));
    }
    let rho = mat_density(py, material)?;
    let m = rho * shape.area() * z_dim;
    let state = State::<D2> {
        pos: Vec2::zeros(),
        ori: UnitComplex::new(angle),
        mass: m,
        inertia: rho * z_dim * shape.polar_moment(),
        ..Default::default()
    };
    let mut b = Body::new(Shape2::from(shape), 0, state);
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own2(b, Some(material.clone().unbind()))) })
}

/// A shape argument of `contact2d`: a `Superellipse` view or a disk radius.
fn placed<'a>(s: &'a Option<Superellipse>, r: Option<Real>, origin: Vec2, angle: Real) -> Placed2<'a> {
    match s {
        Some(s) => Placed2::Superellipse(s, origin, UnitComplex::new(angle)),
        None => Placed2::Disk(origin, r.unwrap_or(0.0)),
    }
}

fn shape_arg(py: Python<'_>, v: &Bound<'_, PyAny>, name: &str) -> PyResult<(Option<Superellipse>, Option<Real>)> {
    if let Ok(s) = v.cast::<PySuperellipse>() {
        return Ok((Some(s.borrow().get(py)?.0), None));
    }
    // A disk: its radius, or the shape view of a disk body.
    let r =
        if super::values::type_name(v) == "Disk" { v.getattr("radius")?.extract::<f64>() } else { v.extract::<f64>() };
    match r {
        Ok(r) if r.is_finite() && r > 0.0 => Ok((None, Some(r))),
        _ => Err(PyTypeError::new_err(format!(
            "{name} must be a Superellipse or a Disk (b.shape of a body) or a disk radius > 0, got {}",
            super::values::type_name(v)
        ))),
    }
}

/// `contact2d(shapeA, originA, angleA, shapeB, originB, angleB)`: the 2D contact of two shapes
/// whose shape frames are at `origin` turned by `angle` (a shape is a `Superellipse` view or a
/// disk radius, centred on its origin): None when they do not touch, else a dict with `depth`,
/// `normal` (from A to B), `point1`, `point2`, `contactPoint`, `iterations`.
#[pyfunction]
#[pyo3(name = "contact2d", signature = (shapeA, originA, angleA, shapeB, originB, angleB, warm = None))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub fn contact2d(
    py: Python<'_>,
    shapeA: &Bound<'_, PyAny>,
    originA: &Bound<'_, PyAny>,
    angleA: f64,
    shapeB: &Bound<'_, PyAny>,
    originB: &Bound<'_, PyAny>,
    angleB: f64,
    warm: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Py<PyDict>>> {
    let (sa, ra) = shape_arg(py, shapeA, "shapeA")?;
    let (sb, rb) = shape_arg(py, shapeB, "shapeB")?;
    let oa = Vec2::from(extract_arr::<2>(originA, "originA")?);
    let ob = Vec2::from(extract_arr::<2>(originB, "originB")?);
    let w = match warm {
        Some(w) => Some(Vec2::from(extract_arr::<2>(w, "warm")?).normalize()),
        None => None,
    };
    let (pa, pb) = (placed(&sa, ra, oa, angleA), placed(&sb, rb, ob, angleB));
    let (t, evals) = pcn2d::pair(&pa, &pb, w.as_ref());
    let Some(t) = t else { return Ok(None) };
    let d = PyDict::new(py);
    let v = |p: Vec2| Vector2::from_arr([p.x, p.y]);
    d.set_item("depth", t.depth)?;
    d.set_item("normal", v(t.normal))?;
    d.set_item("point1", v(t.point1))?;
    d.set_item("point2", v(t.point2))?;
    d.set_item("contactPoint", v(t.contact_point))?;
    d.set_item("iterations", evals)?;
    Ok(Some(d.unbind()))
}

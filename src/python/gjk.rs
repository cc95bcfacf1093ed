//! GJK particles (SudoDEM's `GJKParticle`: polyhedra, cones, cylinders, cuboids, balls, each a
//! kernel swept by a margin, the kernel being the given outer shape eroded by the margin) and
//! facets from Python: the shape views and the constructors behind `sudodem._gjkparticle_utils`
//! and `utils.facet`.

use super::body::{finish_body, BodyInner, PyBody};
use super::constructors::mat_density;
use super::handle::sim_err;
use super::superquadrics::body3;
use super::values::{extract_quat, Quaternion, Vector3};
use crate::body::State;
use crate::math::{Quat, Vec3, D3};
use crate::shape::{Cone, ConvexPolyhedron, Cuboid, Cylinder, GjkKernel, GjkParticle, Shape3};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// GJK particle shape (SudoDEM's `GJKParticle`; view on a body): a convex kernel swept by a
/// sphere of radius `m_margin` (Eq. 30). The dimensions it reports are the given, outer ones (the
/// kernel is that shape eroded by the margin); the mass is the given shape's.
#[pyclass(name = "GJKParticle", module = "sudodem._core")]
pub struct PyGjkParticle {
    /// The body.
    pub body: Py<PyBody>,
}

/// Triangular facet shape (view on a body).
#[pyclass(name = "Facet", module = "sudodem._core")]
pub struct PyFacet {
    /// The body.
    pub body: Py<PyBody>,
}

impl PyGjkParticle {
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&GjkParticle, &State<D3>) -> PyResult<R>) -> PyResult<R> {
        let (sh, st) = body3(&self.body.borrow(py), py)?;
        match &sh {
            Shape3::GjkParticle(g) => f(g, &st),
            _ => Err(PyTypeError::new_err("not a GJK particle")),
        }
    }
}

#[pymethods]
impl PyGjkParticle {
    /// Kernel type: 0 sphere, 1 polyhedron, 2 cone, 3 cylinder, 4 cuboid.
    #[getter]
    #[allow(non_snake_case)]
    fn m_shapeType(&self, py: Python<'_>) -> PyResult<u8> {
        self.with(py, |g, _| Ok(g.kernel().shape_type()))
    }
    /// Margin (radius of the sweeping sphere; the kernel is the given shape eroded by it).
    #[getter]
    fn m_margin(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |g, _| Ok(g.margin()))
    }
    /// Given (outer) radius of a ball, cone or cylinder (0 for the others).
    #[getter]
    fn m_radius(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |g, _| {
            Ok(match g.given() {
                GjkKernel::Sphere(r) => *r,
                GjkKernel::Cone(c) => c.radius(),
                GjkKernel::Cylinder(c) => c.radius(),
                _ => 0.0,
            })
        })
    }
    /// Given (outer) height of a cone or cylinder (0 for the others).
    #[getter]
    fn m_height(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |g, _| {
            Ok(match g.given() {
                GjkKernel::Cone(c) => c.height(),
                GjkKernel::Cylinder(c) => c.height(),
                _ => 0.0,
            })
        })
    }
    /// Given (outer) half-lengths of a cuboid.
    #[getter]
    fn extent(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |g, _| match g.given() {
            GjkKernel::Cuboid(c) => Ok(Vector3::from_arr(c.half_lengths().into())),
            _ => Err(PyTypeError::new_err("only a cuboid has an extent")),
        })
    }
    /// Given (outer, sharp) vertices of a polyhedron in the world (the hull's vertices; cuboids:
    /// the 8 corners; empty for the other kinds).
    #[getter]
    fn m_vertices(&self, py: Python<'_>) -> PyResult<Vec<Vector3>> {
        self.with(py, |g, st| {
            let (o, q) = g.mass_properties().shape_pose(&st.pos, &st.ori);
            Ok(local_vertices(g).iter().map(|v| Vector3::from_arr((o + q * v).into())).collect())
        })
    }
    /// Given vertices in the body's principal frame (relative to the mass centre).
    #[getter]
    fn m_vertices2(&self, py: Python<'_>) -> PyResult<Vec<Vector3>> {
        self.with(py, |g, _| {
            let m = g.mass_properties();
            let r = m.rotation.inverse();
            Ok(local_vertices(g).iter().map(|v| Vector3::from_arr((r * (v - m.centre)).into())).collect())
        })
    }
    /// Outward triangles of the given polyhedron's hull, as indices into `m_vertices` (empty for
    /// the other kinds).
    #[getter]
    fn m_faces(&self, py: Python<'_>) -> PyResult<Vec<[u32; 3]>> {
        self.with(py, |g, _| {
            Ok(match g.given() {
                GjkKernel::Polyhedron(p) => p.faces().to_vec(),
                _ => vec![],
            })
        })
    }
    /// True for a ball.
    #[getter]
    #[pyo3(name = "isSphere")]
    fn is_sphere(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |g, _| Ok(g.kernel().shape_type() == 0))
    }
    /// Volume of the given shape (the mass is density × this volume).
    #[pyo3(name = "getVolume")]
    fn get_volume(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |g, _| Ok(g.volume()))
    }
    /// Principal moments of inertia of the given shape for density 1.
    #[pyo3(name = "getInertia")]
    fn get_inertia(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |g, _| Ok(Vector3::from_arr(g.mass_properties().principal_moments.into())))
    }
    /// Inertia tensor about the mass centre in the shape frame, density 1 (3×3 rows).
    #[pyo3(name = "getInertiaTensor")]
    fn get_inertia_tensor(&self, py: Python<'_>) -> PyResult<Vec<Vec<f64>>> {
        self.with(py, |g, _| {
            let m = g.mass_properties();
            Ok((0..3).map(|i| (0..3).map(|j| m.inertia[(i, j)]).collect()).collect())
        })
    }
    /// Mass centre in the shape frame (a polyhedron's: the frame the vertices were given in; the
    /// others: the kernel's principal frame, so only a cone's is not zero).
    #[pyo3(name = "getMassCenter")]
    fn get_mass_center(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |g, _| Ok(Vector3::from_arr(g.mass_properties().centre.into())))
    }
    /// Orientation of the shape frame in the world.
    #[pyo3(name = "getOri")]
    fn get_ori(&self, py: Python<'_>) -> PyResult<Quaternion> {
        self.with(py, |g, st| Ok(Quaternion { q: g.mass_properties().shape_pose(&st.pos, &st.ori).1 }))
    }
    /// Mass centre in the world.
    #[pyo3(name = "getCentroid")]
    fn get_centroid(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |_, st| Ok(Vector3::from_arr(st.pos.into())))
    }
    /// World support point of the particle (kernel + margin) along a world direction.
    fn support(&self, py: Python<'_>, direction: &Bound<'_, PyAny>) -> PyResult<Vector3> {
        let d = Vec3::from(super::values::extract_arr::<3>(direction, "direction")?);
        if !(d.norm() > 0.0 && d.iter().all(|x| x.is_finite())) {
            return Err(PyValueError::new_err("direction must be a finite non-zero vector"));
        }
        let (sh, st) = body3(&self.body.borrow(py), py)?;
        let p = crate::contact::support::Placed::new(&sh, &st.pos, &st.ori)
            .ok_or_else(|| PyTypeError::new_err("shape has no support function"))?;
        Ok(Vector3::from_arr(p.support(&d).into()))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |g, _| Ok(format!("<GJKParticle {} margin={}>", g.kernel().name(), g.margin())))
    }
}

/// Given vertices in the shape frame (polyhedra: hull vertices; cuboids: corners; else none).
fn local_vertices(g: &GjkParticle) -> Vec<Vec3> {
    match g.given() {
        GjkKernel::Polyhedron(p) => p.vertices().to_vec(),
        GjkKernel::Cuboid(c) => {
            let h = c.half_lengths();
            (0..8)
                .map(|i| {
                    let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
                    Vec3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
                })
                .collect()
        }
        _ => vec![],
    }
}

#[pymethods]
impl PyFacet {
    /// The three vertices in the world.
    #[getter]
    fn vertices(&self, py: Python<'_>) -> PyResult<Vec<Vector3>> {
        let (sh, st) = body3(&self.body.borrow(py), py)?;
        match &sh {
            Shape3::Facet(f) => {
                Ok(f.vertices().iter().map(|v| Vector3::from_arr((st.pos + st.ori * v).into())).collect())
            }
            _ => Err(PyTypeError::new_err("not a facet")),
        }
    }
    /// Unit normal in the world.
    #[getter]
    fn normal(&self, py: Python<'_>) -> PyResult<Vector3> {
        let (sh, st) = body3(&self.body.borrow(py), py)?;
        match &sh {
            Shape3::Facet(f) => Ok(Vector3::from_arr((st.ori * f.normal()).into())),
            _ => Err(PyTypeError::new_err("not a facet")),
        }
    }
    /// Area.
    #[getter]
    fn area(&self, py: Python<'_>) -> PyResult<f64> {
        let (sh, _) = body3(&self.body.borrow(py), py)?;
        match &sh {
            Shape3::Facet(f) => Ok(f.area()),
            _ => Err(PyTypeError::new_err("not a facet")),
        }
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<Facet area={}>", self.area(py)?))
    }
}

fn vec3s(v: Vec<[f64; 3]>, name: &str) -> PyResult<Vec<Vec3>> {
    v.into_iter()
        .enumerate()
        .map(|(i, p)| {
            if p.iter().all(|x| x.is_finite()) {
                Ok(Vec3::from(p))
            } else {
                Err(PyValueError::new_err(format!("{name}[{i}] = {p:?} must be finite")))
            }
        })
        .collect()
}

/// A GJK particle body, not yet in the scene. `kind` is `"sphere"` (`radius`), `"polyhedron"`
/// (`vertices`, world coordinates: the body goes to the hull's mass centre), `"cone"`,
/// `"cylinder"` (`radius`, `height`) or `"cuboid"` (`extent` = half-lengths): the particle's
/// outer shape; the kernel is that shape eroded by `margin` and swept by it. `ori` rotates the
/// shape about its mass centre; `pos` places the mass centre (default: the hull's mass centre
/// for a polyhedron, the origin for the others). Mass = density × the given shape's volume.
#[pyfunction]
#[pyo3(signature = (kind, material, margin = 0.0, vertices = None, extent = None, radius = 0.0, height = 0.0, ori = None, pos = None, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _gjk_particle(
    py: Python<'_>,
    kind: &str,
    material: &Bound<'_, PyAny>,
    margin: f64,
    vertices: Option<Vec<[f64; 3]>>,
    extent: Option<[f64; 3]>,
    radius: f64,
    height: f64,
    ori: Option<&Bound<'_, PyAny>>,
    pos: Option<&Bound<'_, PyAny>>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let kernel = match kind {
        "sphere" => GjkKernel::Sphere(radius),
        "polyhedron" => {
            let v = vec3s(vertices.unwrap_or_default(), "vertices")?;
            GjkKernel::Polyhedron(ConvexPolyhedron::from_points(&v).map_err(sim_err)?)
        }
        "cone" => GjkKernel::Cone(Cone::new(radius, height).map_err(sim_err)?),
        "cylinder" => GjkKernel::Cylinder(Cylinder::new(radius, height).map_err(sim_err)?),
        "cuboid" => {
            let e = extent.ok_or_else(|| PyValueError::new_err("a cuboid needs extent = [hx, hy, hz]"))?;
            GjkKernel::Cuboid(Cuboid::new(Vec3::from(e)).map_err(sim_err)?)
        }
        _ => {
            return Err(PyValueError::new_err(format!(
                "unknown GJK particle kind '{kind}' (sphere, polyhedron, cone, cylinder, cuboid)"
            )))
        }
    };
    let g = GjkParticle::new(kernel, margin).map_err(sim_err)?;
    let q: Quat = match ori {
        Some(o) => extract_quat(o, "orientation")?,
        None => Quat::identity(),
    };
    let mp = *g.mass_properties();
    let p: Vec3 = match (pos, g.given()) {
        (Some(o), _) => super::values::extract_arr::<3>(o, "pos")?.into(),
        // The shape frame stays where the vertices were given: the body sits at the mass centre.
        (None, GjkKernel::Polyhedron(_)) => mp.centre,
        (None, _) => Vec3::zeros(),
    };
    let rho = mat_density(py, material)?;
    let mut b = crate::utils::solid_body(Shape3::from(g), p, q, rho, 1.0).map_err(sim_err)?;
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

/// A fixed facet body from three world vertices (the body sits at their centroid).
#[pyfunction]
#[pyo3(signature = (vertices, material, dynamic = None, fixed = true, mask = 1, color = None))]
pub fn _facet(
    vertices: Vec<[f64; 3]>,
    material: &Bound<'_, PyAny>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    if vertices.len() != 3 {
        return Err(PyValueError::new_err(format!("vertices has {} points: a facet needs 3", vertices.len())));
    }
    let v = vec3s(vertices, "vertices")?;
    let mut b = crate::utils::facet([v[0], v[1], v[2]], 0).map_err(sim_err)?;
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    if b.dynamic {
        return Err(PyValueError::new_err("facets are fixed boundaries: dynamic=True is not supported"));
    }
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

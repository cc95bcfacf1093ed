//! Superellipsoids (`Superquadrics`) and poly-superellipsoids from Python: the shape views, the
//! body constructors behind `NewSuperquadrics*` / `NewPolySuperellipsoid*`, the scene-free pair
//! query behind `sudodem.contact` and the narrow-phase statistics.

use super::body::{body_do, finish_body, BodyInner, PyBody};
use super::constructors::mat_density;
use super::handle::{sim_err, AnyScene};
use super::omega::global;
use super::values::{extract_quat, Quaternion, Vector2, Vector3};
use crate::body::{Body, State};
use crate::contact::{query, Algorithm};
use crate::math::{Quat, Vec3, D2, D3};
use crate::shape::{MassProperties, PolySuperellipsoid, Shape3, Superellipsoid};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The two spherical angles `(α, β)` of a unit normal, Eq. (13): `n = (cos α cos β, sin α cos β, sin β)`.
pub fn contact_angle(nx: f64, ny: f64, nz: f64) -> [f64; 2] {
    [ny.atan2(nx), nz.clamp(-1.0, 1.0).asin()]
}

/// Access to the 3D body behind a generic body (2D bodies have none).
trait As3 {
    fn as3(&self) -> Option<&Body<D3>>;
}
impl As3 for Body<D3> {
    fn as3(&self) -> Option<&Body<D3>> {
        Some(self)
    }
}
impl As3 for Body<D2> {
    fn as3(&self) -> Option<&Body<D3>> {
        None
    }
}

/// A copy of a 3D body's shape and state.
pub(crate) fn body3(b: &PyBody, py: Python<'_>) -> PyResult<(Shape3, State<D3>)> {
    body_do!(b, py, body, D => {
        let b3 = As3::as3(&*body).ok_or_else(|| PyTypeError::new_err("a 3D body is needed"))?;
        Ok::<_, PyErr>((b3.shape.clone(), b3.state.clone()))
    })
}

/// Superellipsoid shape of Eq. (6) (SudoDEM's `Superquadrics`; view on a body).
#[pyclass(name = "Superquadrics", module = "sudodem._core")]
pub struct PySuperquadrics {
    /// The body.
    pub body: Py<PyBody>,
}

/// Poly-superellipsoid shape of Eqs. (7)–(8) (view on a body).
#[pyclass(name = "PolySuperellipsoid", module = "sudodem._core")]
pub struct PyPolySuperellipsoid {
    /// The body.
    pub body: Py<PyBody>,
}

/// Methods common to both shape views.
macro_rules! superquadric_common {
    ($t:ident, { $($extra:tt)* }) => {
        #[pymethods]
        impl $t {
            $($extra)*
            /// Squareness `eps1` (Eqs. 6–7).
            #[getter]
            fn eps1(&self, py: Python<'_>) -> PyResult<f64> {
                Ok(self.eps_pair(py)?[0])
            }
            /// Squareness `eps2` (Eqs. 6–7).
            #[getter]
            fn eps2(&self, py: Python<'_>) -> PyResult<f64> {
                Ok(self.eps_pair(py)?[1])
            }
            /// `(eps1, eps2)`.
            #[getter]
            fn eps(&self, py: Python<'_>) -> PyResult<Vector2> {
                Ok(Vector2::from_arr(self.eps_pair(py)?))
            }
            /// `(eps1, eps2)`.
            fn geteps(&self, py: Python<'_>) -> PyResult<Vector2> {
                self.eps(py)
            }
            /// True when the shape is a sphere (eps = 1, equal half-lengths).
            #[getter]
            #[pyo3(name = "isSphere")]
            fn is_sphere(&self, py: Python<'_>) -> PyResult<bool> {
                let r = self.rxyz6(py)?;
                let e = self.eps_pair(py)?;
                Ok(e == [1.0, 1.0] && r.iter().all(|x| *x == r[0]))
            }
            /// Volume (Eqs. 6–8, closed form).
            #[pyo3(name = "getVolume")]
            fn get_volume(&self, py: Python<'_>) -> PyResult<f64> {
                self.with_mass(py, |m, _| Ok(m.volume))
            }
            /// Offset of the mass centre from the geometric centre, shape frame.
            #[pyo3(name = "getMassCenter")]
            fn get_mass_center(&self, py: Python<'_>) -> PyResult<Vector3> {
                self.with_mass(py, |m, _| Ok(Vector3::from_arr(m.centre.into())))
            }
            /// Principal moments of inertia for density 1 (`State.inertia` holds the body's, i.e.
            /// times the density and `inertiaScale`).
            #[pyo3(name = "getInertia")]
            fn get_inertia(&self, py: Python<'_>) -> PyResult<Vector3> {
                self.with_mass(py, |m, _| Ok(Vector3::from_arr(m.principal_moments.into())))
            }
            /// Full inertia tensor about the mass centre in the shape frame, density 1 (3×3 rows).
            #[pyo3(name = "getInertiaTensor")]
            fn get_inertia_tensor(&self, py: Python<'_>) -> PyResult<Vec<Vec<f64>>> {
                self.with_mass(py, |m, _| Ok((0..3).map(|i| (0..3).map(|j| m.inertia[(i, j)]).collect()).collect()))
            }
            /// Orientation of the shape's geometric frame in the world (the body's orientation is
            /// that of its principal axes).
            #[pyo3(name = "getOri")]
            fn get_ori(&self, py: Python<'_>) -> PyResult<Quaternion> {
                self.with_mass(py, |m, st| Ok(Quaternion { q: m.shape_pose(&st.pos, &st.ori).1 }))
            }
            /// Geometric centre (the origin of Eqs. 6–8) in the world.
            #[pyo3(name = "getCentroid")]
            fn get_centroid(&self, py: Python<'_>) -> PyResult<Vector3> {
                self.with_mass(py, |m, st| Ok(Vector3::from_arr(m.shape_pose(&st.pos, &st.ori).0.into())))
            }
            /// World support point along a world direction (Eq. 37): the surface point whose
            /// outward normal is `direction`.
            fn support(&self, py: Python<'_>, direction: &Bound<'_, PyAny>) -> PyResult<Vector3> {
                let d = super::values::extract_arr::<3>(direction, "direction")?;
                let d = Vec3::from(d);
                if !(d.norm() > 0.0 && d.iter().all(|x| x.is_finite())) {
                    return Err(PyValueError::new_err("direction must be a finite non-zero vector"));
                }
                let (sh, st) = body3(&self.body.borrow(py), py)?;
                let p = crate::contact::support::Placed::new(&sh, &st.pos, &st.ori)
                    .ok_or_else(|| PyTypeError::new_err("shape has no support function"))?;
                Ok(Vector3::from_arr(p.support(&d).into()))
            }
        }
        impl $t {
            fn with_mass<R>(
                &self,
                py: Python<'_>,
                f: impl FnOnce(&MassProperties, &State<D3>) -> PyResult<R>,
            ) -> PyResult<R> {
                let (sh, st) = body3(&self.body.borrow(py), py)?;
                let m = sh.mass_properties().ok_or_else(|| PyTypeError::new_err("not a superquadric"))?;
                f(m, &st)
            }
            fn eps_pair(&self, py: Python<'_>) -> PyResult<[f64; 2]> {
                let (sh, _) = body3(&self.body.borrow(py), py)?;
                match sh {
                    Shape3::Superellipsoid(s) => Ok([s.eps1(), s.eps2()]),
                    Shape3::PolySuperellipsoid(s) => Ok([s.eps1(), s.eps2()]),
                    _ => Err(PyTypeError::new_err("not a superquadric")),
                }
            }
            /// `[rx+, rx-, ry+, ry-, rz+, rz-]`.
            fn rxyz6(&self, py: Python<'_>) -> PyResult<[f64; 6]> {
                let (sh, _) = body3(&self.body.borrow(py), py)?;
                match sh {
                    Shape3::Superellipsoid(s) => Ok([s.rx(), s.rx(), s.ry(), s.ry(), s.rz(), s.rz()]),
                    Shape3::PolySuperellipsoid(s) => {
                        let (x, y, z) = (s.rx(), s.ry(), s.rz());
                        Ok([x[0], x[1], y[0], y[1], z[0], z[1]])
                    }
                    _ => Err(PyTypeError::new_err("not a superquadric")),
                }
            }
        }
    };
}
superquadric_common!(PySuperquadrics, {
    /// Half-length along x.
    #[getter]
    fn rx(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.rxyz6(py)?[0])
    }
    /// Half-length along y.
    #[getter]
    fn ry(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.rxyz6(py)?[2])
    }
    /// Half-length along z.
    #[getter]
    fn rz(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.rxyz6(py)?[4])
    }
    /// `(rx, ry, rz)`.
    #[getter]
    fn rxyz(&self, py: Python<'_>) -> PyResult<Vector3> {
        let r = self.rxyz6(py)?;
        Ok(Vector3::from_arr([r[0], r[2], r[4]]))
    }
    /// `(rx, ry, rz)`.
    fn getrxyz(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.rxyz(py)
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let r = self.rxyz6(py)?;
        let e = self.eps_pair(py)?;
        Ok(format!("<Superquadrics rx={} ry={} rz={} eps1={} eps2={}>", r[0], r[2], r[4], e[0], e[1]))
    }
});
superquadric_common!(PyPolySuperellipsoid, {
    /// `[rx+, rx-, ry+, ry-, rz+, rz-]`.
    #[getter]
    fn rxyz(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        Ok(self.rxyz6(py)?.to_vec())
    }
    /// `[rx+, rx-, ry+, ry-, rz+, rz-]`.
    fn getrxyz(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.rxyz(py)
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let r = self.rxyz6(py)?;
        let e = self.eps_pair(py)?;
        Ok(format!("<PolySuperellipsoid rxyz={r:?} eps1={} eps2={}>", e[0], e[1]))
    }
});

/// A superellipsoid (`kind = "Superquadrics"`, `r = [rx, ry, rz]`) or poly-superellipsoid
/// (`kind = "PolySuperellipsoid"`, `r = [rx+, rx-, ry+, ry-, rz+, rz-]`) body, not yet in the
/// scene, whose geometric frame has orientation `ori` (identity if None); the body's state sits
/// at the mass centre (`pos`, the origin unless given) with principal axes, mass = density ×
/// volume, inertia = density × principal moments × `inertiaScale`.
#[pyfunction]
#[pyo3(signature = (kind, r, eps1, eps2, material, ori = None, pos = None, inertia_scale = 1.0, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _superquadric(
    py: Python<'_>,
    kind: &str,
    r: Vec<f64>,
    eps1: f64,
    eps2: f64,
    material: &Bound<'_, PyAny>,
    ori: Option<&Bound<'_, PyAny>>,
    pos: Option<&Bound<'_, PyAny>>,
    inertia_scale: f64,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let shape = match (kind, r.len()) {
        ("Superquadrics", 3) => Shape3::from(Superellipsoid::new(r[0], r[1], r[2], eps1, eps2).map_err(sim_err)?),
        ("PolySuperellipsoid", 6) => Shape3::from(
            PolySuperellipsoid::new([r[0], r[1]], [r[2], r[3]], [r[4], r[5]], eps1, eps2).map_err(sim_err)?,
        ),
        ("Superquadrics", n) => {
            return Err(PyValueError::new_err(format!(
                "rxyz has {n} half-lengths: a superellipsoid needs 3 (rx, ry, rz)"
            )))
        }
        ("PolySuperellipsoid", n) => {
            return Err(PyValueError::new_err(format!(
                "rxyz has {n} half-lengths: a poly-superellipsoid needs 6 (rx+, rx-, ry+, ry-, rz+, rz-)"
            )))
        }
        _ => return Err(PyValueError::new_err(format!("unknown superquadric kind '{kind}'"))),
    };
    if !(inertia_scale.is_finite() && inertia_scale > 0.0) {
        return Err(PyValueError::new_err(format!(
            "inertiaScale = {inertia_scale} is out of range: must be a finite number > 0"
        )));
    }
    let q: Quat = match ori {
        Some(o) => extract_quat(o, "orientation")?,
        None => Quat::identity(),
    };
    let p: Vec3 = match pos {
        Some(o) => super::values::extract_arr::<3>(o, "pos")?.into(),
        None => Vec3::zeros(),
    };
    let rho = mat_density(py, material)?;
    let mp = *shape.mass_properties().expect("superquadric");
    let st = State::<D3> {
        pos: p,
        ori: q * mp.rotation,
        mass: rho * mp.volume,
        inertia: mp.principal_moments * (rho * inertia_scale),
        ..Default::default()
    };
    let mut b = Body::new(shape, 0, st);
    b.aspherical = true;
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

/// Geometry of a contact found by `sudodem.contact(a, b)` (the fields of SudoDEM's
/// `PolySuperellipsoidGeom`/`SuperquadricsGeom`, plus the work of the search).
#[pyclass(name = "ContactGeometry", module = "sudodem._core", get_all)]
#[allow(non_snake_case)]
pub struct PyContactGeometry {
    /// Penetration depth (> 0).
    pub PenetrationDepth: f64,
    /// Unit normal from body a to body b.
    pub normal: Vector3,
    /// The spherical angles (α, β) of the normal (Eq. 13), the warm start of the next search.
    pub contactAngle: Vector2,
    /// Contact point (midway between point1 and point2).
    pub contactPoint: Vector3,
    /// Point of a's surface deepest inside b.
    pub point1: Vector3,
    /// Point of b's surface deepest inside a.
    pub point2: Vector3,
    /// Iterations of the search (0 for analytic pairs).
    pub iterations: u32,
    /// Support-function evaluations.
    pub supportCalls: u32,
    /// Whether GJK ran.
    pub usedGJK: bool,
    /// Whether the kernels overlapped and EPA gave the depth (GJK particles).
    pub usedEPA: bool,
    /// Whether the search converged.
    pub converged: bool,
}

#[pymethods]
impl PyContactGeometry {
    /// Alias of `PenetrationDepth` (ScGeom's name).
    #[getter]
    #[pyo3(name = "penetrationDepth")]
    fn penetration_depth(&self) -> f64 {
        self.PenetrationDepth
    }
    fn __repr__(&self) -> String {
        format!(
            "<ContactGeometry depth={} normal={:?} iterations={} supportCalls={}>",
            self.PenetrationDepth,
            self.normal.v.as_slice(),
            self.iterations,
            self.supportCalls
        )
    }
}

/// Parse an algorithm name.
pub fn parse_algorithm(s: &str) -> PyResult<Algorithm> {
    Algorithm::parse(s).ok_or_else(|| {
        PyValueError::new_err(format!("algorithm = '{s}' is out of range: must be 'PCN', 'GJK' or 'hybrid'"))
    })
}

/// Contact geometry of two bodies (in a scene or not), or None when they do not touch;
/// `stats=True` returns `(geometry or None, stats dict)`.
#[pyfunction]
#[pyo3(signature = (a, b, algorithm = "hybrid", warm = None))]
pub fn _contact(
    py: Python<'_>,
    a: &Bound<'_, PyBody>,
    b: &Bound<'_, PyBody>,
    algorithm: &str,
    warm: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Option<PyContactGeometry>, Py<PyDict>)> {
    let algo = parse_algorithm(algorithm)?;
    let (sa, ta) = body3(&a.borrow(), py)?;
    let (sb, tb) = body3(&b.borrow(), py)?;
    let w: Option<Vec3> = match warm {
        Some(w) => {
            let v = Vec3::from(super::values::extract_arr::<3>(w, "warm")?);
            if !(v.norm() > 0.0 && v.iter().all(|x| x.is_finite())) {
                return Err(PyValueError::new_err("warm must be a finite non-zero vector"));
            }
            Some(v.normalize())
        }
        None => None,
    };
    let (t, st) = query(&sa, &ta.pos, &ta.ori, &sb, &tb.pos, &tb.ori, algo, w.as_ref());
    let d = PyDict::new(py);
    d.set_item("iterations", st.iterations)?;
    d.set_item("supportCalls", st.support_calls)?;
    d.set_item("usedGJK", st.used_gjk)?;
    d.set_item("usedEPA", st.used_epa)?;
    d.set_item("converged", st.converged)?;
    let v3 = |v: Vec3| Vector3::from_arr(v.into());
    let g = t.map(|t| PyContactGeometry {
        PenetrationDepth: t.depth,
        normal: v3(t.normal),
        contactAngle: Vector2::from_arr(contact_angle(t.normal.x, t.normal.y, t.normal.z)),
        contactPoint: v3(t.contact_point),
        point1: v3(t.point1),
        point2: v3(t.point2),
        iterations: st.iterations,
        supportCalls: st.support_calls,
        usedGJK: st.used_gjk,
        usedEPA: st.used_epa,
        converged: st.converged,
    });
    Ok((g, d.unbind()))
}

/// Narrow-phase statistics of the scene of dimension `dim` since the last reset (each `O.run`
/// resets them): a dict with `calls`, `touching`, `iterations` (total), `meanIterations`,
/// `p50Iterations`, `p99Iterations`, `maxIterations`, `supportCalls`, `gjk` (queries where GJK
/// ran), `gjkFraction`, `notConverged`, `histogram` (queries per iteration count).
#[pyfunction]
#[pyo3(signature = (dim = 3, reset = false))]
pub fn _contact_stats(py: Python<'_>, dim: usize, reset: bool) -> PyResult<Py<PyDict>> {
    let h = global(dim);
    let st = {
        let mut g = h.lock(py);
        match &mut *g {
            AnyScene::D3(s) => {
                let t = s.contact_stats();
                if reset {
                    s.reset_contact_stats();
                }
                t
            }
            AnyScene::D2(s) => {
                let t = s.contact_stats();
                if reset {
                    s.reset_contact_stats();
                }
                t
            }
        }
    };
    let d = PyDict::new(py);
    d.set_item("calls", st.calls)?;
    d.set_item("touching", st.touching)?;
    d.set_item("iterations", st.iterations)?;
    d.set_item("meanIterations", st.mean_iterations())?;
    d.set_item("p50Iterations", st.percentile(0.5))?;
    d.set_item("p99Iterations", st.percentile(0.99))?;
    let max = st.histogram.iter().rposition(|&x| x > 0).unwrap_or(0);
    d.set_item("maxIterations", max)?;
    d.set_item("supportCalls", st.support_calls)?;
    d.set_item("gjk", st.gjk)?;
    d.set_item("gjkFraction", if st.calls > 0 { st.gjk as f64 / st.calls as f64 } else { 0.0 })?;
    d.set_item("epa", st.epa)?;
    d.set_item("epaFraction", if st.calls > 0 { st.epa as f64 / st.calls as f64 } else { 0.0 })?;
    d.set_item("notConverged", st.not_converged)?;
    d.set_item("histogram", st.histogram.clone())?;
    Ok(d.unbind())
}

/// Porosity of the box `[start, end]` of the 3D scene by voxel sampling (`utils.voxelPorosity`).
#[pyfunction]
#[pyo3(signature = (resolution, start, end))]
pub fn _voxel_porosity(
    py: Python<'_>,
    resolution: usize,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let lo = Vec3::from(super::values::extract_arr::<3>(start, "start")?);
    let hi = Vec3::from(super::values::extract_arr::<3>(end, "end")?);
    let h = global(3);
    let mut g = h.lock(py);
    match &mut *g {
        AnyScene::D3(s) => crate::utils::voxel_porosity(s, resolution, lo, hi).map_err(sim_err),
        AnyScene::D2(_) => Err(PyTypeError::new_err("voxelPorosity needs the 3D scene")),
    }
}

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
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<Clump of {} members>", self.members(py)?.len()))
    }
}

fn disc_arg(v: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    match v {
        None => Ok(0),
        Some(v) => Ok(super::values::arg_int(v, "discretization", 0, 2000)? as usize),
    }
}

#[pymethods]
impl super::containers::BodyContainer {
    /// `O.bodies.appendClumped(bodies, discretization=0)`: append the bodies and make them one
    /// rigid clump; returns `(clumpId, [memberIds])`. Mass, mass centre and inertia are those of
    /// the union with overlaps counted once (`discretization`: lines of the overlap quadrature
    /// along the smallest extent, 0 = 60; without overlaps the members' exact properties are
    /// summed). The clump moves with the members' momentum and angular momentum.
    #[pyo3(name = "appendClumped", signature = (bodies, discretization = None))]
    fn append_clumped(
        &self,
        py: Python<'_>,
        bodies: &Bound<'_, PyAny>,
        discretization: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(usize, Vec<usize>)> {
        let disc = disc_arg(discretization)?;
        if bodies.cast::<PyBody>().is_ok() {
            return Err(PyTypeError::new_err(
                "O.bodies.appendClumped: expected a list of bodies (the members), got a single Body",
            ));
        }
        let ids: Vec<usize> = self.append(py, bodies)?.extract(py)?;
        let cid = self.clump_ids(py, &ids, disc);
        match cid {
            Ok(c) => Ok((c, ids)),
            Err(e) => {
                // all or nothing: the appended members go again
                for &id in &ids {
                    let _ = self.erase_id(py, id);
                }
                Err(e)
            }
        }
    }
    /// `O.bodies.clump(ids, discretization=0)`: make the existing bodies `ids` one rigid clump
    /// (as `appendClumped`); returns the clump's id.
    #[pyo3(name = "clump", signature = (ids, discretization = None))]
    fn clump_py(
        &self,
        py: Python<'_>,
        ids: &Bound<'_, PyAny>,
        discretization: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let disc = disc_arg(discretization)?;
        let ids: Vec<i64> = ids.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "O.bodies.clump: ids must be a list of body ids, got {}",
                super::values::type_name(ids)
            ))
        })?;
        let ids: Vec<usize> = ids
            .into_iter()
            .map(|i| {
                usize::try_from(i)
                    .map_err(|_| pyo3::exceptions::PyValueError::new_err(format!("ids: {i} is not a body id (>= 0)")))
            })
            .collect::<PyResult<_>>()?;
        self.clump_ids(py, &ids, disc)
    }
}

#[pymethods]
impl super::containers::BodyContainer {
    /// `O.bodies.releaseFromClump(id, clumpId, discretization=0)`: member `id` leaves the clump
    /// (keeping its velocity); the clump's mass properties become those of the remaining members
    /// (a clump left empty is erased).
    #[pyo3(name = "releaseFromClump", signature = (id, clumpId, discretization = None))]
    #[allow(non_snake_case)]
    fn release_from_clump(
        &self,
        py: Python<'_>,
        id: &Bound<'_, PyAny>,
        clumpId: &Bound<'_, PyAny>,
        discretization: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", 0, u32::MAX as i64)? as usize;
        let c = super::values::arg_int(clumpId, "clumpId", 0, u32::MAX as i64)? as usize;
        let d = disc_arg(discretization)?;
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.release_from_clump(id, c, d))
            .map_err(super::handle::sim_err)
    }
    /// `O.bodies.addToClump(ids, clumpId, discretization=0)`: standalone bodies (or whole clumps,
    /// whose members are taken over) join the clump; its mass properties are recomputed.
    #[pyo3(name = "addToClump", signature = (ids, clumpId, discretization = None))]
    #[allow(non_snake_case)]
    fn add_to_clump(
        &self,
        py: Python<'_>,
        ids: &Bound<'_, PyAny>,
        clumpId: &Bound<'_, PyAny>,
        discretization: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let ids: Vec<usize> = match ids.try_iter() {
            Ok(it) => it
                .map(|x| Ok(super::values::arg_int(&x?, "ids", 0, u32::MAX as i64)? as usize))
                .collect::<PyResult<_>>()?,
            Err(_) => vec![super::values::arg_int(ids, "ids", 0, u32::MAX as i64)? as usize],
        };
        let c = super::values::arg_int(clumpId, "clumpId", 0, u32::MAX as i64)? as usize;
        let d = disc_arg(discretization)?;
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.add_to_clump(&ids, c, d)).map_err(super::handle::sim_err)
    }
    /// `O.bodies.replaceByClumps(ctList, amounts, discretization=0, seed=None)`: replace the
    /// fractions `amounts` of the standalone spheres by clumps of the templates `ctList`
    /// (`utils.clumpTemplate`), each scaled to the volume of the sphere it replaces and randomly
    /// oriented; returns `[(clumpId, [memberIds]), ...]` (`sudodem._clumps.replace_by_clumps`).
    #[pyo3(name = "replaceByClumps", signature = (ctList, amounts, discretization = None, seed = None))]
    #[allow(non_snake_case)]
    fn replace_by_clumps(
        slf: Bound<'_, Self>,
        ctList: &Bound<'_, PyAny>,
        amounts: &Bound<'_, PyAny>,
        discretization: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let discretization = disc_arg(discretization)?;
        let f = py.import("sudodem._clumps")?.getattr("replace_by_clumps")?;
        Ok(f.call1((slf, ctList, amounts, discretization, seed))?.unbind())
    }
    /// `O.bodies.updateClumpProperties(excludeList=[], discretization=0)`: recompute every
    /// clump's mass properties (but those listed) from its members' current shapes and masses.
    #[pyo3(name = "updateClumpProperties", signature = (excludeList = None, discretization = None))]
    #[allow(non_snake_case)]
    fn update_clump_properties(
        &self,
        py: Python<'_>,
        excludeList: Option<Vec<usize>>,
        discretization: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let d = disc_arg(discretization)?;
        let ex = excludeList.unwrap_or_default();
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.update_clump_properties(&ex, d))
            .map_err(super::handle::sim_err)
    }
}

/// `_core._sphere_union_volume(centres, radii, discretization=0)`: the volume, centroid and
/// inertia tensor (density 1, about the centroid) of a union of spheres, as the clumps compute
/// them ([`crate::clump::union_mass`]).
#[pyfunction]
#[pyo3(signature = (centres, radii, discretization = 0))]
pub fn _sphere_union_volume(
    centres: Vec<[f64; 3]>,
    radii: Vec<f64>,
    discretization: usize,
) -> PyResult<(f64, [f64; 3], [[f64; 3]; 3])> {
    use crate::math::Vec3;
    if centres.len() != radii.len() || radii.is_empty() {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "centres and radii must be non-empty and of the same length",
        ));
    }
    if radii.iter().any(|r| !(r.is_finite() && *r > 0.0)) || centres.iter().flatten().any(|x| !x.is_finite()) {
        return Err(pyo3::exceptions::PyValueError::new_err("radii must be > 0 and the centres finite"));
    }
    let members: Vec<crate::clump::MemberMass<'_>> = centres
        .iter()
        .zip(&radii)
        .map(|(c, &r)| {
            let c = Vec3::new(c[0], c[1], c[2]);
            let v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
            crate::clump::MemberMass {
                mass: v,
                centre: c,
                inertia: nalgebra::Matrix3::identity() * (0.4 * v * r * r),
                ball: (c, r),
                is_ball: true,
                lo: c - Vec3::repeat(r),
                hi: c + Vec3::repeat(r),
                inside: Box::new(move |p: &Vec3| (p - c).norm_squared() <= r * r),
                density: 1.0,
            }
        })
        .collect();
    let u = crate::clump::union_mass(&members, discretization, 3);
    let i = u.inertia;
    Ok((u.mass, [u.centre.x, u.centre.y, u.centre.z], std::array::from_fn(|r| std::array::from_fn(|c| i[(r, c)]))))
}

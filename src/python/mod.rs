//! PyO3 bindings (cargo feature `python`): the extension module `sudodem._core`.

pub mod body;
pub mod display;
pub mod engines;
pub mod gjk;
pub mod handle;
pub mod material;
pub mod omega;
pub mod omega_compat;
pub mod superquadrics;
pub mod values;
pub mod vtk;

#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use pyo3::prelude::*;

/// The compiled core of the `sudodem` Python package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use engines::*;
    m.add_class::<values::Vector3>()?;
    m.add_class::<values::Vector2>()?;
    m.add_class::<values::Quaternion>()?;
    m.add_class::<omega::Omega>()?;
    m.add_class::<omega::BodyContainer>()?;
    m.add_class::<omega::InteractionContainer>()?;
    m.add_class::<omega::MaterialContainer>()?;
    m.add_class::<omega::ForceContainer>()?;
    m.add_class::<omega::PyInteraction>()?;
    m.add_class::<omega::ScGeom>()?;
    m.add_class::<omega::FrictPhys>()?;
    m.add_class::<body::PyBody>()?;
    m.add_class::<body::PyState>()?;
    m.add_class::<body::PySphere>()?;
    m.add_class::<body::PyDisk>()?;
    m.add_class::<body::PyWall>()?;
    m.add_class::<material::PyMaterial>()?;
    m.add_class::<material::PyFrictMat>()?;
    m.add_class::<material::PyRolFrictMat>()?;
    m.add_class::<material::PySuperquadricsMat>()?;
    m.add_class::<material::PyPolySuperellipsoidMat>()?;
    m.add_class::<material::PyGjkParticleMat>()?;
    m.add_class::<superquadrics::PySuperquadrics>()?;
    m.add_class::<superquadrics::PyPolySuperellipsoid>()?;
    m.add_class::<superquadrics::PyContactGeometry>()?;
    m.add_class::<gjk::PyGjkParticle>()?;
    m.add_class::<gjk::PyFacet>()?;
    m.add_class::<Bo1SuperquadricsAabb>()?;
    m.add_class::<Bo1PolySuperellipsoidAabb>()?;
    m.add_class::<Ig2Superquadrics>()?;
    m.add_class::<Ig2PolySuperellipsoid>()?;
    m.add_class::<Ig2WallSuperquadrics>()?;
    m.add_class::<Ig2WallPolySuperellipsoid>()?;
    m.add_class::<Ip2Superquadrics>()?;
    m.add_class::<Ip2PolySuperellipsoid>()?;
    m.add_class::<SuperquadricsLawPy>()?;
    m.add_class::<PolySuperellipsoidLawPy>()?;
    m.add_class::<Bo1GjkParticleAabb>()?;
    m.add_class::<Bo1FacetAabb>()?;
    m.add_class::<Ig2GjkParticle>()?;
    m.add_class::<Ig2WallGjkParticle>()?;
    m.add_class::<Ig2FacetGjkParticle>()?;
    m.add_class::<Ig2FacetSphere>()?;
    m.add_class::<Ig2FacetSuperquadrics>()?;
    m.add_class::<Ig2FacetPolySuperellipsoid>()?;
    m.add_class::<Ip2GjkParticle>()?;
    m.add_class::<GjkParticleLawPy>()?;
    m.add_class::<PyFunctor>()?;
    m.add_class::<PyBoundFunctor>()?;
    m.add_class::<PyGeomFunctor>()?;
    m.add_class::<PyPhysFunctor>()?;
    m.add_class::<PyLawFunctor>()?;
    m.add_class::<Bo1SphereAabb>()?;
    m.add_class::<Bo1WallAabb>()?;
    m.add_class::<Bo1DiskAabb>()?;
    m.add_class::<Ig2SphereSphere>()?;
    m.add_class::<Ig2SphereSphere6D>()?;
    m.add_class::<Ig2WallSphere>()?;
    m.add_class::<Ig2DiskDisk>()?;
    m.add_class::<Ig2WallDisk>()?;
    m.add_class::<Ip2Frict>()?;
    m.add_class::<Ip2RolFrict>()?;
    m.add_class::<Law2CundallStrack>()?;
    m.add_class::<RollingResistanceLawPy>()?;
    m.add_class::<PyEngine>()?;
    m.add_class::<PyForceResetter>()?;
    m.add_class::<PyCollider>()?;
    m.add_class::<PyInteractionLoop>()?;
    m.add_class::<PyNewton>()?;
    m.add_class::<PyPyRunner>()?;
    m.add_function(wrap_pyfunction!(omega::_sphere, m)?)?;
    m.add_function(wrap_pyfunction!(gjk::_gjk_particle, m)?)?;
    m.add_function(wrap_pyfunction!(gjk::_facet, m)?)?;
    m.add_function(wrap_pyfunction!(omega::_disk, m)?)?;
    m.add_function(wrap_pyfunction!(omega::_wall, m)?)?;
    m.add_function(wrap_pyfunction!(omega::_unbalanced_force, m)?)?;
    m.add_function(wrap_pyfunction!(omega::_kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(omega::set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(superquadrics::_superquadric, m)?)?;
    m.add_function(wrap_pyfunction!(superquadrics::_contact, m)?)?;
    m.add_function(wrap_pyfunction!(superquadrics::_contact_stats, m)?)?;
    m.add_function(wrap_pyfunction!(superquadrics::_voxel_porosity, m)?)?;
    m.add_function(wrap_pyfunction!(vtk::_vtk_write, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

//! Membranes seen from Python: `Node`, `O.nodes`, `O.nodeforces`, `O.elements`, the `TriElement`
//! shape, `FEMdriver` and the membrane functors, over [`crate::fem`] and
//! [`crate::engine::FemDriver`].

use super::body::{body_do, BodyInner, PyBody};
use super::engines::{detached, PyEngine, PyFunctor, PyGeomFunctor, PyPhysFunctor};
use super::handle::{sim_err, AnyScene, SceneHandle};
use super::values::{arg_bool, arg_f64, arg_int, extract_arr, finite, type_name, Vector3};
use crate::engine::{Engine, FemDriver};
use crate::fem::{FemState, Node};
use crate::law::{GeomFunctor as RGeom, PhysFunctor as RPhys};
use crate::material::MaterialKind;
use crate::math::{Real, Vec3, D2, D3};
use crate::scene::Scene;
use crate::shape::{Shape3, TriElement};
use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};

const NOT3D: &str = "membranes are 3D only: this is a 2D scene";

fn scene3(g: &mut AnyScene) -> PyResult<&mut Scene<D3>> {
    match g {
        AnyScene::D3(s) => Ok(s),
        AnyScene::D2(_) => Err(PyTypeError::new_err(NOT3D)),
    }
}

/// What a `Node` object stands for: its own data, or node `id` of a scene.
pub enum NodeInner {
    /// Not in a scene yet.
    Own(Node),
    /// Node `id` of the scene (made in generation `gen`).
    Attached(Arc<SceneHandle>, usize, u64),
}

/// A membrane node (SudoDEM's `Node`): `pos`, `vel`, `mass` (0: lumped from its triangles at
/// the first step), `refPos`, `blockedDOFs` (`'xyz'` letters: a blocked direction keeps its
/// velocity), `isDamped`, `groupMask`; read-only `id`, `iterBorn`, `timeBorn`; `displ()`.
/// Nodes have no rotations (`angVel`, `ori`, `inertia` read as zero / identity).
#[pyclass(name = "Node", module = "sudodem._core")]
pub struct PyNode {
    /// The data.
    pub inner: Mutex<NodeInner>,
}

impl PyNode {
    fn with<R>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut Node, &mut Option<&mut FemState>) -> PyResult<R>,
    ) -> PyResult<R> {
        let mut g = self.inner.lock().unwrap();
        match &mut *g {
            NodeInner::Own(n) => f(n, &mut None),
            NodeInner::Attached(h, id, gen) => {
                let (h, id, gen) = (h.clone(), *id, *gen);
                drop(g);
                if h.generation.load(Ordering::SeqCst) != gen {
                    return Err(PyRuntimeError::new_err(format!(
                        "this Node refers to node {id} of a scene that has since been reset or loaded; get it again with O.nodes[{id}]"
                    )));
                }
                let mut sg = h.lock(py);
                let s = scene3(&mut sg)?;
                let fem = &mut s.fem;
                let mut n = fem
                    .nodes
                    .get(id)
                    .cloned()
                    .ok_or_else(|| PyIndexError::new_err(format!("node {id} no longer exists")))?;
                let r = f(&mut n, &mut Some(&mut *fem))?;
                if fem.nodes[id] != n {
                    fem.nodes[id] = n;
                    fem.dirty = true;
                    fem.version += 1;
                }
                Ok(r)
            }
        }
    }
    fn id(&self) -> Option<usize> {
        match &*self.inner.lock().unwrap() {
            NodeInner::Attached(_, id, _) => Some(*id),
            NodeInner::Own(_) => None,
        }
    }
}

fn vec3(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec3> {
    let a = extract_arr::<3>(v, what)?;
    for x in a {
        finite(x, what)?;
    }
    Ok(a.into())
}

fn parse_node_dofs(s: &str) -> PyResult<u8> {
    let mut bits = 0u8;
    for c in s.chars() {
        match c {
            'x' => bits |= 1,
            'y' => bits |= 2,
            'z' => bits |= 4,
            'X' | 'Y' | 'Z' => {} // nodes do not rotate
            _ => {
                return Err(PyValueError::new_err(format!(
                    "blockedDOFs = '{s}' is out of range: letters must be among 'xyzXYZ' (nodes have translations only)"
                )))
            }
        }
    }
    Ok(bits)
}

#[pymethods]
impl PyNode {
    #[new]
    #[pyo3(signature = (pos = None, vel = None, mass = 0.0, blockedDOFs = "", isDamped = true, groupMask = 1))]
    #[allow(non_snake_case)]
    fn new(
        pos: Option<&Bound<'_, PyAny>>,
        vel: Option<&Bound<'_, PyAny>>,
        mass: f64,
        blockedDOFs: &str,
        isDamped: bool,
        groupMask: i32,
    ) -> PyResult<Self> {
        let mut n = Node::new(match pos {
            Some(p) => vec3(p, "pos")?,
            None => Vec3::zeros(),
        });
        if let Some(v) = vel {
            n.vel = vec3(v, "vel")?;
        }
        if !(mass >= 0.0 && mass.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "mass = {mass} is out of range: must be >= 0 (0: lumped from the node's triangles)"
            )));
        }
        n.mass = mass;
        n.blocked = parse_node_dofs(blockedDOFs)?;
        n.is_damped = isDamped;
        n.group_mask = groupMask;
        Ok(PyNode { inner: Mutex::new(NodeInner::Own(n)) })
    }
    /// Index in `O.nodes` (−1 while not in a scene).
    #[getter]
    fn get_id(&self) -> i64 {
        self.id().map_or(-1, |i| i as i64)
    }
    /// Position.
    #[getter]
    fn get_pos(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |n, _| Ok(Vector3::from_arr(n.pos.into())))
    }
    #[setter]
    fn set_pos(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = vec3(v, "pos")?;
        self.with(py, |n, _| {
            n.pos = p;
            Ok(())
        })
    }
    /// Velocity.
    #[getter]
    fn get_vel(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |n, _| Ok(Vector3::from_arr(n.vel.into())))
    }
    #[setter]
    fn set_vel(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = vec3(v, "vel")?;
        self.with(py, |n, _| {
            n.vel = p;
            Ok(())
        })
    }
    /// Reference position (where the node was made; `displ()` is measured from it).
    #[getter(refPos)]
    fn get_ref_pos(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |n, _| Ok(Vector3::from_arr(n.ref_pos.into())))
    }
    #[setter(refPos)]
    fn set_ref_pos(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = vec3(v, "refPos")?;
        self.with(py, |n, _| {
            n.ref_pos = p;
            Ok(())
        })
    }
    /// Lumped mass (0 until the FEMdriver's first step computes ρ t A/3 from its triangles).
    #[getter]
    fn get_mass(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |n, _| Ok(n.mass))
    }
    #[setter]
    fn set_mass(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = arg_f64(v, "mass")?;
        if !(m >= 0.0 && m.is_finite()) {
            return Err(PyValueError::new_err(format!("mass = {m} is out of range: must be a finite number >= 0")));
        }
        self.with(py, |n, _| {
            n.mass = m;
            Ok(())
        })
    }
    /// Blocked translations as letters of `'xyz'` (a blocked direction keeps its velocity:
    /// `'xyz'` with zero velocity fixes the node).
    #[getter(blockedDOFs)]
    fn get_blocked(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |n, _| {
            Ok(['x', 'y', 'z'].iter().enumerate().filter(|(k, _)| n.blocked_trans(*k)).map(|(_, c)| *c).collect())
        })
    }
    #[setter(blockedDOFs)]
    fn set_blocked(&self, py: Python<'_>, v: &str) -> PyResult<()> {
        let b = parse_node_dofs(v)?;
        self.with(py, |n, _| {
            n.blocked = b;
            Ok(())
        })
    }
    /// Whether the driver's local damping acts on the node.
    #[getter(isDamped)]
    fn get_damped(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |n, _| Ok(n.is_damped))
    }
    #[setter(isDamped)]
    fn set_damped(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let b = arg_bool(v, "isDamped")?;
        self.with(py, |n, _| {
            n.is_damped = b;
            Ok(())
        })
    }
    /// `groupMask` (also `mask`).
    #[getter(groupMask)]
    fn get_group_mask(&self, py: Python<'_>) -> PyResult<i32> {
        self.with(py, |n, _| Ok(n.group_mask))
    }
    #[setter(groupMask)]
    fn set_group_mask(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = arg_int(v, "groupMask", i32::MIN as i64, i32::MAX as i64)? as i32;
        self.with(py, |n, _| {
            n.group_mask = m;
            Ok(())
        })
    }
    /// `mask` (= `groupMask`).
    #[getter(mask)]
    fn get_mask(&self, py: Python<'_>) -> PyResult<i32> {
        self.get_group_mask(py)
    }
    #[setter(mask)]
    fn set_mask(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_group_mask(py, v)
    }
    /// Step at which the node was put in the scene (−1 before).
    #[getter(iterBorn)]
    fn get_iter_born(&self, py: Python<'_>) -> PyResult<i64> {
        self.with(py, |n, _| Ok(n.iter_born))
    }
    /// Time at which the node was put in the scene (−1 before).
    #[getter(timeBorn)]
    fn get_time_born(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |n, _| Ok(n.time_born))
    }
    /// Angular velocity: always zero (nodes have translations only).
    #[getter(angVel)]
    fn get_ang_vel(&self) -> Vector3 {
        Vector3::from_arr([0.0; 3])
    }
    /// Orientation: always the identity (nodes do not rotate).
    #[getter]
    fn get_ori(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, super::values::Quaternion { q: nalgebra::UnitQuaternion::identity() })?.into_any())
    }
    /// Rotational inertia: zero (nodes do not rotate).
    #[getter]
    fn get_inertia(&self) -> Vector3 {
        Vector3::from_arr([0.0; 3])
    }
    /// Displacement from the reference position, `pos − refPos`.
    fn displ(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |n, _| Ok(Vector3::from_arr((n.pos - n.ref_pos).into())))
    }
    /// Total force on the node in the last step (`O.nodeforces.f(id)`; zero while not in a scene).
    #[getter]
    fn get_force(&self, py: Python<'_>) -> PyResult<Vector3> {
        let id = self.id();
        self.with(py, |_, fem| {
            let f = match (id, fem) {
                (Some(i), Some(fem)) => fem.node_forces.get(i).copied().unwrap_or_default(),
                _ => Vec3::zeros(),
            };
            Ok(Vector3::from_arr(f.into()))
        })
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let id = self.get_id();
        self.with(py, |n, _| Ok(format!("<Node #{id} at ({}, {}, {})>", n.pos.x, n.pos.y, n.pos.z)))
    }
}

/// `O.nodes`: the membrane nodes (`len`, `[i]`, iteration, `append(node or list)`).
#[pyclass(name = "NodeContainer", module = "sudodem._core")]
pub struct NodeContainer {
    h: Arc<SceneHandle>,
}

impl NodeContainer {
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        NodeContainer { h }
    }
    fn len_of(&self, py: Python<'_>) -> PyResult<usize> {
        let mut g = self.h.lock(py);
        Ok(match &mut *g {
            AnyScene::D3(s) => s.fem.nodes.len(),
            AnyScene::D2(_) => 0,
        })
    }
    fn attached(&self, py: Python<'_>, id: usize) -> PyResult<Py<PyNode>> {
        let gen = self.h.generation.load(Ordering::SeqCst);
        Py::new(py, PyNode { inner: Mutex::new(NodeInner::Attached(self.h.clone(), id, gen)) })
    }
    fn append_one(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        let pn = obj
            .cast::<PyNode>()
            .map_err(|_| PyTypeError::new_err(format!("O.nodes.append: expected a Node, got {}", type_name(obj))))?;
        let pn = pn.borrow();
        let mut inner = pn.inner.lock().unwrap();
        let node = match &*inner {
            NodeInner::Attached(_, id, _) => {
                return Err(PyValueError::new_err(format!("this node is already in the scene as node {id}")))
            }
            NodeInner::Own(n) => n.clone(),
        };
        let id = {
            let mut g = self.h.lock(py);
            let s = scene3(&mut g)?;
            let mut n = node;
            n.iter_born = s.iter as i64;
            n.time_born = s.time;
            s.fem.add_node(n).map_err(sim_err)?
        };
        *inner = NodeInner::Attached(self.h.clone(), id, self.h.generation.load(Ordering::SeqCst));
        Ok(id)
    }
}

#[pymethods]
impl NodeContainer {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.len_of(py)
    }
    fn __getitem__(&self, py: Python<'_>, i: i64) -> PyResult<Py<PyNode>> {
        let n = self.len_of(py)? as i64;
        let k = if i < 0 { i + n } else { i };
        if k < 0 || k >= n {
            return Err(PyIndexError::new_err(format!("node index {i} out of range (O has {n} nodes)")));
        }
        self.attached(py, k as usize)
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let n = self.len_of(py)?;
        let items = (0..n).map(|k| self.attached(py, k)).collect::<PyResult<Vec<_>>>()?;
        Ok(PyList::new(py, items)?.call_method0("__iter__")?.unbind())
    }
    /// Append a Node (its id) or a list of Nodes (their ids).
    fn append(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        use pyo3::IntoPyObjectExt;
        if obj.cast::<PyNode>().is_ok() {
            return self.append_one(py, obj)?.into_py_any(py);
        }
        let mut ids = vec![];
        for x in
            obj.try_iter().map_err(|_| PyTypeError::new_err("O.nodes.append: expected a Node or a list of Nodes"))?
        {
            ids.push(self.append_one(py, &x?)?);
        }
        ids.into_py_any(py)
    }
    /// Positions of all nodes as an (n, 3) numpy array.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        use numpy::IntoPyArray;
        let mut g = self.h.lock(py);
        let s = scene3(&mut g)?;
        let n = s.fem.nodes.len();
        let data: Vec<f64> = s.fem.nodes.iter().flat_map(|x| [x.pos.x, x.pos.y, x.pos.z]).collect();
        Ok(numpy::ndarray::Array2::from_shape_vec((n, 3), data).expect("n × 3").into_pyarray(py))
    }
}

/// `O.nodeforces`: the total force on each node in the last step (`f(id)`).
#[pyclass(name = "NodeForceContainer", module = "sudodem._core")]
pub struct NodeForceContainer {
    h: Arc<SceneHandle>,
}

impl NodeForceContainer {
    /// The container of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>) -> Self {
        NodeForceContainer { h }
    }
}

#[pymethods]
impl NodeForceContainer {
    /// Force on node `id` in the last step: its triangles' elastic forces, the contact forces they
    /// received (split by the barycentric coordinates of the contact points), surface loads and
    /// gravity.
    fn f(&self, py: Python<'_>, id: i64) -> PyResult<Vector3> {
        let mut g = self.h.lock(py);
        let s = scene3(&mut g)?;
        let n = s.fem.nodes.len();
        if id < 0 || id as usize >= n {
            return Err(PyIndexError::new_err(format!("node id {id} out of range (O has {n} nodes)")));
        }
        Ok(Vector3::from_arr(s.fem.node_forces.get(id as usize).copied().unwrap_or_default().into()))
    }
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        let mut g = self.h.lock(py);
        Ok(scene3(&mut g).map(|s| s.fem.nodes.len()).unwrap_or(0))
    }
}

/// Ids of the membrane triangles of the scene, in id order (`O.elements` lists their bodies).
#[pyfunction]
pub fn _element_ids(py: Python<'_>) -> PyResult<Vec<usize>> {
    let h = super::omega::global(3);
    let mut g = h.lock(py);
    let s = scene3(&mut g)?;
    Ok(crate::engine::element_ids(&s.bodies).collect())
}

/// The node of the 3D scene at `pos` (within 1e-12 of the coordinates' size), appended when
/// there is none; its id.
#[pyfunction]
pub fn _node_at(py: Python<'_>, pos: &Bound<'_, PyAny>) -> PyResult<usize> {
    let p = vec3(pos, "node position")?;
    let h = super::omega::global(3);
    let mut g = h.lock(py);
    let s = scene3(&mut g)?;
    let tol = 1e-12 * (1.0 + p.amax());
    if let Some(k) = s.fem.nodes.iter().position(|n| (n.pos - p).amax() <= tol) {
        return Ok(k);
    }
    let mut n = Node::new(p);
    n.iter_born = s.iter as i64;
    n.time_born = s.time;
    s.fem.add_node(n).map_err(sim_err)
}

/// A membrane-triangle body (not yet in `O.bodies`) on nodes `ids` of the 3D scene.
#[pyfunction]
#[pyo3(signature = (ids, material, half_thick = 0.0, color = None))]
pub fn _tri_element(
    py: Python<'_>,
    ids: [i64; 3],
    material: &Bound<'_, PyAny>,
    half_thick: f64,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let h = super::omega::global(3);
    let mut g = h.lock(py);
    let s = scene3(&mut g)?;
    let n = s.fem.nodes.len() as i64;
    if let Some(&k) = ids.iter().find(|&&k| k < 0 || k >= n) {
        return Err(PyIndexError::new_err(format!("node id {k} out of range (O has {n} nodes)")));
    }
    let mut b = crate::utils::tri_element(&s.fem, ids.map(|k| k as u32), 0, half_thick).map_err(sim_err)?;
    if let (Some(c), Shape3::TriElement(t)) = (color, &mut b.shape) {
        t.color = [c.0, c.1, c.2];
    }
    Ok(PyBody { inner: Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

/// Node positions and triangles of the lateral surface of a cylinder (`CylindricalWall`):
/// (list of positions, list of node-index triples).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn _cylinder_mesh(
    bottom: [f64; 3],
    radius: f64,
    height: f64,
    segments: i64,
) -> PyResult<(Vec<[f64; 3]>, Vec<[u32; 3]>)> {
    if segments < 3 {
        return Err(PyValueError::new_err(format!(
            "elm_res = {segments} is out of range: must be 3..10000 (nodes around the cylinder)"
        )));
    }
    let m = crate::fem::Mesh::cylinder(bottom.into(), radius, height, segments as usize).map_err(sim_err)?;
    Ok((m.nodes.iter().map(|p| [p.x, p.y, p.z]).collect(), m.triangles))
}

fn node_positions(fem: &FemState, ids: &[u32; 3]) -> Option<[Vec3; 3]> {
    let p = |k: usize| fem.nodes.get(ids[k] as usize).map(|n| n.pos);
    Some([p(0)?, p(1)?, p(2)?])
}

/// The Cauchy stress (world axes, row-major 3 × 3) and the principal Green strains of membrane
/// triangle `id` with the scene's first FEMdriver's constants (None without a driver or a
/// reference configuration).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn _element_state(py: Python<'_>, id: usize) -> PyResult<Option<([f64; 9], [f64; 2])>> {
    let h = super::omega::global(3);
    let mut g = h.lock(py);
    let s = scene3(&mut g)?;
    let Some(Shape3::TriElement(t)) = s.bodies.get(id).map(|b| &b.shape) else {
        return Err(PyValueError::new_err(format!("body #{id} is not a TriElement")));
    };
    let d = s.engines.iter().find_map(|e| match &e.engine {
        Engine::Fem(d) => Some(d),
        _ => None,
    });
    let (Some(d), Some(r)) = (d, &t.reference) else { return Ok(None) };
    let Ok(el) = d.elasticity() else { return Ok(None) };
    let Some(x) = node_positions(&s.fem, &t.nodes) else {
        return Err(PyIndexError::new_err(format!("TriElement #{id} names a node that O.nodes does not have")));
    };
    let sig = r.cauchy_stress(&x, &el);
    let e = r.green_strain(&x);
    let eig = e.symmetric_eigenvalues();
    let (lo, hi) = (eig[0].min(eig[1]), eig[0].max(eig[1]));
    let mut out = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            out[3 * i + j] = sig[(i, j)];
        }
    }
    Ok(Some((out, [hi, lo])))
}

/// Membrane triangle shape (SudoDEM's `TriElement`; view on a body): `nodes` (ids in `O.nodes`),
/// `vertices`, `normal`, `area` (current), `refArea`, `halfThick` (contact margin), `surfLoad`
/// (a pressure on the side the normal points to: force −p A n shared by the three nodes),
/// `setRefConf()`.
#[pyclass(name = "TriElement", module = "sudodem._core")]
pub struct PyTriElement {
    /// The body.
    pub body: Py<PyBody>,
}

impl PyTriElement {
    fn with<R>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut TriElement, &crate::body::State<crate::math::D3>) -> PyResult<R>,
    ) -> PyResult<R> {
        let b = self.body.borrow(py);
        body_do!(b, py, body, D => {
            let r: PyResult<R> = match as_tri(&mut *body) {
                Some((t, st)) => f(t, &st),
                None => Err(PyTypeError::new_err("not a TriElement")),
            };
            r
        })
    }
}

trait AsTri {
    fn as_tri(&mut self) -> Option<(&mut TriElement, crate::body::State<crate::math::D3>)>;
}
impl AsTri for crate::body::Body<crate::math::D3> {
    fn as_tri(&mut self) -> Option<(&mut TriElement, crate::body::State<crate::math::D3>)> {
        let st = self.state.clone();
        match &mut self.shape {
            Shape3::TriElement(t) => Some((t, st)),
            _ => None,
        }
    }
}
impl AsTri for crate::body::Body<crate::math::D2> {
    fn as_tri(&mut self) -> Option<(&mut TriElement, crate::body::State<crate::math::D3>)> {
        None
    }
}
fn as_tri<B: AsTri>(b: &mut B) -> Option<(&mut TriElement, crate::body::State<crate::math::D3>)> {
    b.as_tri()
}

#[pymethods]
impl PyTriElement {
    /// Ids of the three nodes in `O.nodes`.
    #[getter]
    fn nodes(&self, py: Python<'_>) -> PyResult<Vec<u32>> {
        self.with(py, |t, _| Ok(t.nodes.to_vec()))
    }
    /// The three vertices (current node positions).
    #[getter]
    fn vertices(&self, py: Python<'_>) -> PyResult<Vec<Vector3>> {
        self.with(py, |t, st| Ok(t.corners(&st.pos).iter().map(|v| Vector3::from_arr((*v).into())).collect()))
    }
    /// Unit normal (v1 − v0) × (v2 − v0) normalised (current).
    #[getter]
    fn normal(&self, py: Python<'_>) -> PyResult<Vector3> {
        self.with(py, |t, _| Ok(Vector3::from_arr(t.normal().into())))
    }
    /// Current area.
    #[getter]
    fn area(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |t, _| Ok(t.area()))
    }
    /// Area of the reference configuration (NaN before it is set).
    #[getter(refArea)]
    fn ref_area(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |t, _| Ok(t.reference.as_ref().map_or(Real::NAN, |r| r.area)))
    }
    /// Radius of the ball swept over the triangle for contacts (0: flat).
    #[getter(halfThick)]
    fn get_half_thick(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |t, _| Ok(t.half_thick))
    }
    #[setter(halfThick)]
    fn set_half_thick(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = arg_f64(v, "halfThick")?;
        if !(x >= 0.0 && x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "halfThick = {x} is out of range: must be a finite number >= 0"
            )));
        }
        self.with(py, |t, _| {
            t.half_thick = x;
            Ok(())
        })?;
        self.body.borrow(py).bump(py);
        Ok(())
    }
    /// Pressure on the side the normal points to \[Pa\] (force −p A n, a third to each node;
    /// negative: pulls along the normal).
    #[getter(surfLoad)]
    fn get_surf_load(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |t, _| Ok(t.surf_load))
    }
    #[setter(surfLoad)]
    fn set_surf_load(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = finite(arg_f64(v, "surfLoad")?, "surfLoad")?;
        self.with(py, |t, _| {
            t.surf_load = x;
            Ok(())
        })
    }
    /// Make the current configuration (the nodes' positions) the stress-free reference.
    #[pyo3(name = "setRefConf")]
    fn set_ref_conf(&self, py: Python<'_>) -> PyResult<()> {
        let attached = match &*self.body.borrow(py).inner.lock().unwrap() {
            BodyInner::Attached(h, id, _) => Some((h.clone(), *id)),
            _ => None,
        };
        match attached {
            Some((h, id)) => {
                let mut g = h.lock(py);
                let s = scene3(&mut g)?;
                let nodes = match s.bodies.get(id).map(|b| &b.shape) {
                    Some(Shape3::TriElement(t)) => t.nodes,
                    _ => return Err(PyTypeError::new_err("not a TriElement")),
                };
                let x = node_positions(&s.fem, &nodes).ok_or_else(|| {
                    PyIndexError::new_err(format!("TriElement #{id} names a node that O.nodes does not have"))
                })?;
                let r = crate::fem::Reference::of(&x).map_err(sim_err)?;
                if let Some(Shape3::TriElement(t)) = s.bodies.get_mut(id).map(|b| &mut b.shape) {
                    t.reference = Some(r);
                }
                Ok(())
            }
            None => self.with(py, |t, st| {
                let x = t.corners(&st.pos);
                t.reference = Some(crate::fem::Reference::of(&x).map_err(sim_err)?);
                Ok(())
            }),
        }
    }
    /// Cauchy membrane stress (world axes, a `Matrix3`) with the FEMdriver's constants; None
    /// without a driver or before the first step.
    #[getter]
    fn stress(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let id = self.body_id(py)?;
        match _element_state(py, id)? {
            Some((s, _)) => {
                let m = py.import("sudodem.minieigen")?.getattr("Matrix3")?;
                Ok(m.call1((s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8]))?.unbind())
            }
            None => Ok(py.None()),
        }
    }
    /// Principal Green–Lagrange strains (largest first); None before the first step.
    #[getter(principalStrains)]
    fn principal_strains(&self, py: Python<'_>) -> PyResult<Option<(f64, f64)>> {
        let id = self.body_id(py)?;
        Ok(_element_state(py, id)?.map(|(_, e)| (e[0], e[1])))
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |t, _| Ok(format!("<TriElement nodes={:?} area={}>", t.nodes, t.area())))
    }
}

impl PyTriElement {
    fn body_id(&self, py: Python<'_>) -> PyResult<usize> {
        match &*self.body.borrow(py).inner.lock().unwrap() {
            BodyInner::Attached(_, id, _) => Ok(*id),
            _ => Err(PyValueError::new_err("this TriElement is not in O.bodies yet")),
        }
    }
}

/// The value of FEMdriver attribute `name`.
pub(crate) fn get_attr(py: Python<'_>, d: &FemDriver, name: &str) -> PyResult<Option<Py<PyAny>>> {
    use pyo3::IntoPyObjectExt;
    Ok(Some(match name {
        "damping" => d.damping.into_py_any(py)?,
        "young" => d.young.into_py_any(py)?,
        "nu" => d.nu.into_py_any(py)?,
        "thickness" => d.thickness.into_py_any(py)?,
        "gravity" => Py::new(py, Vector3::from_arr(d.gravity))?.into_any(),
        "tensionOnly" => d.tension_only.into_py_any(py)?,
        "maxVelocitySq" => d.max_velocity_sq.into_py_any(py)?,
        "bending" | "rotIncr" => false.into_py_any(py)?,
        "bendThickness" => 0.0.into_py_any(py)?,
        "warnNoForceReset" => true.into_py_any(py)?,
        "mask" => (-1).into_py_any(py)?,
        _ => return Ok(None),
    }))
}

/// Set FEMdriver attribute `name` (false: no such attribute).
pub(crate) fn set_attr(d: &mut FemDriver, name: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let num = |what: &str| -> PyResult<f64> { finite(arg_f64(v, what)?, what) };
    match name {
        "damping" => {
            let x = num(name)?;
            if !(0.0..1.0).contains(&x) {
                return Err(PyValueError::new_err(format!("damping = {x} is out of range: must be in [0, 1)")));
            }
            d.damping = x;
        }
        "young" => {
            let x = num(name)?;
            if !(x > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "young = {x} is out of range: must be > 0 (Young's modulus of the membrane, Pa)"
                )));
            }
            d.young = x;
        }
        "nu" => {
            let x = num(name)?;
            if !(0.0..0.5).contains(&x) {
                return Err(PyValueError::new_err(format!(
                    "nu = {x} is out of range: must be in [0, 0.5) (Poisson's ratio)"
                )));
            }
            d.nu = x;
        }
        "thickness" => {
            let x = num(name)?;
            if !(x > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "thickness = {x} is out of range: must be > 0 (membrane thickness, m)"
                )));
            }
            d.thickness = x;
        }
        "gravity" => d.gravity = super::engines::vec_arg(v, "gravity")?,
        "tensionOnly" => d.tension_only = arg_bool(v, name)?,
        "bending" | "rotIncr" => {
            if arg_bool(v, name)? {
                return Err(PyValueError::new_err(format!(
                    "{name} = True is not available in sudodem: membranes carry in-plane (membrane) forces only, \
                     without plate bending (README, 'Membranes')"
                )));
            }
        }
        "bendThickness" => {
            if num(name)? != 0.0 {
                return Err(PyValueError::new_err(
                    "bendThickness: plate bending is not available in sudodem (membranes carry in-plane forces only)",
                ));
            }
        }
        "warnNoForceReset" => {
            arg_bool(v, name)?;
        }
        "mask" => {
            let m = arg_int(v, name, i32::MIN as i64, i32::MAX as i64)?;
            if m != -1 {
                return Err(PyValueError::new_err(format!(
                    "mask = {m}: FEMdriver moves every node in sudodem (only mask = -1 is available)"
                )));
            }
        }
        "maxVelocitySq" => return Err(PyValueError::new_err("maxVelocitySq is read-only")),
        _ => return Ok(false),
    }
    Ok(true)
}

/// `FEMdriver(damping=0.2, young=0, nu=0, thickness=0, gravity=(0, 0, 0))`: moves the membrane
/// nodes each step (place it after `InteractionLoop`): every node gets its triangles' elastic
/// forces (constant-strain triangles, Saint Venant–Kirchhoff plane stress of `young`, `nu` and
/// `thickness`), the contact forces its triangles received split by the barycentric coordinates of
/// the contact points, the triangles' `surfLoad` and `gravity`; then leapfrog integration with
/// local `damping`. Node masses left at 0 are lumped from the triangles (ρ t A/3, ρ the
/// triangles' material density). `tensionOnly=True` (the default): the membrane wrinkles instead
/// of carrying compression (Pipkin's relaxed energy); False: plain Saint Venant–Kirchhoff in
/// compression too. `bending=True` (plate bending) is not available. Read-only
/// `maxVelocitySq`. Formulas: the crate's `sudodem::fem` documentation.
#[pyclass(name = "FEMdriver", module = "sudodem._core", extends = PyEngine)]
pub struct PyFemDriver;

#[pymethods]
impl PyFemDriver {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
        let e = Engine::Fem(Box::default());
        Ok(PyClassInitializer::from(detached(e, kwargs, "FEMdriver", vec![], &[])?).add_subclass(Self))
    }
    /// Stable time step estimate of the scene's membranes with this driver's constants: the
    /// smallest triangle altitude over the in-plane wave speed √(E/(ρ(1 − ν²))).
    #[pyo3(name = "criticalDt")]
    fn critical_dt(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<f64> {
        let d = slf.as_super().with(py, |s, _| match &s.engine {
            Engine::Fem(d) => Ok((**d).clone()),
            _ => Err(PyValueError::new_err("not a FEMdriver")),
        })?;
        let h = super::omega::global(3);
        let mut g = h.lock(py);
        let s = scene3(&mut g)?;
        d.critical_dt(&s.bodies, &s.materials, &s.fem).map_err(sim_err)
    }
}

/// Membrane geometry functors: `shrinkFactor` is accepted at 0 only.
macro_rules! membrane_geom {
    ($rs:ident, $pyname:literal, $variant:ident) => {
        #[doc = concat!("`", $pyname, "`: contacts of membrane triangles (as facets swept by `halfThick`).")]
        #[pyclass(name = $pyname, module = "sudodem._core", extends = PyGeomFunctor)]
        pub struct $rs;
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (shrinkFactor = 0.0, **kwargs))]
            #[allow(non_snake_case)]
            fn new(shrinkFactor: f64, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                if shrinkFactor != 0.0 {
                    return Err(PyValueError::new_err(format!(
                        "shrinkFactor = {shrinkFactor}: only 0 (no shrinking) is available in sudodem"
                    )));
                }
                let label = super::engines::label_from(kwargs, $pyname, &[])?;
                Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
                    .add_subclass(PyGeomFunctor { f: Mutex::new(RGeom::$variant) })
                    .add_subclass($rs))
            }
        }
    };
}

membrane_geom!(Ig2TriElementSphere, "Ig2_TriElement_Sphere_ScGeom", TriElementSphere);
membrane_geom!(
    Ig2TriElementPolySuperellipsoid,
    "Ig2_TriElement_PolySuperellipsoid_ScGeom",
    TriElementPolySuperellipsoid
);
membrane_geom!(Ig2TriElementSuperquadrics, "Ig2_TriElement_Superquadrics_ScGeom", TriElementSuperquadrics);
membrane_geom!(Ig2TriElementGjkParticle, "Ig2_TriElement_GJKParticle_ScGeom", TriElementGjkParticle);

/// Membrane physics functors (`frictAngle` in radians; NaN: the smaller of the two materials').
macro_rules! membrane_phys {
    ($rs:ident, $pyname:literal, $kind:ident) => {
        #[doc = concat!("`", $pyname, "`: a membrane's `RolFrictMat` with a particle material; kn, ks the harmonic means of their Kn, Ks; `frictAngle` (NaN: the smaller of the materials').")]
        #[pyclass(name = $pyname, module = "sudodem._core", extends = PyPhysFunctor)]
        pub struct $rs;
        #[pymethods]
        impl $rs {
            #[new]
            #[pyo3(signature = (frictAngle = f64::NAN, **kwargs))]
            #[allow(non_snake_case)]
            fn new(frictAngle: f64, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PyClassInitializer<Self>> {
                if !frictAngle.is_nan() && !(0.0..std::f64::consts::FRAC_PI_2).contains(&frictAngle) {
                    return Err(PyValueError::new_err(format!(
                        "frictAngle = {frictAngle} is out of range: must be in [0, π/2) radians (or NaN: from the materials)"
                    )));
                }
                let label = super::engines::label_from(kwargs, $pyname, &[])?;
                Ok(PyClassInitializer::from(PyFunctor { label: Mutex::new(label) })
                    .add_subclass(PyPhysFunctor { f: RPhys::Membrane(MaterialKind::$kind, frictAngle) })
                    .add_subclass($rs))
            }
        }
    };
}

membrane_phys!(Ip2RolFrictPolySuperellipsoid, "Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys", PolySuperellipsoid);
membrane_phys!(Ip2RolFrictSuperquadrics, "Ip2_RolFrictMat_SuperquadricsMat_FrictPhys", Superquadrics);
membrane_phys!(Ip2RolFrictGjkParticle, "Ip2_RolFrictMat_GJKParticleMat_FrictPhys", GjkParticle);

/// Register the membrane classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyNode>()?;
    m.add_class::<NodeContainer>()?;
    m.add_class::<NodeForceContainer>()?;
    m.add_class::<PyTriElement>()?;
    m.add_class::<PyFemDriver>()?;
    m.add_class::<Ig2TriElementSphere>()?;
    m.add_class::<Ig2TriElementPolySuperellipsoid>()?;
    m.add_class::<Ig2TriElementSuperquadrics>()?;
    m.add_class::<Ig2TriElementGjkParticle>()?;
    m.add_class::<Ip2RolFrictPolySuperellipsoid>()?;
    m.add_class::<Ip2RolFrictSuperquadrics>()?;
    m.add_class::<Ip2RolFrictGjkParticle>()?;
    m.add_function(wrap_pyfunction!(_element_ids, m)?)?;
    m.add_function(wrap_pyfunction!(_node_at, m)?)?;
    m.add_function(wrap_pyfunction!(_tri_element, m)?)?;
    m.add_function(wrap_pyfunction!(_cylinder_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(_element_state, m)?)?;
    Ok(())
}

//! `O` (SudoDEM's `Omega`): its attributes, engines, energies, save/load and reset. The run loop
//! is in `run`, the containers (`O.bodies`, ...) in `containers`, the interaction views in `views`.

use super::containers::{BodyContainer, ForceContainer, InteractionContainer, MaterialContainer};
use super::engines::{EngineInner, PyEngine, PyPyRunner};
use super::handle::{sim_err, AnyScene, SceneHandle};
use super::material::{MatInner, PyMaterial};
use super::run::in_drive;
use super::values::type_name;
use crate::material::Material;
use crate::math::{D2, D3};
use crate::scene::Scene;
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::Ordering;
use std::sync::{Arc, OnceLock};

static O3: OnceLock<Arc<SceneHandle>> = OnceLock::new();
static O2: OnceLock<Arc<SceneHandle>> = OnceLock::new();

/// The process-wide scene of a dimension.
pub fn global(dim: usize) -> Arc<SceneHandle> {
    if dim == 2 {
        O2.get_or_init(|| SceneHandle::new(2)).clone()
    } else {
        O3.get_or_init(|| SceneHandle::new(3)).clone()
    }
}

/// The simulation (`O`): time, engines, bodies, interactions, materials, forces.
#[pyclass(name = "Omega", module = "sudodem._core")]
pub struct Omega {
    /// The scene.
    pub h: Arc<SceneHandle>,
}

/// Checkpoint bytes by dimension and mark.
type TmpStore = std::sync::Mutex<std::collections::HashMap<(usize, String), Vec<u8>>>;

/// Scenes saved in memory by `O.saveTmp`, by dimension and mark.
pub(crate) fn tmp_store() -> &'static TmpStore {
    static STORE: OnceLock<TmpStore> = OnceLock::new();
    STORE.get_or_init(Default::default)
}

impl Omega {
    /// The checkpoint bytes of the scene with the Python side's state (`sudodem._checkpoint`).
    pub(crate) fn checkpoint_bytes(&self, py: Python<'_>) -> PyResult<Vec<u8>> {
        // From a PyRunner the loop is parked between two engines with the scene consistent (the
        // checkpoint records where in the step it is): saving is allowed, as SudoDEM's scripts do.
        if !in_drive() {
            self.ensure_stopped("cannot save the scene")?;
        }
        let extra: Vec<u8> = py.import("sudodem._checkpoint")?.call_method0("extra_state")?.extract()?;
        let mut callables = vec![];
        for (k, e) in self.h.py_engines.lock().unwrap().iter().enumerate() {
            if let Ok(r) = e.bind(py).cast::<PyPyRunner>() {
                if let Some(super::engines::PyCommand::Callable(c)) = &*r.borrow().cmd.lock().unwrap() {
                    let name = c.bind(py).getattr("__name__").map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
                    callables.push(format!("O.engines[{k}] calls {name}"));
                }
            }
        }
        if !callables.is_empty() {
            let msg = format!(
                "O.save: a PyRunner command given as a Python callable cannot be saved ({}); after loading, \
                 that PyRunner does nothing until its command is set again (use a command string to keep it)",
                callables.join(", ")
            );
            py.import("logging")?.call_method1("getLogger", ("sudodem",))?.call_method1("warning", (msg,))?;
        }
        let g = self.h.lock(py);
        crate::with_scene!(&*g, s, D => crate::checkpoint::save(s, &extra)).map_err(sim_err)
    }

    /// Replace the scene by the one in checkpoint `bytes` (checked completely first) and rebuild
    /// the Python objects that view it: materials, engines (with their labels as builtins, and
    /// PyRunner commands compiled in the caller's namespace), and the Python side's state.
    pub(crate) fn restore_checkpoint(&self, py: Python<'_>, bytes: &[u8]) -> PyResult<()> {
        if in_drive() {
            return Err(PyRuntimeError::new_err(
                "O.load/O.loadTmp cannot be called from inside the running simulation (e.g. from a PyRunner): \
                 call O.pause() there and load after the run returns",
            ));
        }
        // Everything that can fail happens before the current scene is touched: decoding and
        // validating the scene (Rust), the Python section, the engines' labels and commands.
        let (scene, extra) = if self.h.dim == 3 {
            let (s, e) = crate::checkpoint::load::<D3>(bytes).map_err(sim_err)?;
            (AnyScene::D3(s), e)
        } else {
            let (s, e) = crate::checkpoint::load::<D2>(bytes).map_err(sim_err)?;
            (AnyScene::D2(s), e)
        };
        let ckpt = py.import("sudodem._checkpoint")?;
        let extra_state = ckpt.call_method1("parse_extra", (pyo3::types::PyBytes::new(py, &extra),))?;
        let (mats, slots): (Vec<Material>, Vec<(String, String, String)>) = crate::with_scene!(&scene, s, D => (
            s.materials.clone(),
            s.engines
                .iter()
                .map(|e| {
                    let cmd = match &e.engine {
                        crate::engine::Engine::External { command, .. } => command.clone(),
                        _ => String::new(),
                    };
                    (e.class_name().to_string(), e.label.clone(), cmd)
                })
                .collect(),
        ));
        let core = py.import("sudodem._core")?;
        // PyRunner commands run in the namespace of the script calling O.load.
        let main = super::engines::caller_globals(py)?;
        let mut engines = Vec::with_capacity(slots.len());
        for (class, label, cmd) in slots.iter() {
            check_label(py, label)?;
            let obj = core.getattr(class.as_str())?.call0()?;
            if let Ok(r) = obj.cast::<PyPyRunner>() {
                if !cmd.is_empty() && !cmd.starts_with("<callable ") {
                    let code = py
                        .import("builtins")?
                        .getattr("compile")?
                        .call1((cmd.as_str(), "<PyRunner>", "exec"))
                        .map_err(|e| {
                        PyValueError::new_err(format!(
                            "checkpoint is corrupted (a PyRunner command does not compile: {}); nothing was loaded",
                            e.value(py)
                        ))
                    })?;
                    *r.borrow().cmd.lock().unwrap() =
                        Some(super::engines::PyCommand::Code(code.unbind(), main.clone_ref(py)));
                }
            }
            engines.push((obj.unbind(), label.clone()));
        }
        // From here on nothing fails: replace the scene and rebuild the views on it.
        self.pause(py)?;
        self.detach_all(py);
        {
            let mut g = self.h.lock(py);
            *g = scene;
        }
        self.h.generation.fetch_add(1, Ordering::SeqCst);
        let mut pm = Vec::with_capacity(mats.len());
        for (k, m) in mats.iter().enumerate() {
            pm.push(PyMaterial::wrap(py, m, MatInner::Attached(self.h.clone(), k))?);
        }
        *self.h.py_materials.lock().unwrap() = pm;
        let mut objs = Vec::with_capacity(engines.len());
        for (k, (obj, label)) in engines.into_iter().enumerate() {
            let pe = obj.bind(py).cast::<PyEngine>()?;
            *pe.borrow().inner.lock().unwrap() = EngineInner::Attached(self.h.clone(), k);
            set_builtin(py, &label, &obj)?;
            objs.push(obj);
        }
        *self.h.py_engines.lock().unwrap() = objs;
        ckpt.call_method1("apply_extra", (extra_state,))?;
        Ok(())
    }

    /// Give every Python engine/material object its own copy of the data and forget them.
    pub(crate) fn detach_all(&self, py: Python<'_>) {
        let engines: Vec<Py<PyAny>> = self.h.py_engines.lock().unwrap().drain(..).collect();
        for e in engines {
            if let Ok(pe) = e.bind(py).cast::<PyEngine>() {
                if let Ok(slot) = pe.borrow().snapshot(py) {
                    *pe.borrow().inner.lock().unwrap() = EngineInner::Detached(slot);
                }
            }
        }
        let mats: Vec<Py<PyAny>> = self.h.py_materials.lock().unwrap().drain(..).collect();
        for m in mats {
            if let Ok(pm) = m.bind(py).cast::<PyMaterial>() {
                if let Ok((mm, l)) = pm.borrow().with(py, |m, l| Ok((m.clone(), l.clone()))) {
                    *pm.borrow().inner.lock().unwrap() = MatInner::Detached(mm, l);
                }
            }
        }
    }

    pub(crate) fn ensure_stopped(&self, what: &str) -> PyResult<()> {
        if self.h.running.load(Ordering::SeqCst) {
            return Err(PyRuntimeError::new_err(format!(
                "{what} while the simulation is running: call O.pause() or O.wait() first"
            )));
        }
        Ok(())
    }
}

/// Write `bytes` to `file` through a temporary file beside it (same directory, a name no user
/// file has), renamed over `file` when complete; the temporary file is removed on failure.
pub(crate) fn write_atomically(file: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
    let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = file.with_file_name(format!(".{name}.sudodem-save-{}.tmp", std::process::id()));
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, file));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", file.display())))
}

/// What kind of foreign saved scene `bytes` look like (SudoDEM/YADE archives), if any.
fn foreign_archive(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(crate::checkpoint::MAGIC) {
        return None;
    }
    if bytes.starts_with(b"BZh") {
        Some("bzip2-compressed file (SudoDEM/YADE's .xml.bz2 archive?)")
    } else if bytes.starts_with(&[0x1f, 0x8b]) {
        Some("gzip-compressed file (SudoDEM/YADE's .xml.gz/.yade.gz archive?)")
    } else if bytes.starts_with(b"<?xml") || bytes.starts_with(b"<!DOCTYPE boost_serialization") {
        Some("XML file (SudoDEM/YADE's XML archive?)")
    } else if bytes.windows(22).take(64).any(|w| w == b"serialization::archive") {
        Some("boost binary archive (SudoDEM/YADE's binary save?)")
    } else {
        None
    }
}

/// A label must be a Python identifier that is not a keyword and does not replace one of
/// Python's own builtins (`label='print'` would break `print` for the rest of the process).
pub(crate) fn check_label(py: Python<'_>, label: &str) -> PyResult<()> {
    if label.is_empty() {
        return Ok(());
    }
    let ok: bool = py.import("sudodem._labels")?.call_method1("is_allowed", (label,))?.extract()?;
    if !ok {
        return Err(PyValueError::new_err(format!(
            "label = {label:?} is not allowed: a label becomes a script variable, so it must be a Python identifier \
             that is not a keyword and not the name of a Python builtin (print, list, __import__, ...)"
        )));
    }
    Ok(())
}

pub(crate) fn set_builtin(py: Python<'_>, label: &str, obj: &Py<PyAny>) -> PyResult<()> {
    if !label.is_empty() {
        py.import("builtins")?.setattr(label, obj.clone_ref(py))?;
    }
    Ok(())
}

#[pymethods]
impl Omega {
    #[new]
    #[pyo3(signature = (dim = 3))]
    fn new(dim: usize) -> PyResult<Self> {
        if dim != 2 && dim != 3 {
            return Err(PyValueError::new_err(format!("dim = {dim} is out of range: must be 2 or 3")));
        }
        Ok(Omega { h: global(dim) })
    }
    /// Iteration number.
    #[getter]
    fn iter(&self, py: Python<'_>) -> u64 {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.iter)
    }
    /// Simulated time.
    #[getter]
    fn time(&self, py: Python<'_>) -> f64 {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.time)
    }
    /// Wall-clock seconds since the scene was created.
    #[getter]
    fn realtime(&self, py: Python<'_>) -> f64 {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.real_time())
    }
    /// Time step.
    #[getter]
    fn dt(&self, py: Python<'_>) -> f64 {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.dt)
    }
    #[setter]
    fn set_dt(&self, py: Python<'_>, dt: &Bound<'_, PyAny>) -> PyResult<()> {
        let dt = super::values::arg_f64(dt, "O.dt")?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PyValueError::new_err(format!("O.dt = {dt} is out of range: must be a finite number > 0")));
        }
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.dt = dt);
        Ok(())
    }
    /// `O.periodic`: whether the scene is periodic in `O.cell` (see `sudodem._cell`).
    #[getter]
    fn periodic(&self, py: Python<'_>) -> bool {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.periodic)
    }
    #[setter]
    fn set_periodic(&self, py: Python<'_>, on: &Bound<'_, PyAny>) -> PyResult<()> {
        let on = super::values::arg_bool(on, "O.periodic")?;
        self.ensure_stopped("cannot change O.periodic")?;
        super::cell::_cell_set(py, self.h.dim, "periodic", vec![if on { 1.0 } else { 0.0 }])
    }
    /// `O.cell`: the periodic cell (`hSize`, `trsf`, `velGrad`, `setBox`, strain measures; a
    /// view, `sudodem._cell.Cell`).
    #[getter]
    fn cell(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(py.import("sudodem._cell")?.getattr("Cell")?.call1((self.h.dim,))?.unbind())
    }
    /// Stop when reaching this iteration (0: off).
    #[getter]
    #[pyo3(name = "stopAtIter")]
    fn stop_at_iter(&self, py: Python<'_>) -> u64 {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.stop_at_iter)
    }
    #[setter]
    #[pyo3(name = "stopAtIter")]
    fn set_stop_at_iter(&self, py: Python<'_>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = super::values::arg_int(v, "O.stopAtIter", 0, i64::MAX)? as u64;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.stop_at_iter = v);
        Ok(())
    }
    /// Number of worker threads.
    #[getter]
    #[pyo3(name = "numThreads")]
    fn num_threads(&self) -> usize {
        crate::parallel::num_threads()
    }
    /// Is a run in progress?
    #[getter]
    fn running(&self) -> bool {
        self.h.running.load(Ordering::SeqCst)
    }
    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.h.dim
    }
    /// The engine list.
    #[getter]
    fn engines(&self, py: Python<'_>) -> Vec<Py<PyAny>> {
        if let Some(p) = self.h.pending_engines.lock().unwrap().as_ref() {
            return p.iter().map(|e| e.clone_ref(py)).collect();
        }
        self.h.py_engines.lock().unwrap().iter().map(|e| e.clone_ref(py)).collect()
    }
    /// Assigned from inside the running loop (a PyRunner, a `doneHook`), the new list replaces
    /// the engines at the end of the current step (YADE's behaviour); otherwise at once.
    #[setter]
    fn set_engines(&self, py: Python<'_>, list: &Bound<'_, PyAny>) -> PyResult<()> {
        if super::run::in_drive() && self.h.running.load(Ordering::SeqCst) {
            let items: Vec<Py<PyAny>> = list
                .try_iter()
                .map_err(|_| PyTypeError::new_err("O.engines must be a list of engines"))?
                .map(|x| x.map(|x| x.unbind()))
                .collect::<PyResult<_>>()?;
            for (i, it) in items.iter().enumerate() {
                let e = it.bind(py).cast::<PyEngine>().map_err(|_| {
                    PyTypeError::new_err(format!("O.engines[{i}] must be an engine, got {}", type_name(it.bind(py))))
                })?;
                e.borrow()
                    .check_dimension(py, self.h.dim)
                    .map_err(|err| PyValueError::new_err(format!("O.engines[{i}]: {}", err.value(py))))?;
            }
            *self.h.pending_engines.lock().unwrap() = Some(items);
            let mut g = self.h.lock(py);
            crate::with_scene!(&mut *g, s, D => s.request_yield_after_step());
            return Ok(());
        }
        self.ensure_stopped("cannot assign O.engines")?;
        self.assign_engines(py, list)
    }
    /// Bodies.
    #[getter]
    fn bodies(&self) -> BodyContainer {
        BodyContainer::new(self.h.clone())
    }
    /// Interactions.
    #[getter]
    fn interactions(&self) -> InteractionContainer {
        InteractionContainer::new(self.h.clone())
    }
    /// Materials.
    #[getter]
    fn materials(&self) -> MaterialContainer {
        MaterialContainer::new(self.h.clone())
    }
    /// Forces and torques on bodies.
    #[getter]
    fn forces(&self) -> ForceContainer {
        ForceContainer::new(self.h.clone())
    }
    /// Membrane nodes (3D).
    #[getter]
    fn nodes(&self) -> super::fem::NodeContainer {
        super::fem::NodeContainer::new(self.h.clone())
    }
    /// The membrane triangles' bodies (3D), in id order.
    #[getter]
    fn elements(&self, py: Python<'_>) -> PyResult<Vec<super::body::PyBody>> {
        let ids: Vec<usize> = {
            let mut g = self.h.lock(py);
            match &mut *g {
                super::handle::AnyScene::D3(s) => crate::engine::element_ids(&s.bodies).collect(),
                super::handle::AnyScene::D2(_) => vec![],
            }
        };
        Ok(ids.into_iter().map(|k| super::body::PyBody::attached(self.h.clone(), k)).collect())
    }
    /// Total forces on the membrane nodes in the last step (`f(id)`).
    #[getter]
    fn nodeforces(&self) -> super::fem::NodeForceContainer {
        super::fem::NodeForceContainer::new(self.h.clone())
    }
    /// Track energies (`O.energy`): the dissipations by friction, viscous and local damping are
    /// accumulated while this is true.
    #[getter]
    #[pyo3(name = "trackEnergy")]
    fn track_energy(&self, py: Python<'_>) -> bool {
        let g = self.h.lock(py);
        crate::with_scene!(&*g, s, D => s.energy.enabled)
    }
    #[setter]
    #[pyo3(name = "trackEnergy")]
    fn set_track_energy(&self, py: Python<'_>, on: &Bound<'_, PyAny>) -> PyResult<()> {
        let on = super::values::arg_bool(on, "O.trackEnergy")?;
        self.ensure_stopped("cannot change O.trackEnergy")?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.energy.enabled = on);
        Ok(())
    }
    /// The energies (`keys()`, `items()`, `total()`, `[name]`, `clear()`): `kinTrans`, `kinRot`,
    /// `gravPotential`, `elastPotential` (state functions) and `plastDissip`, `viscDamp`,
    /// `nonviscDamp` (dissipated since tracking started; 0 unless `O.trackEnergy`).
    #[getter]
    fn energy(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let items: Vec<(&'static str, f64)> = {
            let g = self.h.lock(py);
            crate::with_scene!(&*g, s, D => s.energies())
        };
        let view = py.import("sudodem._energy")?.getattr("EnergyTracker")?;
        Ok(view.call1((items, self.h.dim))?.unbind())
    }
    /// Zero the accumulated dissipations (`O.energy.clear()`).
    #[pyo3(name = "_clear_energy")]
    fn clear_energy(&self, py: Python<'_>) -> PyResult<()> {
        self.ensure_stopped("cannot clear O.energy")?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let on = s.energy.enabled;
            s.energy = crate::scene::EnergyTracker { enabled: on, ..Default::default() };
        });
        Ok(())
    }
    /// Save the whole scene — bodies, materials, interactions with their shear history and
    /// warm-start normals, engines with their state and labels, time, iteration, the random
    /// generator of `rotate=True` — to `file` (versioned, compressed, checksummed binary; see
    /// `sudodem::checkpoint`). A PyRunner's command string is saved; a PyRunner given a Python
    /// callable cannot be, and is reported by name (a warning through `logging`).
    ///
    /// Any file name works, SudoDEM's included (`O.save('final_con.xml.bz2')`): the content is
    /// always sudodem's checkpoint format, whatever the extension (`quiet` is accepted for
    /// SudoDEM's scripts). The file is written to a temporary name beside it and renamed, so a
    /// failed save leaves any earlier file of that name intact and no temporary file behind.
    /// Allowed from a PyRunner (the run checkpoints itself between two engines).
    #[pyo3(signature = (file, quiet = false))]
    fn save(&self, py: Python<'_>, file: &Bound<'_, PyAny>, quiet: bool) -> PyResult<()> {
        let _ = quiet;
        let file = super::values::arg_path(file, "file")?;
        let bytes = self.checkpoint_bytes(py)?;
        write_atomically(&file, &bytes)
    }
    /// Load a scene saved by `O.save(file)`, replacing the current one. A file of a newer format,
    /// of the other dimension, truncated or corrupted raises `ValueError` and leaves the current
    /// scene untouched.
    ///
    /// SudoDEM's own files (XML or boost archives, `.xml.bz2`, `.yade.gz`) cannot be read: such
    /// a file raises `ValueError` saying so.
    #[pyo3(signature = (file, quiet = false))]
    fn load(&self, py: Python<'_>, file: &Bound<'_, PyAny>, quiet: bool) -> PyResult<()> {
        let _ = quiet;
        let file = super::values::arg_path(file, "file")?;
        let bytes = std::fs::read(&file)
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("cannot read {}: {e}", file.display())))?;
        if let Some(kind) = foreign_archive(&bytes) {
            return Err(PyValueError::new_err(format!(
                "{} is a {kind}, not a sudodem checkpoint: sudodem cannot read SudoDEM's or YADE's saved scenes; \
                 rebuild the scene with its script and save it with sudodem (O.save)",
                file.display()
            )));
        }
        self.restore_checkpoint(py, &bytes)
    }
    /// Save the scene in memory under `mark` (`O.loadTmp(mark)` restores it).
    #[pyo3(name = "saveTmp", signature = (mark = ""))]
    fn save_tmp(&self, py: Python<'_>, mark: &str) -> PyResult<()> {
        let bytes = self.checkpoint_bytes(py)?;
        tmp_store().lock().unwrap().insert((self.h.dim, mark.to_string()), bytes);
        Ok(())
    }
    /// Restore the scene saved in memory by `O.saveTmp(mark)`.
    #[pyo3(name = "loadTmp", signature = (mark = ""))]
    fn load_tmp(&self, py: Python<'_>, mark: &str) -> PyResult<()> {
        let bytes = tmp_store().lock().unwrap().get(&(self.h.dim, mark.to_string())).cloned();
        let bytes = bytes.ok_or_else(|| PyKeyError::new_err(format!("no scene saved by O.saveTmp({mark:?})")))?;
        self.restore_checkpoint(py, &bytes)
    }
    /// Empty the scene (bodies, interactions, materials, engines, time).
    fn reset(&self, py: Python<'_>) -> PyResult<()> {
        if in_drive() {
            return Err(PyRuntimeError::new_err(
                "O.reset() cannot be called from inside the running simulation (e.g. from a PyRunner)",
            ));
        }
        self.pause(py)?;
        self.detach_all(py);
        let mut g = self.h.lock(py);
        *g = if self.h.dim == 2 { AnyScene::D2(Scene::new()) } else { AnyScene::D3(Scene::new()) };
        self.h.generation.fetch_add(1, Ordering::SeqCst);
        Ok(())
    }
}

impl Omega {
    /// Replace the engine list now (the loop is not running, or is between two steps).
    pub(crate) fn assign_engines(&self, py: Python<'_>, list: &Bound<'_, PyAny>) -> PyResult<()> {
        let items: Vec<Bound<'_, PyAny>> = list
            .try_iter()
            .map_err(|_| PyTypeError::new_err("O.engines must be a list of engines"))?
            .collect::<PyResult<_>>()?;
        let mut slots = Vec::with_capacity(items.len());
        for (i, it) in items.iter().enumerate() {
            let e = it.cast::<PyEngine>().map_err(|_| {
                PyTypeError::new_err(format!("O.engines[{i}] must be an engine, got {}", type_name(it)))
            })?;
            e.borrow()
                .check_dimension(py, self.h.dim)
                .map_err(|err| PyValueError::new_err(format!("O.engines[{i}]: {}", err.value(py))))?;
            let pe = e.borrow();
            check_label(py, &pe.snapshot(py)?.label)?;
            for f in &pe.functors {
                if let Ok(pf) = f.bind(py).cast::<super::engines::PyFunctor>() {
                    check_label(py, &pf.borrow().label.lock().unwrap().clone())?;
                }
            }
            drop(pe);
            slots.push(e.borrow().snapshot(py)?);
        }
        // Old engines get their own copies; the new ones become views on the scene.
        let old: Vec<Py<PyAny>> = self.h.py_engines.lock().unwrap().drain(..).collect();
        for e in old {
            let pe = e.bind(py).cast::<PyEngine>()?.borrow();
            if let Ok(slot) = pe.snapshot(py) {
                *pe.inner.lock().unwrap() = EngineInner::Detached(slot);
            }
        }
        {
            let mut g = self.h.lock(py);
            crate::with_scene!(&mut *g, s, D => {
                s.engines = slots;
                s.engine_cursor = 0;
            });
        }
        let mut new = Vec::with_capacity(items.len());
        for (k, it) in items.iter().enumerate() {
            let pe = it.cast::<PyEngine>()?.borrow();
            *pe.inner.lock().unwrap() = EngineInner::Attached(self.h.clone(), k);
            new.push(it.clone().unbind());
        }
        *self.h.py_engines.lock().unwrap() = new;
        // Labels become script variables (builtins), as in SudoDEM.
        for it in &items {
            let pe = it.cast::<PyEngine>()?.borrow();
            let label = pe.snapshot(py)?.label;
            set_builtin(py, &label, &it.clone().unbind())?;
            for f in &pe.functors {
                if let Ok(pf) = f.bind(py).cast::<super::engines::PyFunctor>() {
                    let l = pf.borrow().label.lock().unwrap().clone();
                    set_builtin(py, &l, f)?;
                }
            }
        }
        Ok(())
    }
}

//! `O` (SudoDEM's `Omega`) and its containers: bodies, interactions, materials, forces; the
//! run loop (in the calling thread with the GIL released, or in a background thread).

use super::body::{finish_body, BodyInner, PyBody};
use super::engines::{EngineInner, PyEngine, PyPyRunner};
use super::handle::{sim_err, AnyScene, DimPy, SceneHandle};
use super::material::{MatInner, PyMaterial};
use super::values::{extract_arr, finite, type_name};
use crate::material::{FrictMat, Material};
use crate::math::{Dim, Linear, D2, D3};
use crate::scene::{Scene, Yield};
#[allow(unused_imports)]
use crate::shape::{ShapeGeometry, Solid};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyIndexError, PyKeyError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::sync::atomic::Ordering;
use std::sync::{Arc, OnceLock};
use std::time::Duration;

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

thread_local! {
    /// Set while this thread runs the simulation loop (a PyRunner called from it must not wait
    /// for the loop to end).
    static IN_DRIVE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Clears `running` (and the in-loop mark) however the loop ends, panics included.
struct RunGuard<'a>(&'a SceneHandle);
impl Drop for RunGuard<'_> {
    fn drop(&mut self) {
        IN_DRIVE.with(|f| f.set(false));
        self.0.running.store(false, Ordering::SeqCst);
    }
}

/// A progress bar on stderr for `O.run(n, wait=True)` on a terminal: steps done, steps/s, ETA.
struct Progress {
    start_iter: u64,
    target: u64,
    t0: std::time::Instant,
    last: std::time::Instant,
    shown: bool,
}

impl Progress {
    fn new(start_iter: u64, target: u64) -> Self {
        let now = std::time::Instant::now();
        Progress { start_iter, target, t0: now, last: now, shown: false }
    }
    /// Redraw at most every 0.25 s, and only once the run has lasted 1 s (short runs stay quiet).
    fn update(&mut self, iter: u64, done: bool) {
        use std::io::Write;
        let now = std::time::Instant::now();
        let el = now.duration_since(self.t0).as_secs_f64();
        if !done && (el < 1.0 || now.duration_since(self.last).as_secs_f64() < 0.25) {
            return;
        }
        if done && !self.shown {
            return;
        }
        self.last = now;
        self.shown = true;
        let total = (self.target - self.start_iter).max(1);
        let n = iter.saturating_sub(self.start_iter).min(total);
        let frac = n as f64 / total as f64;
        let rate = n as f64 / el.max(1e-9);
        let eta = if rate > 0.0 { (total - n) as f64 / rate } else { f64::INFINITY };
        let w = 30usize;
        let filled = ((frac * w as f64) as usize).min(w);
        let bar: String = "#".repeat(filled) + &".".repeat(w - filled);
        let mut e = std::io::stderr();
        let _ = write!(e, "\r[{bar}] {:5.1}% {n}/{total} steps, {rate:.0} steps/s, ETA {eta:.0} s ", 100.0 * frac);
        if done {
            let _ = writeln!(e);
        }
        let _ = e.flush();
    }
}

fn drive(h: &Arc<SceneHandle>, target: Option<u64>, foreground: bool, progress: bool) -> PyResult<()> {
    IN_DRIVE.with(|f| f.set(true));
    let _guard = RunGuard(h);
    let mut bar: Option<Progress> = None;
    if progress {
        if let Some(t) = target {
            let it = { crate::with_scene!(&*h.lock_nogil(), s, D => s.iter) };
            bar = Some(Progress::new(it, t));
        }
    }
    loop {
        let (r, iter) = {
            let mut g = h.lock_nogil();
            crate::with_scene!(&mut *g, s, D => (s.advance(target, &h.stop, Some(Duration::from_millis(20))), s.iter))
        };
        match r.map_err(sim_err)? {
            Yield::Done => {
                if let Some(b) = bar.as_mut() {
                    b.update(iter, true);
                }
                return Ok(());
            }
            Yield::Slice => {
                if let Some(b) = bar.as_mut() {
                    b.update(iter, false);
                }
                if foreground {
                    Python::attach(|py| py.check_signals())?;
                }
                if h.waiters.load(Ordering::SeqCst) > 0 {
                    std::thread::sleep(Duration::from_micros(300));
                }
            }
            Yield::External(k) => Python::attach(|py| -> PyResult<()> {
                let eng = h.py_engines.lock().unwrap().get(k).map(|e| e.clone_ref(py));
                if let Some(e) = eng {
                    if let Ok(r) = e.bind(py).cast::<PyPyRunner>() {
                        r.borrow().call(py)?;
                    }
                }
                Ok(())
            })?,
        }
    }
}

/// Stability estimate of the explicit integration: `sqrt(m / k)` for the lightest dynamic body and
/// the stiffest contact stiffness any material gives (`Kn` of stiffness materials, `young · r` of
/// `FrictMat` for that body's radius); the leapfrog of a spring–mass pair is stable for
/// `ω dt < 2` with `ω = sqrt(2k/m)`, i.e. `dt < 1.41 sqrt(m/k)`. `None` without bodies or stiffness.
fn stability_time_step<D: Dim>(s: &Scene<D>) -> Option<(f64, usize)> {
    use crate::shape::ShapeGeometry;
    let mut best: Option<(f64, usize)> = None;
    for b in s.bodies.iter().filter(|b| b.dynamic && b.state.mass > 0.0) {
        let r = b.shape.equivalent_radius().unwrap_or(0.0);
        let k = s
            .materials
            .iter()
            .map(|m| match m.stiffness() {
                Some((kn, _)) => kn,
                None => m.frict().young * r,
            })
            .fold(0.0, f64::max);
        if k > 0.0 {
            let t = (b.state.mass / k).sqrt();
            if best.is_none_or(|x| t < x.0) {
                best = Some((t, b.id));
            }
        }
    }
    best
}

/// Scenes saved in memory by `O.saveTmp`, by dimension and mark.
pub(crate) fn tmp_store() -> &'static std::sync::Mutex<std::collections::HashMap<(usize, String), Vec<u8>>> {
    static STORE: OnceLock<std::sync::Mutex<std::collections::HashMap<(usize, String), Vec<u8>>>> = OnceLock::new();
    STORE.get_or_init(Default::default)
}

impl Omega {
    /// The checkpoint bytes of the scene with the Python side's state (`sudodem._checkpoint`).
    fn checkpoint_bytes(&self, py: Python<'_>) -> PyResult<Vec<u8>> {
        // From a PyRunner the loop is parked between two engines with the scene consistent (the
        // checkpoint records where in the step it is): saving is allowed, as SudoDEM's scripts do.
        if !IN_DRIVE.with(|f| f.get()) {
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
    fn restore_checkpoint(&self, py: Python<'_>, bytes: &[u8]) -> PyResult<()> {
        if IN_DRIVE.with(|f| f.get()) {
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

    /// `O.run` with its arguments converted.
    #[allow(non_snake_case)]
    fn run_impl(&self, py: Python<'_>, nSteps: i64, wait: bool, quiet: bool) -> PyResult<()> {
        if nSteps < -1 {
            return Err(PyValueError::new_err(format!(
                "nSteps = {nSteps} is out of range: must be >= 0, or -1 to run until paused / stopAtIter / stopAtTime"
            )));
        }
        if self.h.running.load(Ordering::SeqCst) {
            if wait {
                return Err(PyRuntimeError::new_err(
                    "O.run(..., wait=True): a run is already in progress (O.wait() or O.pause() first)",
                ));
            }
            return Ok(());
        }
        let (target, dt_check) = {
            let mut g = self.h.lock(py);
            crate::with_scene!(&mut *g, s, D => {
                s.reset_contact_stats();
                ((nSteps >= 0).then(|| s.iter + nSteps as u64), (s.dt, stability_time_step(s)))
            })
        };
        if let (dt, Some((crit, id))) = dt_check {
            if dt > crit {
                let msg = format!(
                    "O.dt = {dt:.3e} s is above the stability estimate {crit:.3e} s = sqrt(m/k) of body #{id} (its \
                     mass against the stiffest contact stiffness of the materials): the run may blow up"
                );
                py.import("logging")?.call_method1("getLogger", ("sudodem",))?.call_method1("warning", (msg,))?;
            }
        }
        for e in self.h.py_engines.lock().unwrap().iter() {
            e.bind(py).cast::<PyEngine>()?.borrow().sync_functors(py)?;
        }
        self.h.stop.store(false, Ordering::SeqCst);
        self.h.run_target.store(target.unwrap_or(u64::MAX), Ordering::SeqCst);
        self.h.running.store(true, Ordering::SeqCst);
        if wait {
            use std::io::IsTerminal;
            let progress = !quiet && std::io::stderr().is_terminal();
            let h = self.h.clone();
            let escaped_before = { crate::with_scene!(&*self.h.lock(py), s, D => s.escaped_bodies().len()) };
            py.detach(move || drive(&h, target, true, progress))?;
            let escaped = { crate::with_scene!(&*self.h.lock(py), s, D => s.escaped_bodies()) };
            if escaped.len() > escaped_before {
                let ids: Vec<String> = escaped.iter().take(10).map(|i| format!("#{i}")).collect();
                let msg = format!(
                    "{} dynamic bod{} went through a one-sided wall and left the box ({}{}): a time step too \
                     large for the contact stiffness, or a wall on the wrong side?",
                    escaped.len(),
                    if escaped.len() == 1 { "y" } else { "ies" },
                    ids.join(", "),
                    if escaped.len() > 10 { ", ..." } else { "" }
                );
                py.import("logging")?.call_method1("getLogger", ("sudodem",))?.call_method1("warning", (msg,))?;
            }
            return Ok(());
        }
        let h = self.h.clone();
        let t = std::thread::spawn(move || {
            let r = drive(&h, target, false, false);
            if let Err(e) = r {
                Python::attach(|py| {
                    e.clone_ref(py).print(py);
                });
                *h.error.lock().unwrap() = Some(e);
            }
        });
        *self.h.thread.lock().unwrap() = Some(t);
        Ok(())
    }

    fn wait_impl(&self, py: Python<'_>) -> PyResult<()> {
        if IN_DRIVE.with(|f| f.get()) {
            return Err(PyRuntimeError::new_err("O.wait() cannot be called from inside the running simulation (e.g. from a PyRunner); use O.pause() to stop it"));
        }
        let t = self.h.thread.lock().unwrap().take();
        if let Some(t) = t {
            // Wait in short slices so that Ctrl-C (SIGINT) reaches Python: it stops the run at the
            // end of the current step and raises KeyboardInterrupt here.
            while !t.is_finished() {
                py.detach(|| std::thread::sleep(std::time::Duration::from_millis(20)));
                if let Err(e) = py.check_signals() {
                    self.h.stop.store(true, Ordering::SeqCst);
                    py.detach(|| {
                        let _ = t.join();
                    });
                    self.h.stop.store(false, Ordering::SeqCst);
                    return Err(e);
                }
            }
            let _ = t.join();
        }
        if let Some(e) = self.h.error.lock().unwrap().take() {
            return Err(e);
        }
        Ok(())
    }

    /// Give every Python engine/material object its own copy of the data and forget them.
    fn detach_all(&self, py: Python<'_>) {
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

    fn ensure_stopped(&self, what: &str) -> PyResult<()> {
        if self.h.running.load(Ordering::SeqCst) {
            return Err(PyRuntimeError::new_err(format!(
                "{what} while the simulation is running: call O.pause() or O.wait() first"
            )));
        }
        Ok(())
    }
}

/// The error of a SudoDEM feature that sudodem does not have yet (`sudodem._missing`).
pub(crate) fn not_available(py: Python<'_>, what: &str, feature: &str) -> PyErr {
    match py.import("sudodem._missing").and_then(|m| m.call_method1("error", (what, feature))) {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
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

fn set_builtin(py: Python<'_>, label: &str, obj: &Py<PyAny>) -> PyResult<()> {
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
    /// Always False: periodic cells are not available in sudodem yet (setting True says so).
    #[getter]
    fn periodic(&self) -> bool {
        false
    }
    #[setter]
    fn set_periodic(&self, py: Python<'_>, on: &Bound<'_, PyAny>) -> PyResult<()> {
        let on = super::values::arg_bool(on, "O.periodic")?;
        if on {
            return Err(not_available(py, "O.periodic = True", "periodic cells"));
        }
        Ok(())
    }
    /// The periodic cell: not available in sudodem yet (raises `NotImplementedError` saying so).
    #[getter]
    fn cell(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Err(not_available(py, "O.cell", "periodic cells"))
    }
    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.h.dim
    }
    /// The engine list.
    #[getter]
    fn engines(&self, py: Python<'_>) -> Vec<Py<PyAny>> {
        self.h.py_engines.lock().unwrap().iter().map(|e| e.clone_ref(py)).collect()
    }
    #[setter]
    fn set_engines(&self, py: Python<'_>, list: &Bound<'_, PyAny>) -> PyResult<()> {
        self.ensure_stopped("cannot assign O.engines")?;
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
    /// Bodies.
    #[getter]
    fn bodies(&self) -> BodyContainer {
        BodyContainer { h: self.h.clone() }
    }
    /// Interactions.
    #[getter]
    fn interactions(&self) -> InteractionContainer {
        InteractionContainer { h: self.h.clone() }
    }
    /// Materials.
    #[getter]
    fn materials(&self) -> MaterialContainer {
        MaterialContainer { h: self.h.clone() }
    }
    /// Forces and torques on bodies.
    #[getter]
    fn forces(&self) -> ForceContainer {
        ForceContainer { h: self.h.clone() }
    }
    /// Run `nSteps` steps (-1: until `O.pause()` or `stopAtIter`). `wait=True` returns when
    /// done; otherwise the run goes on in the background (`O.wait()`, `O.pause()`). With
    /// `wait=True` on a terminal a progress bar (steps/s, ETA) is drawn on stderr for runs longer
    /// than a second; `quiet=True` (or stderr not a terminal) turns it off.
    #[pyo3(signature = (nSteps = None, wait = None, quiet = None))]
    #[allow(non_snake_case)]
    fn run(
        &self,
        py: Python<'_>,
        nSteps: Option<&Bound<'_, PyAny>>,
        wait: Option<&Bound<'_, PyAny>>,
        quiet: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        use super::values::{arg_bool, arg_int};
        let nSteps = nSteps.map(|v| arg_int(v, "nSteps", i64::MIN, i64::MAX)).transpose()?.unwrap_or(-1);
        let wait = wait.map(|v| arg_bool(v, "wait")).transpose()?.unwrap_or(false);
        let quiet = quiet.map(|v| arg_bool(v, "quiet")).transpose()?.unwrap_or(false);
        self.run_impl(py, nSteps, wait, quiet)
    }
    /// Run one step.
    fn step(&self, py: Python<'_>) -> PyResult<()> {
        self.run_impl(py, 1, true, true)
    }
    /// Wait for a background run to finish (re-raises its error, if any).
    fn wait(&self, py: Python<'_>) -> PyResult<()> {
        self.wait_impl(py)
    }
    /// Stop a background run at the end of the current step.
    fn pause(&self, py: Python<'_>) -> PyResult<()> {
        self.h.stop.store(true, Ordering::SeqCst);
        if IN_DRIVE.with(|f| f.get()) {
            // Called by a PyRunner: the loop stops at the end of this step.
            return Ok(());
        }
        let r = self.wait_impl(py);
        self.h.stop.store(false, Ordering::SeqCst);
        r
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
        if IN_DRIVE.with(|f| f.get()) {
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

/// Resolve a body's material object to a material id of the scene (appending it if needed).
fn material_id(py: Python<'_>, h: &Arc<SceneHandle>, m: Option<&Py<PyAny>>) -> PyResult<usize> {
    let Some(m) = m else {
        let n = { crate::with_scene!(&mut *h.lock(py), s, D => s.materials.len()) };
        if n > 0 {
            return Ok(n - 1);
        }
        let id = add_material(
            py,
            h,
            Material::Frict(FrictMat {
                young: 1e7,
                poisson: 0.3,
                friction_angle: 0.5,
                density: 1000.0,
                ..Default::default()
            }),
            String::new(),
            None,
        )?;
        return Ok(id);
    };
    let pm = m.bind(py).cast::<PyMaterial>().map_err(|_| PyTypeError::new_err("material must be a Material"))?;
    let att = match &*pm.borrow().inner.lock().unwrap() {
        MatInner::Attached(hh, id) if Arc::ptr_eq(hh, h) => Some(*id),
        _ => None,
    };
    if let Some(id) = att {
        return Ok(id);
    }
    MaterialContainer { h: h.clone() }.append_obj(py, pm)
}

fn add_material(
    py: Python<'_>,
    h: &Arc<SceneHandle>,
    m: Material,
    label: String,
    obj: Option<Py<PyAny>>,
) -> PyResult<usize> {
    check_label(py, &label)?;
    let id = {
        let mut g = h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.add_material_labeled(m.clone(), label.clone()).map_err(sim_err)?)
    };
    let obj = match obj {
        Some(o) => o,
        None => PyMaterial::wrap(py, &m, MatInner::Attached(h.clone(), id))?,
    };
    set_builtin(py, &label, &obj)?;
    h.py_materials.lock().unwrap().push(obj);
    Ok(id)
}

/// `O.bodies`.
#[pyclass(name = "BodyContainer", module = "sudodem._core")]
pub struct BodyContainer {
    h: Arc<SceneHandle>,
}

impl BodyContainer {
    fn append_one(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        let pb = obj
            .cast::<PyBody>()
            .map_err(|_| PyTypeError::new_err(format!("O.bodies.append: expected a Body, got {}", type_name(obj))))?;
        let pb = pb.borrow();
        let mut inner = pb.inner.lock().unwrap();
        let mat_obj = match &*inner {
            BodyInner::Attached(_, id, _) => {
                return Err(PyValueError::new_err(format!("this body is already in the scene as #{id}")))
            }
            BodyInner::Own3(_, m) | BodyInner::Own2(_, m) => m.as_ref().map(|m| m.clone_ref(py)),
        };
        let dim_ok = matches!((&*inner, self.h.dim), (BodyInner::Own3(..), 3) | (BodyInner::Own2(..), 2));
        if !dim_ok {
            return Err(PyTypeError::new_err(format!(
                "O.bodies.append: a body of the other dimension cannot go into this {}D scene",
                self.h.dim
            )));
        }
        let mid = material_id(py, &self.h, mat_obj.as_ref())?;
        let id = {
            let mut g = self.h.lock(py);
            match (&mut *g, &mut *inner) {
                (AnyScene::D3(s), BodyInner::Own3(b, _)) => {
                    let mut b = b.clone();
                    b.material = mid;
                    s.add_body(b).map_err(sim_err)?
                }
                (AnyScene::D2(s), BodyInner::Own2(b, _)) => {
                    let mut b = b.clone();
                    b.material = mid;
                    s.add_body(b).map_err(sim_err)?
                }
                _ => unreachable!(),
            }
        };
        *inner = BodyInner::Attached(self.h.clone(), id, self.h.generation.load(Ordering::SeqCst));
        Ok(id)
    }

    fn bulk<F>(&self, py: Python<'_>, f: F) -> Py<PyArray2<f64>>
    where
        F: Fn(&mut AnyScene) -> (usize, usize, Vec<f64>),
    {
        let (n, d, data) = f(&mut self.h.lock(py));
        Array2::from_shape_vec((n, d), data).unwrap().into_pyarray(py).unbind()
    }
}

#[pymethods]
impl BodyContainer {
    /// Append a body or a list of bodies; returns the id or the list of ids.
    fn append(&self, py: Python<'_>, b: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        if b.cast::<PyBody>().is_ok() {
            return Ok(self.append_one(py, b)?.into_pyobject(py)?.into_any().unbind());
        }
        let items: Vec<Bound<'_, PyAny>> = b
            .try_iter()
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "O.bodies.append: expected a Body or a list of bodies, got {}",
                    type_name(b)
                ))
            })?
            .collect::<PyResult<_>>()?;
        for (k, it) in items.iter().enumerate() {
            let ok = it
                .cast::<PyBody>()
                .map(|b| !matches!(&*b.borrow().inner.lock().unwrap(), BodyInner::Attached(..)))
                .unwrap_or(false);
            if !ok {
                return Err(PyTypeError::new_err(format!(
                    "O.bodies.append: item {k} is not a Body that is free to append (got {})",
                    type_name(it)
                )));
            }
        }
        for (k, it) in items.iter().enumerate() {
            if items[..k].iter().any(|o| o.is(it)) {
                return Err(PyValueError::new_err(format!(
                    "O.bodies.append: item {k} is the same Body object as an earlier item (a body can be appended once)"
                )));
            }
        }
        // All or nothing: a failure in the middle removes the bodies appended before it.
        let n0 = self.__len__(py);
        let mut ids = Vec::with_capacity(items.len());
        let mut saved = Vec::with_capacity(items.len());
        for it in &items {
            let pb = it.cast::<PyBody>()?.borrow();
            let before = match &*pb.inner.lock().unwrap() {
                BodyInner::Own3(b, m) => BodyInner::Own3(b.clone(), m.as_ref().map(|m| m.clone_ref(py))),
                BodyInner::Own2(b, m) => BodyInner::Own2(b.clone(), m.as_ref().map(|m| m.clone_ref(py))),
                BodyInner::Attached(..) => unreachable!("checked above"),
            };
            drop(pb);
            match self.append_one(py, it) {
                Ok(id) => {
                    ids.push(id);
                    saved.push(before);
                }
                Err(e) => {
                    {
                        let mut g = self.h.lock(py);
                        crate::with_scene!(&mut *g, s, D => {
                            s.bodies.truncate(n0);
                            s.forces.resize(n0);
                            s.bodies_changed();
                        });
                    }
                    for (o, b) in items.iter().zip(saved) {
                        *o.cast::<PyBody>()?.borrow().inner.lock().unwrap() = b;
                    }
                    return Err(e);
                }
            }
        }
        Ok(PyList::new(py, ids)?.into_any().unbind())
    }
    fn __len__(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies.len())
    }
    fn __getitem__(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<PyBody> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)? as isize;
        let n = self.__len__(py) as isize;
        let k = if id < 0 { id + n } else { id };
        if !(0..n).contains(&k) {
            return Err(PyIndexError::new_err(format!("body id {id} out of range (O has {n} bodies)")));
        }
        let erased = crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies[k as usize].erased);
        if erased {
            return Err(PyIndexError::new_err(format!("body #{k} was erased")));
        }
        Ok(PyBody::attached(self.h.clone(), k as usize))
    }
    /// Erase body `id` (its id is not reused; its interactions go away).
    fn erase(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        if id < 0 {
            return Err(PyValueError::new_err(format!("id = {id} is out of range: must be a body id >= 0")));
        }
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.erase_body(id as usize)).map_err(sim_err)
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let alive: Vec<usize> = crate::with_scene!(&mut *self.h.lock(py), s, D => s.bodies.iter().filter(|b| !b.erased).map(|b| b.id).collect());
        let l: Vec<PyBody> = alive.into_iter().map(|k| PyBody::attached(self.h.clone(), k)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
    /// Positions of all bodies as an (N, dim) array.
    fn positions(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| crate::with_scene!(g, s, D => (s.bodies.len(), D::N, s.bodies.iter().flat_map(|b| b.state.pos.to_vec()).collect())))
    }
    /// Velocities of all bodies as an (N, dim) array.
    fn velocities(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| crate::with_scene!(g, s, D => (s.bodies.len(), D::N, s.bodies.iter().flat_map(|b| b.state.vel.to_vec()).collect())))
    }
    /// Angular velocities as an (N, 3) array ((N, 1) in 2D).
    #[pyo3(name = "angularVelocities")]
    fn angular_velocities(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(py, |g| crate::with_scene!(g, s, D => (s.bodies.len(), <<D as Dim>::A as Linear>::LEN, s.bodies.iter().flat_map(|b| b.state.ang_vel.to_vec()).collect())))
    }
    /// Masses as an (N, 1) array.
    fn masses(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.bulk(
            py,
            |g| crate::with_scene!(g, s, D => (s.bodies.len(), 1, s.bodies.iter().map(|b| b.state.mass).collect())),
        )
    }
    /// Set all positions from an (N, dim) array.
    #[pyo3(name = "setPositions")]
    fn set_positions(&self, py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_bulk(py, as_f64_2d(py, a, "positions")?.extract()?, "positions", true)
    }
    /// Set all velocities from an (N, dim) array.
    #[pyo3(name = "setVelocities")]
    fn set_velocities(&self, py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_bulk(py, as_f64_2d(py, a, "velocities")?.extract()?, "velocities", false)
    }
}

/// Any array-like as a 2-D float64 numpy array.
fn as_f64_2d<'py>(py: Python<'py>, a: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (a, "float64"))
        .map_err(|_| PyTypeError::new_err(format!("{what}: expected an (N, dim) array of numbers")))?;
    if arr.getattr("ndim")?.extract::<usize>()? != 2 {
        return Err(PyValueError::new_err(format!("{what}: expected a 2-D (N, dim) array")));
    }
    Ok(arr)
}

impl BodyContainer {
    fn set_bulk(&self, py: Python<'_>, a: PyReadonlyArray2<'_, f64>, what: &str, pos: bool) -> PyResult<()> {
        let a = a.as_array();
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            if a.shape() != [s.bodies.len(), D::N] {
                return Err(PyValueError::new_err(format!("{what}: expected shape ({}, {}), got {:?}", s.bodies.len(), D::N, a.shape())));
            }
            if a.iter().any(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!("{what}: values must be finite")));
            }
            for (b, row) in s.bodies.iter_mut().zip(a.rows()) {
                let v = <D as Dim>::V::from_slice(row.as_slice().unwrap_or(&row.to_vec()));
                if pos { b.state.pos = v } else { b.state.vel = v }
            }
            Ok(())
        })
    }
}

/// `O.materials`.
#[pyclass(name = "MaterialContainer", module = "sudodem._core")]
pub struct MaterialContainer {
    h: Arc<SceneHandle>,
}

impl MaterialContainer {
    fn append_obj(&self, py: Python<'_>, pm: &Bound<'_, PyMaterial>) -> PyResult<usize> {
        let b = pm.borrow();
        let (m, label) = match &*b.inner.lock().unwrap() {
            MatInner::Detached(m, l) => (m.clone(), l.clone()),
            MatInner::Attached(_, id) => {
                return Err(PyValueError::new_err(format!("this material is already in O.materials as #{id}")))
            }
        };
        let id = add_material(py, &self.h, m, label, Some(pm.clone().into_any().unbind()))?;
        *b.inner.lock().unwrap() = MatInner::Attached(self.h.clone(), id);
        Ok(id)
    }
}

#[pymethods]
impl MaterialContainer {
    /// Append a material; returns its id.
    fn append(&self, py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<usize> {
        let pm = m.cast::<PyMaterial>().map_err(|_| {
            PyTypeError::new_err(format!("O.materials.append: expected a Material, got {}", type_name(m)))
        })?;
        self.append_obj(py, pm)
    }
    fn __len__(&self) -> usize {
        self.h.py_materials.lock().unwrap().len()
    }
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let mats = self.h.py_materials.lock().unwrap();
        if let Ok(label) = key.extract::<String>() {
            drop(mats);
            let i = self.index(py, &label)?;
            return Ok(self.h.py_materials.lock().unwrap()[i].clone_ref(py));
        }
        let i: isize = key.extract()?;
        let n = mats.len() as isize;
        let k = if i < 0 { i + n } else { i };
        if !(0..n).contains(&k) {
            return Err(PyIndexError::new_err(format!("material id {i} out of range (O has {n} materials)")));
        }
        Ok(mats[k as usize].clone_ref(py))
    }
    /// Id of the material with this label.
    fn index(&self, py: Python<'_>, label: &str) -> PyResult<usize> {
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => s.material_labels.iter().position(|l| l == label))
            .ok_or_else(|| PyKeyError::new_err(format!("no material labelled '{label}'")))
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let l: Vec<Py<PyAny>> = self.h.py_materials.lock().unwrap().iter().map(|m| m.clone_ref(py)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
}

/// `O.forces`.
#[pyclass(name = "ForceContainer", module = "sudodem._core")]
pub struct ForceContainer {
    h: Arc<SceneHandle>,
}

fn check_id(id: i64, n: usize) -> PyResult<usize> {
    if id < 0 || id as usize >= n {
        return Err(PyIndexError::new_err(format!("body id {id} out of range (O has {n} bodies)")));
    }
    Ok(id as usize)
}

#[pymethods]
impl ForceContainer {
    /// Force on body `id` (of the last step).
    fn f(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::v_to_py(py, &s.forces.fb[k].0)
        })
    }
    /// Torque on body `id` (of the last step).
    fn t(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::a_to_py(py, &s.forces.fb[k].1)
        })
    }
    /// Add a force to body `id` for this step (or every step if `permanent`).
    #[pyo3(name = "addF", signature = (id, f, permanent = false))]
    fn add_f(&self, py: Python<'_>, id: &Bound<'_, PyAny>, f: &Bound<'_, PyAny>, permanent: bool) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            let v = <D as DimPy>::v_from_py(f, "force")?;
            s.forces.resize(s.bodies.len());
            s.forces.add_force(k, v, permanent);
            Ok(())
        })
    }
    /// Add a torque to body `id` for this step (or every step if `permanent`).
    #[pyo3(name = "addT", signature = (id, t, permanent = false))]
    fn add_t(&self, py: Python<'_>, id: &Bound<'_, PyAny>, t: &Bound<'_, PyAny>, permanent: bool) -> PyResult<()> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            let v = <D as DimPy>::a_from_py(t, "torque")?;
            s.forces.resize(s.bodies.len());
            s.forces.add_torque(k, v, permanent);
            Ok(())
        })
    }
    /// Permanent force of body `id`.
    #[pyo3(name = "permF")]
    fn perm_f(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::v_to_py(py, &s.forces.perm[k].0)
        })
    }
    /// Permanent torque of body `id`.
    #[pyo3(name = "permT")]
    fn perm_t(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let id = super::values::arg_int(id, "id", i64::MIN, i64::MAX)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let k = check_id(id, s.bodies.len())?;
            s.forces.resize(s.bodies.len());
            <D as DimPy>::a_to_py(py, &s.forces.perm[k].1)
        })
    }
    /// Forces on all bodies as an (N, dim) array.
    #[pyo3(name = "forceArray")]
    fn force_array(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        let (n, d, data) = crate::with_scene!(&mut *self.h.lock(py), s, D => {
            s.forces.resize(s.bodies.len());
            (s.bodies.len(), D::N, s.forces.fb.iter().flat_map(|x| x.0.to_vec()).collect::<Vec<f64>>())
        });
        Array2::from_shape_vec((n, d), data).unwrap().into_pyarray(py).unbind()
    }
}

/// `O.interactions`.
#[pyclass(name = "InteractionContainer", module = "sudodem._core")]
pub struct InteractionContainer {
    h: Arc<SceneHandle>,
}

/// One interaction (a view on the pair `(id1, id2)`).
#[pyclass(name = "Interaction", module = "sudodem._core")]
pub struct PyInteraction {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}

impl PyInteraction {
    /// A view on the interaction of bodies `a` and `b` of the scene `h`.
    pub(crate) fn new(h: Arc<SceneHandle>, a: u32, b: u32) -> Self {
        let gen = h.generation.load(Ordering::SeqCst);
        PyInteraction { h, a, b, gen }
    }
}

fn real_pairs(g: &mut AnyScene, filter: Option<u32>) -> Vec<(u32, u32)> {
    crate::with_scene!(g, s, D => s.interactions.list.iter()
        .filter(|i| i.is_real() && filter.is_none_or(|id| i.id1 == id || i.id2 == id))
        .map(|i| (i.id1, i.id2)).collect())
}

#[pymethods]
impl InteractionContainer {
    fn __len__(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.len())
    }
    /// Number of real (touching) interactions.
    #[pyo3(name = "countReal")]
    fn count_real(&self, py: Python<'_>) -> usize {
        crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.count_real())
    }
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyTuple>) -> PyResult<PyInteraction> {
        let (a, b): (u32, u32) = key.extract()?;
        let found = crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.get(a, b).map(|i| (i.id1, i.id2)));
        let (a, b) = found.ok_or_else(|| PyIndexError::new_err(format!("no interaction between #{a} and #{b}")))?;
        Ok(PyInteraction::new(self.h.clone(), a, b))
    }
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pairs = real_pairs(&mut self.h.lock(py), None);
        let l: Vec<PyInteraction> = pairs.into_iter().map(|(a, b)| PyInteraction::new(self.h.clone(), a, b)).collect();
        Ok(PyList::new(py, l)?.into_any().try_iter()?.into_any().unbind())
    }
    /// Real interactions of body `id`.
    #[pyo3(name = "withBody")]
    fn with_body(&self, py: Python<'_>, id: &Bound<'_, PyAny>) -> PyResult<Vec<PyInteraction>> {
        let id = super::values::arg_int(id, "id", 0, u32::MAX as i64)? as u32;
        Ok(real_pairs(&mut self.h.lock(py), Some(id))
            .into_iter()
            .map(|(a, b)| PyInteraction::new(self.h.clone(), a, b))
            .collect())
    }
    /// Remove the interaction of a pair.
    fn erase(&self, py: Python<'_>, id1: &Bound<'_, PyAny>, id2: &Bound<'_, PyAny>) -> PyResult<bool> {
        let id1 = super::values::arg_int(id1, "id1", 0, u32::MAX as i64)? as u32;
        let id2 = super::values::arg_int(id2, "id2", 0, u32::MAX as i64)? as u32;
        Ok(crate::with_scene!(&mut *self.h.lock(py), s, D => s.interactions.erase(id1, id2)))
    }
    /// Remove all interactions (the collider re-creates the potential ones).
    fn clear(&self, py: Python<'_>) {
        crate::with_scene!(&mut *self.h.lock(py), s, D => {
            s.interactions.clear();
            s.bodies_changed();
        })
    }
}

/// A view on an interaction made before `O.reset()`/`O.load` must not read the new scene's.
fn check_inter_generation(h: &SceneHandle, gen: u64, a: u32, b: u32) -> PyResult<()> {
    if h.generation.load(Ordering::SeqCst) != gen {
        return Err(PyRuntimeError::new_err(format!(
            "this object refers to the interaction #{a}–#{b} of a scene that has since been reset or replaced by O.load"
        )));
    }
    Ok(())
}

macro_rules! inter_get {
    ($slf:expr, $py:expr, $i:ident, $D:ident => $body:expr) => {{
        check_inter_generation(&$slf.h, $slf.gen, $slf.a, $slf.b)?;
        let mut g = $slf.h.lock($py);
        crate::with_scene!(&mut *g, s, $D => {
            let $i = s.interactions.get($slf.a, $slf.b).ok_or_else(|| PyValueError::new_err(format!("the interaction #{}–#{} no longer exists", $slf.a, $slf.b)))?;
            $body
        })
    }};
}

#[pymethods]
impl PyInteraction {
    /// First body.
    #[getter]
    fn id1(&self) -> u32 {
        self.a
    }
    /// Second body.
    #[getter]
    fn id2(&self) -> u32 {
        self.b
    }
    /// Touching?
    #[getter]
    #[pyo3(name = "isReal")]
    fn is_real(&self, py: Python<'_>) -> PyResult<bool> {
        inter_get!(self, py, i, D => Ok(i.is_real()))
    }
    /// Iteration when the contact formed.
    #[getter]
    #[pyo3(name = "iterMadeReal")]
    fn iter_made_real(&self, py: Python<'_>) -> PyResult<i64> {
        inter_get!(self, py, i, D => Ok(i.contact.as_ref().map(|c| c.iter_made_real).unwrap_or(-1)))
    }
    /// Contact geometry (`ScGeom`), None if not touching.
    #[getter]
    fn geom(&self, py: Python<'_>) -> PyResult<Option<ScGeom>> {
        let real = self.is_real(py)?;
        Ok(real.then(|| ScGeom { h: self.h.clone(), a: self.a, b: self.b, gen: self.gen }))
    }
    /// Contact physics (`FrictPhys`), None if not touching.
    #[getter]
    fn phys(&self, py: Python<'_>) -> PyResult<Option<FrictPhys>> {
        let real = self.is_real(py)?;
        Ok(real.then(|| FrictPhys { h: self.h.clone(), a: self.a, b: self.b, gen: self.gen }))
    }
    fn __repr__(&self) -> String {
        format!("<Interaction #{}+#{}>", self.a, self.b)
    }
}

/// Contact geometry of a sphere-like contact (`ScGeom`).
#[pyclass(name = "ScGeom", module = "sudodem._core")]
pub struct ScGeom {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}
/// Contact physics (`FrictPhys` / `RolFrictPhys`).
#[pyclass(name = "FrictPhys", module = "sudodem._core")]
pub struct FrictPhys {
    h: Arc<SceneHandle>,
    a: u32,
    b: u32,
    gen: u64,
}

const GEOM_ATTRS: &[&str] = &[
    "penetrationDepth",
    "PenetrationDepth",
    "normal",
    "contactPoint",
    "point1",
    "point2",
    "shearInc",
    "contactAngle",
    "refR1",
    "refR2",
];
const PHYS_ATTRS: &[&str] = &[
    "kn",
    "ks",
    "tangensOfFrictionAngle",
    "betan",
    "betas",
    "normalForce",
    "shearForce",
    "normalViscous",
    "shearViscous",
    "moment_bending",
    "moment_twist",
    "kr",
    "ktw",
];

fn geom_get<D: DimPy>(py: Python<'_>, c: &crate::interaction::Contact<D>, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let g = &c.geom;
    let f = |x: f64| -> PyResult<Py<PyAny>> { Ok(x.into_pyobject(py)?.into_any().unbind()) };
    Ok(Some(match name {
        "penetrationDepth" | "PenetrationDepth" => f(g.depth)?,
        "normal" => D::v_to_py(py, &g.normal)?,
        "contactPoint" => D::v_to_py(py, &g.contact_point)?,
        "point1" => D::v_to_py(py, &g.point1())?,
        "point2" => D::v_to_py(py, &g.point2())?,
        "shearInc" => D::v_to_py(py, &g.shear_inc)?,
        "contactAngle" => {
            let n = &g.normal;
            let (nx, ny, nz) = (n.get(0), n.get(1), if D::N == 3 { n.get(2) } else { 0.0 });
            let a = super::superquadrics::contact_angle(nx, ny, nz);
            Py::new(py, super::values::Vector2::from_arr(a))?.into_any()
        }
        "refR1" => f(c.phys.radii[0])?,
        "refR2" => f(c.phys.radii[1])?,
        _ => return Ok(None),
    }))
}

fn phys_get<D: DimPy>(py: Python<'_>, c: &crate::interaction::Contact<D>, name: &str) -> PyResult<Option<Py<PyAny>>> {
    let p = &c.phys;
    let f = |x: f64| -> PyResult<Py<PyAny>> { Ok(x.into_pyobject(py)?.into_any().unbind()) };
    Ok(Some(match name {
        "kn" => f(p.kn)?,
        "ks" => f(p.ks)?,
        "tangensOfFrictionAngle" => f(p.tan_phi)?,
        "betan" => f(p.betan)?,
        "betas" => f(p.betas)?,
        "normalForce" => D::v_to_py(py, &(c.geom.normal * (p.kn * c.geom.depth)))?,
        "shearForce" => D::v_to_py(py, &p.shear_force)?,
        "normalViscous" => D::v_to_py(py, &(c.geom.normal * p.normal_viscous))?,
        "refR1" => f(p.radii[0])?,
        "refR2" => f(p.radii[1])?,
        "shearViscous" => D::v_to_py(py, &p.shear_viscous)?,
        "moment_bending" => D::a_to_py(
            py,
            &p.rolling.as_ref().map(|r| r.moment_bending).unwrap_or(<D::A as crate::math::Linear>::zero()),
        )?,
        "moment_twist" => D::a_to_py(
            py,
            &p.rolling.as_ref().map(|r| r.moment_twist).unwrap_or(<D::A as crate::math::Linear>::zero()),
        )?,
        "kr" => f(p.rolling.as_ref().map(|r| r.params.kr).unwrap_or(0.0))?,
        "ktw" => f(p.rolling.as_ref().map(|r| r.params.ktw).unwrap_or(0.0))?,
        _ => return Ok(None),
    }))
}

#[pymethods]
impl ScGeom {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        inter_get!(self, py, i, D => {
            let c = i.contact.as_deref().ok_or_else(|| PyValueError::new_err("the contact is no longer real"))?;
            geom_get::<D>(py, c, name)
        })?
        .ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "ScGeom has no attribute '{name}' (has: {})",
                GEOM_ATTRS.join(", ")
            ))
        })
    }
    fn __dir__(&self) -> Vec<&'static str> {
        GEOM_ATTRS.to_vec()
    }
}

#[pymethods]
impl FrictPhys {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        inter_get!(self, py, i, D => {
            let c = i.contact.as_deref().ok_or_else(|| PyValueError::new_err("the contact is no longer real"))?;
            phys_get::<D>(py, c, name)
        })?
        .ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "FrictPhys has no attribute '{name}' (has: {})",
                PHYS_ATTRS.join(", ")
            ))
        })
    }
    fn __dir__(&self) -> Vec<&'static str> {
        PHYS_ATTRS.to_vec()
    }
    /// Only `tangensOfFrictionAngle` can be changed (SudoDEM scripts raise friction of existing contacts).
    fn __setattr__(&self, py: Python<'_>, name: &str, v: f64) -> PyResult<()> {
        if name != "tangensOfFrictionAngle" {
            return Err(pyo3::exceptions::PyAttributeError::new_err(format!("FrictPhys.{name} is read-only")));
        }
        let v = finite(v, "tangensOfFrictionAngle")?;
        if v < 0.0 {
            return Err(PyValueError::new_err(format!("tangensOfFrictionAngle = {v} is out of range: must be >= 0")));
        }
        check_inter_generation(&self.h, self.gen, self.a, self.b)?;
        let mut g = self.h.lock(py);
        crate::with_scene!(&mut *g, s, D => {
            let i = s.interactions.get_mut(self.a, self.b).ok_or_else(|| PyValueError::new_err("the interaction no longer exists"))?;
            if let Some(c) = i.contact.as_mut() { c.phys.tan_phi = v; }
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- body constructors

/// Density of a Python material object (TypeError for anything else).
pub(crate) fn mat_density(py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<f64> {
    let pm = m
        .cast::<PyMaterial>()
        .map_err(|_| PyTypeError::new_err(format!("material must be a Material, got {}", type_name(m))))?;
    pm.borrow().with(py, |m, _| Ok(m.density()))
}

/// A sphere body (not yet in the scene): `_sphere(center, radius, material, ...)`.
#[pyfunction]
#[pyo3(signature = (center, radius, material, dynamic = None, fixed = false, mask = 1, color = None))]
pub fn _sphere(
    py: Python<'_>,
    center: &Bound<'_, PyAny>,
    radius: f64,
    material: &Bound<'_, PyAny>,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let c = extract_arr::<3>(center, "center")?;
    let rho = mat_density(py, material)?;
    let shape = crate::shape::Sphere::new(radius).map_err(sim_err)?;
    let m = rho * shape.volume();
    let st = crate::body::State::<D3> {
        pos: c.into(),
        mass: m,
        inertia: nalgebra::Vector3::repeat(shape.sphere_inertia(m)),
        ..Default::default()
    };
    let mut b = crate::body::Body::new(crate::shape::Shape3::Sphere(shape), 0, st);
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own3(b, Some(material.clone().unbind()))) })
}

/// A disk body, 2D (not yet in the scene).
#[pyfunction]
#[pyo3(signature = (center, radius, material, z_dim = 1.0, dynamic = None, fixed = false, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _disk(
    py: Python<'_>,
    center: &Bound<'_, PyAny>,
    radius: f64,
    material: &Bound<'_, PyAny>,
    z_dim: f64,
    dynamic: Option<bool>,
    fixed: bool,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    let c = extract_arr::<2>(center, "center")?;
    if !(z_dim.is_finite() && z_dim > 0.0) {
        return Err(PyValueError::new_err(format!("z_dim = {z_dim} is out of range: must be a finite number > 0")));
    }
    let rho = mat_density(py, material)?;
    let shape = crate::shape::Sphere::new(radius).map_err(sim_err)?;
    let m = rho * shape.area() * z_dim;
    let st = crate::body::State::<D2> { pos: c.into(), mass: m, inertia: shape.disk_inertia(m), ..Default::default() };
    let mut b = crate::body::Body::new(crate::shape::Shape2::Disk(shape), 0, st);
    finish_body(&mut b, dynamic, fixed, mask, color)?;
    Ok(PyBody { inner: std::sync::Mutex::new(BodyInner::Own2(b, Some(material.clone().unbind()))) })
}

/// A wall body (not yet in the scene); `dim` is 2 or 3.
#[pyfunction]
#[pyo3(signature = (position, axis, sense, material, dim = 3, mask = 1, color = None))]
#[allow(clippy::too_many_arguments)]
pub fn _wall(
    position: &Bound<'_, PyAny>,
    axis: i64,
    sense: i64,
    material: &Bound<'_, PyAny>,
    dim: usize,
    mask: i32,
    color: Option<(f64, f64, f64)>,
) -> PyResult<PyBody> {
    if !(0..dim as i64).contains(&axis) {
        return Err(PyValueError::new_err(format!("axis = {axis} is out of range: must be 0..{} ({dim}D)", dim - 1)));
    }
    if !(-1..=1).contains(&sense) {
        return Err(PyValueError::new_err(format!("sense = {sense} is out of range: must be -1, 0 or 1")));
    }
    let p: f64 = match position.extract::<f64>() {
        Ok(x) => x,
        Err(_) => {
            if dim == 3 {
                extract_arr::<3>(position, "position")?[axis as usize]
            } else {
                extract_arr::<2>(position, "position")?[axis as usize]
            }
        }
    };
    finite(p, "position")?;
    let inner = if dim == 3 {
        let mut b = crate::utils::wall3(p, axis as usize, sense as i32, 0).map_err(sim_err)?;
        finish_body(&mut b, Some(false), true, mask, color)?;
        BodyInner::Own3(b, Some(material.clone().unbind()))
    } else {
        let mut b = crate::utils::wall2(p, axis as usize, sense as i32, 0).map_err(sim_err)?;
        finish_body(&mut b, Some(false), true, mask, color)?;
        BodyInner::Own2(b, Some(material.clone().unbind()))
    };
    Ok(PyBody { inner: std::sync::Mutex::new(inner) })
}

fn gravity_of<D: Dim>(s: &Scene<D>) -> <D as Dim>::V {
    for e in &s.engines {
        if let crate::engine::Engine::Newton(n) = &e.engine {
            return <D as Dim>::V::from_slice(&n.gravity[..D::N]);
        }
    }
    <D as Dim>::V::zero()
}

/// Unbalanced force of the scene of dimension `dim` (see `Scene::unbalanced_force`).
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _unbalanced_force(py: Python<'_>, dim: usize) -> f64 {
    let h = global(dim);
    let mut g = h.lock(py);
    crate::with_scene!(&mut *g, s, D => { let gv = gravity_of(s); s.unbalanced_force(&gv) })
}

/// Kinetic energy of the scene of dimension `dim`.
#[pyfunction]
#[pyo3(signature = (dim = 3))]
pub fn _kinetic_energy(py: Python<'_>, dim: usize) -> f64 {
    let h = global(dim);
    let mut g = h.lock(py);
    crate::with_scene!(&mut *g, s, D => s.kinetic_energy())
}

/// Use `n` worker threads.
#[pyfunction]
#[pyo3(name = "setNumThreads")]
pub fn set_num_threads(n: i64) -> PyResult<()> {
    let max = crate::parallel::MAX_THREADS as i64;
    if !(1..=max).contains(&n) {
        return Err(PyValueError::new_err(format!("n = {n} is out of range: must be in [1, {max}] (worker threads)")));
    }
    crate::parallel::set_num_threads(n as usize).map_err(sim_err)
}

//! The run loop of `O.run` / `O.step` / `O.wait` / `O.pause`: in the calling thread with the GIL
//! released, or in a background thread.

use super::engines::{PyEngine, PyPyRunner};
use super::handle::{sim_err, SceneHandle};
use super::omega::Omega;
use crate::progress::{Progress, ProgressReport};
use crate::scene::Yield;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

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

/// Is this thread running the simulation loop (a PyRunner called from it)?
pub(crate) fn in_drive() -> bool {
    IN_DRIVE.with(|f| f.get())
}

/// Draw the progress bar of `O.run(n, wait=True)` on stderr (a terminal): steps done, steps/s,
/// ETA; the numbers and when to redraw come from the crate's [`Progress`].
fn draw_progress(r: &ProgressReport) {
    use std::io::Write;
    let w = 30usize;
    let filled = ((r.fraction * w as f64) as usize).min(w);
    let bar: String = "#".repeat(filled) + &".".repeat(w - filled);
    let mut e = std::io::stderr();
    let _ = write!(
        e,
        "\r[{bar}] {:5.1}% {}/{} steps, {:.0} steps/s, ETA {:.0} s ",
        100.0 * r.fraction,
        r.done,
        r.total,
        r.steps_per_second,
        r.eta
    );
    if r.finished {
        let _ = writeln!(e);
    }
    let _ = e.flush();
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
        // An engine list assigned from inside the loop replaces the engines between two steps.
        if h.pending_engines.lock().unwrap().is_some() {
            let between = { crate::with_scene!(&*h.lock_nogil(), s, D => !s.mid_step()) };
            if between {
                Python::attach(|py| -> PyResult<()> {
                    let Some(items) = h.pending_engines.lock().unwrap().take() else { return Ok(()) };
                    let list = pyo3::types::PyList::new(py, items.iter().map(|e| e.bind(py)))?;
                    super::omega::Omega { h: h.clone() }.assign_engines(py, list.as_any())?;
                    // The new engines run from their first at the next step.
                    for e in h.py_engines.lock().unwrap().iter() {
                        e.bind(py).cast::<super::engines::PyEngine>()?.borrow().sync_functors(py)?;
                    }
                    Ok(())
                })?;
            }
        }
        match r.map_err(sim_err)? {
            Yield::Done => {
                if let Some(r) = bar.as_mut().and_then(|b| b.update(iter, true)) {
                    draw_progress(&r);
                }
                // A checkpoint an engine asked for (CompressionEngine's final_con.xml.bz2),
                // written like O.save (with the Python side's state).
                let req = { crate::with_scene!(&mut *h.lock_nogil(), s, D => s.take_checkpoint_request()) };
                if let Some(path) = req {
                    Python::attach(|py| -> PyResult<()> {
                        let bytes = super::omega::Omega { h: h.clone() }.checkpoint_bytes(py)?;
                        super::omega::write_atomically(&path, &bytes)
                    })?;
                }
                return Ok(());
            }
            Yield::Slice => {
                if let Some(r) = bar.as_mut().and_then(|b| b.update(iter, false)) {
                    draw_progress(&r);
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
                    } else {
                        super::peri_triax::run_hook(e.bind(py))?;
                    }
                }
                Ok(())
            })?,
        }
    }
}

/// A warning through `logging.getLogger("sudodem")`.
fn warn(py: Python<'_>, msg: &str) -> PyResult<()> {
    py.import("logging")?.call_method1("getLogger", ("sudodem",))?.call_method1("warning", (msg,))?;
    Ok(())
}

impl Omega {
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
        let (target, dt_warning) = {
            let mut g = self.h.lock(py);
            crate::with_scene!(&mut *g, s, D => {
                s.reset_contact_stats();
                ((nSteps >= 0).then(|| s.iter + nSteps as u64), s.time_step_warning())
            })
        };
        if let Some(w) = dt_warning {
            // The crate's message starts with "dt = ...": SudoDEM's name of it is O.dt.
            warn(py, &format!("O.{w}"))?;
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
            let escaped = { crate::with_scene!(&*self.h.lock(py), s, D => s.escaped_warning(escaped_before)) };
            if let Some(w) = escaped {
                warn(py, &w.to_string())?;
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
}

#[pymethods]
impl Omega {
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
    pub(crate) fn pause(&self, py: Python<'_>) -> PyResult<()> {
        self.h.stop.store(true, Ordering::SeqCst);
        if IN_DRIVE.with(|f| f.get()) {
            // Called by a PyRunner: the loop stops at the end of this step.
            return Ok(());
        }
        let r = self.wait_impl(py);
        self.h.stop.store(false, Ordering::SeqCst);
        r
    }
}

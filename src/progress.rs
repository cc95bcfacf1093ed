//! Progress of a run of a known number of steps: the fraction done, the speed in steps per
//! second, the estimated time left, and when a display of it should be redrawn (at most every
//! [`Progress::REDRAW_INTERVAL`] seconds, and only once the run has lasted
//! [`Progress::FIRST_REDRAW`] seconds, so that short runs stay quiet).
//!
//! [`crate::scene::Scene::run_with_progress`] runs steps and hands each report to a callback;
//! a driver that runs the scene itself (the Python bindings' `O.run`) calls
//! [`Progress::update`] after each slice of steps.

use std::time::Instant;

/// Where a run stands: what a progress bar shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgressReport {
    /// Steps done since the run started (at most `total`).
    pub done: u64,
    /// Steps of the run (at least 1).
    pub total: u64,
    /// `done / total`, in [0, 1].
    pub fraction: f64,
    /// Wall-clock seconds since the run started.
    pub elapsed: f64,
    /// Steps per second so far (`done / elapsed`).
    pub steps_per_second: f64,
    /// Estimated seconds left at the speed so far (`(total − done) / steps_per_second`;
    /// infinite while no step is done).
    pub eta: f64,
    /// The run has ended (the last report of a run).
    pub finished: bool,
}

impl ProgressReport {
    /// The numbers of a run from iteration `start_iter` to `target`, now at `iter`, after
    /// `elapsed` seconds.
    pub fn new(start_iter: u64, target: u64, iter: u64, elapsed: f64, finished: bool) -> Self {
        let total = target.saturating_sub(start_iter).max(1);
        let done = iter.saturating_sub(start_iter).min(total);
        let fraction = done as f64 / total as f64;
        let steps_per_second = done as f64 / elapsed.max(1e-9);
        let eta = if steps_per_second > 0.0 { (total - done) as f64 / steps_per_second } else { f64::INFINITY };
        ProgressReport { done, total, fraction, elapsed, steps_per_second, eta, finished }
    }
}

/// The progress of one run from `start_iter` to `target`, with its clock (started by
/// [`Progress::new`]) and the memory of when it was last shown.
#[derive(Clone, Debug)]
pub struct Progress {
    start_iter: u64,
    target: u64,
    t0: Instant,
    /// Elapsed seconds at the last report handed out (0 before the first).
    last: f64,
    shown: bool,
}

impl Progress {
    /// No report before the run has lasted this many seconds.
    pub const FIRST_REDRAW: f64 = 1.0;
    /// At most one report per this many seconds.
    pub const REDRAW_INTERVAL: f64 = 0.25;

    /// The progress of a run from iteration `start_iter` to `target`; its clock starts now.
    pub fn new(start_iter: u64, target: u64) -> Self {
        Progress { start_iter, target, t0: Instant::now(), last: 0.0, shown: false }
    }

    /// The report to show now that the scene is at iteration `iter` (`finished`: the run has
    /// ended), or `None` if nothing should be redrawn; see [`Progress::update_at`].
    pub fn update(&mut self, iter: u64, finished: bool) -> Option<ProgressReport> {
        let elapsed = self.t0.elapsed().as_secs_f64();
        self.update_at(iter, elapsed, finished)
    }

    /// As [`Progress::update`], `elapsed` seconds after the run started (a given clock).
    /// While the run goes on, a report comes once it has lasted [`Progress::FIRST_REDRAW`] and
    /// [`Progress::REDRAW_INTERVAL`] has passed since the last one. When it has ended, the
    /// final report comes only if an earlier one was handed out: a run too short to show a
    /// display leaves none behind.
    pub fn update_at(&mut self, iter: u64, elapsed: f64, finished: bool) -> Option<ProgressReport> {
        if finished {
            if !self.shown {
                return None;
            }
        } else if elapsed < Self::FIRST_REDRAW || elapsed - self.last < Self::REDRAW_INTERVAL {
            return None;
        }
        self.last = elapsed;
        self.shown = true;
        Some(ProgressReport::new(self.start_iter, self.target, iter, elapsed, finished))
    }

    /// Has a report been handed out?
    pub fn shown(&self) -> bool {
        self.shown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_numbers() {
        // 1000 steps from iteration 200, 250 done in 2 s: 125 steps/s, 750 left -> 6 s.
        let r = ProgressReport::new(200, 1200, 450, 2.0, false);
        assert_eq!((r.done, r.total), (250, 1000));
        assert_eq!(r.fraction, 0.25);
        assert_eq!(r.steps_per_second, 125.0);
        assert_eq!(r.eta, 6.0);
        assert!(!r.finished);
        // Past the target: capped; nothing done: infinite ETA; an empty run counts one step.
        let r = ProgressReport::new(0, 10, 15, 1.0, true);
        assert_eq!((r.done, r.fraction, r.eta), (10, 1.0, 0.0));
        let r = ProgressReport::new(5, 15, 5, 3.0, false);
        assert_eq!((r.done, r.steps_per_second), (0, 0.0));
        assert!(r.eta.is_infinite());
        assert_eq!(ProgressReport::new(7, 7, 7, 0.5, true).total, 1);
    }

    #[test]
    fn redraws_after_one_second_at_most_every_quarter_second() {
        let mut p = Progress::new(0, 100);
        assert_eq!(p.update_at(10, 0.5, false), None);
        assert_eq!(p.update_at(20, 0.99, false), None);
        let r = p.update_at(30, 1.0, false).expect("first report at 1 s");
        assert_eq!((r.done, r.elapsed), (30, 1.0));
        assert_eq!(p.update_at(31, 1.2, false), None);
        assert!(p.update_at(40, 1.25, false).is_some());
        assert_eq!(p.update_at(41, 1.3, false), None);
        assert!(p.update_at(50, 2.0, false).is_some());
        // The end is reported at once, whatever the interval.
        let r = p.update_at(100, 2.01, true).expect("final report");
        assert!(r.finished && r.fraction == 1.0);
    }

    #[test]
    fn short_runs_stay_quiet() {
        let mut p = Progress::new(0, 100);
        assert_eq!(p.update_at(50, 0.3, false), None);
        assert_eq!(p.update_at(100, 0.6, true), None);
        assert!(!p.shown());
    }
}

//! Scheduling of periodic engines (`PyRunner` and friends): by iterations, virtual (simulated)
//! time or real (wall-clock) time.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// When a periodic engine runs (SudoDEM's `PeriodicEngine` attributes). It runs when any of the
/// active periods (> 0) has elapsed since its last run; `nDo` limits the number of runs;
/// `initRun` runs it at the first opportunity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeriodicSchedule {
    /// Period in iterations (0: off).
    pub iter_period: u64,
    /// Period in simulated time (0: off).
    pub virt_period: Real,
    /// Period in wall-clock seconds (0: off).
    pub real_period: Real,
    /// Maximum number of runs (negative: unlimited).
    pub n_do: i64,
    /// Run at the first step too.
    pub init_run: bool,
    /// Iteration of the last run.
    pub iter_last: u64,
    /// Simulated time of the last run.
    pub virt_last: Real,
    /// Wall-clock time (seconds since the scene was created) of the last run.
    pub real_last: Real,
    /// Number of runs so far.
    pub n_done: u64,
}

/// No period set (it never runs until one is), no limit on the number of runs.
impl Default for PeriodicSchedule {
    fn default() -> Self {
        PeriodicSchedule {
            iter_period: 0,
            virt_period: 0.0,
            real_period: 0.0,
            n_do: -1,
            init_run: false,
            iter_last: 0,
            virt_last: 0.0,
            real_last: 0.0,
            n_done: 0,
        }
    }
}

impl PeriodicSchedule {
    /// A schedule with the given periods (0 = off) and no limit.
    pub fn new(iter_period: u64, virt_period: Real, real_period: Real) -> Self {
        PeriodicSchedule { iter_period, virt_period, real_period, ..Default::default() }
    }
    /// Decide whether it is due at (iter, time, real time) and, if so, record the run.
    pub fn due(&mut self, iter: u64, time: Real, real: Real) -> bool {
        if self.n_do >= 0 && self.n_done >= self.n_do as u64 {
            return false;
        }
        let first = self.n_done == 0 && self.init_run;
        let by_iter = self.iter_period > 0 && iter >= self.iter_last + self.iter_period;
        let by_virt = self.virt_period > 0.0 && time - self.virt_last >= self.virt_period;
        let by_real = self.real_period > 0.0 && real - self.real_last >= self.real_period;
        if first || by_iter || by_virt || by_real {
            self.iter_last = iter;
            self.virt_last = time;
            self.real_last = real;
            self.n_done += 1;
            true
        } else {
            false
        }
    }
}

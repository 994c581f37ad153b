//! The communication-time bookkeeping of an instance.
//!
//! Time is `time_base + n_steps · step_size`, never a running sum: a master that steps with a
//! constant `h` reaches `t0 + n·h` exactly as it computes it, however many steps it takes. A
//! change of step size starts a new base at the current time. The communication point a master
//! passes to `fmi2DoStep` is compared with this time within a relative tolerance.

#![forbid(unsafe_code)]

/// Time bookkeeping of an instance (`t = time_base + n_steps · step_size`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Clock {
    /// `startTime` of `fmi2SetupExperiment`.
    pub start_time: f64,
    /// Time at which the current step size started being used.
    pub time_base: f64,
    /// Current communication step size (0 before the first step).
    pub step_size: f64,
    /// Steps taken with `step_size` since `time_base`.
    pub n_steps: u64,
    /// Time reached by the last successful step.
    pub last_successful_time: f64,
    /// `stopTime`, if defined.
    pub stop_time: Option<f64>,
    /// The model asked to terminate (answer of `fmi2Terminated`).
    pub terminate: bool,
}

impl Clock {
    /// A clock at `start` (`fmi2SetupExperiment`), with an optional stop time.
    pub fn starting_at(start: f64, stop: Option<f64>) -> Clock {
        Clock {
            start_time: start,
            time_base: start,
            last_successful_time: start,
            stop_time: stop,
            ..Clock::default()
        }
    }

    /// Current time of the instance.
    pub fn time(&self) -> f64 {
        self.time_base + self.n_steps as f64 * self.step_size
    }

    /// How far a communication point may be from [`time`](Self::time) and still match it
    /// (relative 1e-9, at least 1e-9 absolute).
    pub fn tolerance(&self) -> f64 {
        1e-9 * self.time().abs().max(1.0)
    }

    /// The time a step of `h` from now ends at: the next multiple of the step size when `h`
    /// continues it, else now + `h`.
    pub fn step_end(&self, h: f64) -> f64 {
        if h == self.step_size {
            self.time_base + (self.n_steps + 1) as f64 * h
        } else {
            self.time() + h
        }
    }

    /// Records a successful step of `h` from the current time.
    pub fn advance(&mut self, h: f64) {
        if h == self.step_size {
            self.n_steps += 1;
        } else {
            self.time_base = self.time();
            self.step_size = h;
            self.n_steps = 1;
        }
        self.last_successful_time = self.time();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_steps_are_multiples_not_sums() {
        let mut c = Clock::starting_at(0.0, None);
        let mut summed = 0.0;
        for _ in 0..1000 {
            assert_eq!(c.step_end(0.1), c.time_base + (c.n_steps + 1) as f64 * 0.1);
            c.advance(0.1);
            summed += 0.1;
        }
        assert_eq!(c.time(), 1000.0 * 0.1);
        assert_ne!(summed, c.time(), "a running sum drifts; the clock does not");
        assert_eq!(c.last_successful_time, c.time());
    }

    #[test]
    fn a_new_step_size_starts_a_new_base() {
        let mut c = Clock::starting_at(2.0, Some(10.0));
        c.advance(0.5);
        c.advance(0.5);
        assert_eq!((c.time_base, c.n_steps, c.time()), (2.0, 2, 3.0));
        assert_eq!(c.step_end(0.25), 3.25);
        c.advance(0.25);
        assert_eq!((c.time_base, c.step_size, c.n_steps), (3.0, 0.25, 1));
        assert_eq!(c.time(), 3.25);
        assert_eq!(c.start_time, 2.0);
        assert_eq!(c.stop_time, Some(10.0));
    }

    #[test]
    fn tolerance_is_relative_above_one() {
        assert_eq!(Clock::starting_at(0.0, None).tolerance(), 1e-9);
        assert_eq!(Clock::starting_at(0.5, None).tolerance(), 1e-9);
        assert!((Clock::starting_at(-1e3, None).tolerance() - 1e-6).abs() < 1e-21);
    }
}

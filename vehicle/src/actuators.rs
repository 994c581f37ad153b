//! Actuators: dead time (ring buffer), first-order lag, rate and angle limits.
//!
//! Both actuators are advanced once per substep, outside the integrated state: the lag is updated
//! with its exact discretisation for a command held over the substep,
//! `y⁺ = u + (y − u)·exp(−h/τ)`, then the increment is clipped to the rate limit. The chassis
//! sees the substep's mean value `(y + y⁺)/2`.

/// Dead time on a fixed sample grid `t_k = k·ts` (ts = `dt_max`).
///
/// The buffer holds `ceil(delay/ts) + 2` samples, allocated once in [`DelayLine::new`]; pushing
/// and reading never allocate. The grid sample `k` holds the input that was applied at `t_k`;
/// the output at time `t` is the sample `floor((t − delay)/ts)`, so the effective delay is
/// between `delay` and `delay + ts`. With `delay = 0` the input passes straight through.
/// Before the first sample (t − delay < 0) the output is the initial value (0).
#[derive(Debug, Clone, PartialEq)]
pub struct DelayLine {
    delay: f64,
    ts: f64,
    buf: Vec<f64>,
    initial: f64,
    /// Next grid index to be written.
    next: i64,
}

/// Relative tolerance used when comparing times with grid points.
const GRID_TOL: f64 = 1e-6;

impl DelayLine {
    /// A delay of `delay` \[s\] sampled every `ts` \[s\]; all history is `initial`.
    pub fn new(delay: f64, ts: f64, initial: f64) -> DelayLine {
        let cap = (delay / ts - GRID_TOL).ceil().max(0.0) as usize + 2;
        DelayLine {
            delay,
            ts,
            buf: vec![initial; cap],
            initial,
            next: 0,
        }
    }

    /// Records the held input `u` for every grid point `k·ts ≤ t` not yet written (call at the
    /// start of a substep at time `t`).
    pub fn record_through(&mut self, t: f64, u: f64) {
        let last = (t / self.ts + GRID_TOL).floor() as i64;
        self.fill(last, u);
    }

    /// Records `u` for every grid point strictly before `t` (call at the end of a step).
    pub fn record_before(&mut self, t: f64, u: f64) {
        let last = (t / self.ts - GRID_TOL).ceil() as i64 - 1;
        self.fill(last, u);
    }

    fn fill(&mut self, last: i64, u: f64) {
        let cap = self.buf.len() as i64;
        let first = self.next.max(last - cap + 1);
        for k in first..=last {
            self.buf[k.rem_euclid(cap) as usize] = u;
        }
        if last + 1 > self.next {
            self.next = last + 1;
        }
    }

    /// The delayed input at time `t`; `u_now` is returned when the delay is zero.
    pub fn output(&self, t: f64, u_now: f64) -> f64 {
        if self.delay <= 0.0 {
            return u_now;
        }
        let j = ((t - self.delay) / self.ts + GRID_TOL).floor() as i64;
        if j < 0 {
            return self.initial;
        }
        if j >= self.next {
            return u_now;
        }
        // The capacity guarantees j >= next - cap when called at the current substep time.
        let cap = self.buf.len() as i64;
        self.buf[j.max(self.next - cap).rem_euclid(cap) as usize]
    }

    /// Copies `other` into `self` without allocating (same capacity).
    pub fn copy_from(&mut self, other: &DelayLine) {
        self.delay = other.delay;
        self.ts = other.ts;
        self.initial = other.initial;
        self.next = other.next;
        self.buf.clear();
        self.buf.extend_from_slice(&other.buf);
    }

    /// Number of f64 values written by [`DelayLine::save`].
    pub fn saved_len(&self) -> usize {
        self.buf.len() + 1
    }

    /// Appends the buffer and the write index.
    pub fn save(&self, out: &mut Vec<f64>) {
        out.push(self.next as f64);
        out.extend_from_slice(&self.buf);
    }

    /// Restores from `data` (length [`DelayLine::saved_len`]).
    pub fn restore(&mut self, data: &[f64]) {
        self.next = data[0] as i64;
        self.buf.copy_from_slice(&data[1..]);
    }
}

/// First-order lag with optional rate limit, discretised exactly per substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lag {
    /// Time constant τ \[s\]; 0 = no lag.
    pub tau: f64,
    /// Rate limit \[unit/s\]; `f64::INFINITY` = none.
    pub rate_max: f64,
    /// Current output y.
    pub y: f64,
}

impl Lag {
    /// Advances the lag by `h` with the command `u` held; returns the mean output over the step.
    pub fn advance(&mut self, u: f64, h: f64) -> f64 {
        self.advance_with_decay(u, h, self.decay(h))
    }

    /// The factor exp(−h/τ) of the exact discretisation for a substep `h` (0 without lag).
    pub fn decay(&self, h: f64) -> f64 {
        if self.tau > 0.0 {
            (-h / self.tau).exp()
        } else {
            0.0
        }
    }

    /// [`Lag::advance`] with `decay` = [`Lag::decay`]`(h)` evaluated by the caller, once for
    /// many substeps of the same size.
    pub fn advance_with_decay(&mut self, u: f64, h: f64, decay: f64) -> f64 {
        let target = if self.tau > 0.0 {
            u + (self.y - u) * decay
        } else {
            u
        };
        let dmax = self.rate_max * h;
        let y_new = self.y + (target - self.y).clamp(-dmax, dmax);
        // Without lag and within the rate limit the output jumps to the command at the start of
        // the substep, so its mean over the substep is the command itself; otherwise the output
        // moves continuously and the trapezoid of its end values is the mean.
        let mean = if self.tau == 0.0 && y_new == target {
            u
        } else {
            0.5 * (self.y + y_new)
        };
        self.y = y_new;
        mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_shifts_a_step_by_the_delay() {
        let ts = 1e-3;
        let mut d = DelayLine::new(0.05, ts, 0.0);
        let mut first_one = None;
        for i in 0..200 {
            let t = i as f64 * ts;
            let u = if t >= 0.02 - 1e-12 { 1.0 } else { 0.0 };
            d.record_through(t, u);
            if d.output(t, u) > 0.5 && first_one.is_none() {
                first_one = Some(t);
            }
        }
        let t1 = first_one.unwrap();
        assert!((t1 - 0.07).abs() < 1.5e-3, "{t1}");
    }

    #[test]
    fn lag_reaches_63_percent_at_tau() {
        let mut l = Lag {
            tau: 0.1,
            rate_max: f64::INFINITY,
            y: 0.0,
        };
        for _ in 0..100 {
            l.advance(1.0, 1e-3);
        }
        assert!((l.y - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    }

    #[test]
    fn rate_limit_bounds_the_slope() {
        let mut l = Lag {
            tau: 0.0,
            rate_max: 0.5,
            y: 0.0,
        };
        l.advance(1.0, 0.1);
        assert!((l.y - 0.05).abs() < 1e-15);
    }
}

//! Input-delay compensation: the steering commands of the last d seconds and the estimate δ̂ of
//! the road-wheel angle.
//!
//! The actuator the controller is told about is a dead time d, then a first-order lag τ with a
//! rate limit (the plant's `steer_delay`, `steer_tau`, `steer_rate_max`). A command decided now
//! reaches the lag at t + d; the lag's input over \[t, t + d) consists of commands already
//! applied, which [`CommandHistory`] keeps as piecewise-constant segments (one per sample, the
//! sample-and-hold of the FMU). The MPC predicts its state over the delay with them and optimises
//! from the predicted state.
//!
//! The road-wheel angle is not measured: δ̂ is the actuator model driven by the applied commands
//! (exact lag over each held segment, δ⁺ = u + (δ − u) e^{−Δt/τ}, then the change clipped to
//! rate_max·Δt). Before the first command the history is 0 and δ̂ = 0 (a plant that starts with
//! its wheels straight, as `VehiclePlant` does).
//!
//! Storage is allocated once: [`history_capacity`] segments, enough for any sample time
//! ≥ [`MIN_SAMPLE`]; with shorter samples the oldest segments are merged into their successor
//! (the window's oldest part then holds the later value), never allocating.

use std::collections::VecDeque;

/// Sample time down to which the history is exact \[s\].
pub const MIN_SAMPLE: f64 = 1e-3;

/// Pieces shorter than this are skipped \[s\].
const TIME_TOL: f64 = 1e-12;

/// Segments kept for a dead time `delay`: ⌈delay/[`MIN_SAMPLE`]⌉ + 2.
pub fn history_capacity(delay: f64) -> usize {
    (delay / MIN_SAMPLE).ceil() as usize + 2
}

/// The applied commands, oldest first, as (duration \[s\], command \[rad\]); the oldest segment
/// extends into the past without bound.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandHistory {
    delay: f64,
    segments: VecDeque<(f64, f64)>,
    capacity: usize,
}

impl CommandHistory {
    /// An empty history for dead time `delay` \[s\]: the command has always been 0.
    pub fn new(delay: f64) -> Self {
        let capacity = history_capacity(delay);
        let mut segments = VecDeque::with_capacity(capacity);
        segments.push_back((0.0, 0.0));
        CommandHistory {
            delay,
            segments,
            capacity,
        }
    }

    /// The dead time \[s\].
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Most segments kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The segments, oldest first.
    pub fn segments(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.segments.iter().copied()
    }

    /// Back to "always 0".
    pub fn clear(&mut self) {
        self.segments.clear();
        self.segments.push_back((0.0, 0.0));
    }

    /// Replace the segments (oldest first; at least one, at most [`CommandHistory::capacity`]).
    pub fn set(&mut self, segments: impl Iterator<Item = (f64, f64)>) {
        self.segments.clear();
        for s in segments.take(self.capacity) {
            self.segments.push_back(s);
        }
        if self.segments.is_empty() {
            self.segments.push_back((0.0, 0.0));
        }
    }

    /// Append the command `u` held for `duration` (the newest segment); merges the oldest
    /// segments if the storage is full.
    pub fn push(&mut self, duration: f64, u: f64) {
        if self.segments.len() == self.capacity {
            // Full (sample times below MIN_SAMPLE): the oldest segment is absorbed by the next.
            let (d0, _) = self.segments.pop_front().expect("non-empty");
            if let Some(next) = self.segments.front_mut() {
                next.0 += d0;
            }
        }
        self.segments.push_back((duration, u));
    }

    /// Drop the oldest segments that lie wholly before the last `delay` seconds.
    pub fn trim(&mut self) {
        while self.segments.len() > 1 {
            let total: f64 = self.segments.iter().skip(1).map(|s| s.0).sum();
            if total >= self.delay - TIME_TOL {
                self.segments.pop_front();
            } else {
                break;
            }
        }
    }

    /// The commands over the window that starts `back` seconds before the newest segment's end
    /// and lasts `length` seconds (`length` ≤ `back`), oldest first, as (duration, command)
    /// pieces pushed onto `out` (cleared first; its capacity should be
    /// [`CommandHistory::capacity`] + 1 so that nothing allocates).
    pub fn window(&self, back: f64, length: f64, out: &mut Vec<(f64, f64)>) {
        out.clear();
        // Ages (seconds before the newest segment's end) of the window: [w_lo, w_hi].
        let (w_lo, w_hi) = (back - length, back);
        let mut age = 0.0;
        for (i, &(d, u)) in self.segments.iter().enumerate().rev() {
            let hi = if i == 0 { f64::INFINITY } else { age + d };
            let len = hi.min(w_hi) - age.max(w_lo);
            if len > TIME_TOL {
                out.push((len, u));
            }
            if hi >= w_hi {
                break;
            }
            age = hi;
        }
        out.reverse();
    }
}

/// The lag's response over a piece: δ⁺ = u + (δ − u) e^{−Δt/τ}, change clipped to rate_max·Δt.
pub fn lag_step(delta: f64, u: f64, dt: f64, tau: f64, rate_max: f64) -> f64 {
    let free = u + (delta - u) * (-dt / tau).exp();
    let max_change = rate_max * dt;
    delta + (free - delta).clamp(-max_change, max_change)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pieces(h: &CommandHistory, back: f64, length: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(h.capacity() + 1);
        h.window(back, length, &mut out);
        out
    }

    fn close(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x.0 - y.0).abs() < 1e-12 && x.1 == y.1)
    }

    #[test]
    fn window_over_the_delay() {
        let mut h = CommandHistory::new(0.05);
        for (k, u) in [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7].iter().enumerate() {
            h.push(0.01, *u);
            h.trim();
            let total: f64 = h.segments().skip(1).map(|s| s.0).sum();
            assert!(total < 0.05 + 1e-12, "step {k}");
        }
        // The last 50 ms: 0.3 … 0.7, 10 ms each.
        let w = pieces(&h, 0.05, 0.05);
        let expect = [
            (0.01, 0.3),
            (0.01, 0.4),
            (0.01, 0.5),
            (0.01, 0.6),
            (0.01, 0.7),
        ];
        assert!(close(&w, &expect), "{w:?}");
        // A window that starts inside a segment and ends inside another.
        let w = pieces(&h, 0.045, 0.02);
        assert!(
            close(&w, &[(0.005, 0.3), (0.01, 0.4), (0.005, 0.5)]),
            "{w:?}"
        );
    }

    #[test]
    fn before_the_first_command_the_history_is_zero() {
        let mut h = CommandHistory::new(0.05);
        h.push(0.01, 0.2);
        let w = pieces(&h, 0.05, 0.05);
        assert!(close(&w, &[(0.04, 0.0), (0.01, 0.2)]), "{w:?}");
        // A dead time that is no multiple of the sample time.
        let mut h = CommandHistory::new(0.025);
        for u in [0.1, 0.2, 0.3, 0.4] {
            h.push(0.01, u);
            h.trim();
        }
        let w = pieces(&h, 0.025, 0.025);
        assert!(
            close(&w, &[(0.005, 0.2), (0.01, 0.3), (0.01, 0.4)]),
            "{w:?}"
        );
    }

    #[test]
    fn full_storage_merges_instead_of_allocating() {
        let mut h = CommandHistory::new(0.002);
        let cap = h.capacity();
        assert_eq!(cap, 4);
        for k in 0..20 {
            h.push(1e-4, k as f64);
            h.trim();
            assert!(h.segments().count() <= cap);
        }
    }

    #[test]
    fn lag_step_exact_and_rate_limited() {
        let tau = 0.1;
        let d = lag_step(0.0, 0.01, 0.01, tau, 10.0);
        assert!((d - 0.01 * (1.0 - (-0.1f64).exp())).abs() < 1e-16);
        // A large step is rate limited.
        assert!((lag_step(0.0, 1.0, 0.01, tau, 0.5) - 0.005).abs() < 1e-15);
    }
}

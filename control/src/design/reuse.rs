//! Reuse of verified syntheses inside one process (issue 12 item 2).
//!
//! A Monte Carlo over the plant, or a second instance with the same design, would otherwise pay
//! the whole synthesis again. Each verified result is kept under a key made of *everything the
//! synthesis reads* — the design model, the options, the told actuator, the sample time — written
//! with `{:?}`, whose floats round-trip exactly, so two keys are equal only when every input is
//! bit-identical; any change of a design input is a different key, and the result handed out is
//! a clone of the verified one (bit-identical gains). Only successes are kept; the
//! [`CAPACITY`] most recently used entries per kind of synthesis.

use std::sync::Mutex;

use super::AwareReport;
use crate::lmi::SynthesisResult;

/// Verified syntheses of the paper's design (controllers 1 and 2, `lateral_design = 1`).
pub(super) static PAPER: Store<SynthesisResult> = Store::new();

/// Verified actuator-aware syntheses (controllers 1 and 2, `lateral_design = 2`).
pub(super) static AWARE: Store<AwareReport> = Store::new();

/// Entries kept per kind of synthesis (most recently used first).
pub const CAPACITY: usize = 16;

/// A bounded most-recently-used store of verified results.
pub(super) struct Store<T> {
    entries: Mutex<Vec<(String, T)>>,
}

/// Forget every stored synthesis (an FMU library calls this when it is unloaded, so that its
/// heap memory does not outlive the library).
pub fn clear() {
    PAPER.clear();
    AWARE.clear();
}

impl<T: Clone> Store<T> {
    /// An empty store.
    pub(super) const fn new() -> Self {
        Store {
            entries: Mutex::new(Vec::new()),
        }
    }

    /// Drop every entry and the list's own allocation.
    fn clear(&self) {
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        *entries = Vec::new();
    }

    /// The result for `key`: the stored one (and `true`) or `compute()`'s, stored when it
    /// succeeds (and `false`). With `reuse = false` the store is neither read nor written.
    pub(super) fn get_or_compute<E>(
        &self,
        key: String,
        reuse: bool,
        compute: impl FnOnce() -> Result<T, E>,
    ) -> Result<(T, bool), E> {
        if !reuse {
            return compute().map(|r| (r, false));
        }
        {
            // A poisoned lock only means another thread panicked while holding it; the entries
            // themselves are complete (they are pushed whole).
            let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(i) = entries.iter().position(|(k, _)| *k == key) {
                let hit = entries.remove(i);
                let value = hit.1.clone();
                entries.insert(0, hit);
                return Ok((value, true));
            }
        }
        // Computed without the lock: two threads with the same key both solve, one result stays.
        let value = compute()?;
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if !entries.iter().any(|(k, _)| *k == key) {
            entries.insert(0, (key, value.clone()));
            entries.truncate(CAPACITY);
        }
        Ok((value, false))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_only_for_the_same_key_and_keeps_the_most_recent() {
        let store: Store<f64> = Store::new();
        let calls = std::cell::Cell::new(0);
        let get = |k: &str, v: f64, reuse: bool| {
            store
                .get_or_compute::<()>(k.into(), reuse, || {
                    calls.set(calls.get() + 1);
                    Ok(v)
                })
                .unwrap()
        };
        assert_eq!(get("a", 1.0, true), (1.0, false));
        assert_eq!(
            get("a", 9.0, true),
            (1.0, true),
            "the stored value, not a new one"
        );
        assert_eq!(get("b", 2.0, true), (2.0, false));
        assert_eq!(get("a", 9.0, false), (9.0, false), "reuse off: computed");
        for i in 0..CAPACITY {
            get(&format!("k{i}"), i as f64, true);
        }
        assert_eq!(
            get("a", 3.0, true),
            (3.0, false),
            "evicted after CAPACITY others"
        );
        assert_eq!(calls.get(), 4 + CAPACITY);
    }

    #[test]
    fn failures_are_not_stored() {
        let store: Store<f64> = Store::new();
        assert!(
            store
                .get_or_compute("x".into(), true, || Err::<f64, _>("no"))
                .is_err()
        );
        let (v, hit) = store
            .get_or_compute::<()>("x".into(), true, || Ok(5.0))
            .unwrap();
        assert_eq!((v, hit), (5.0, false));
    }
}

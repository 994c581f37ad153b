//! FMU state snapshots (`fmi2GetFMUstate` …) and their serialized byte format.
//!
//! Format version 1, all integers little-endian, no pointers:
//!
//! | field | bytes |
//! |---|---|
//! | magic `PFMUSTAT` | 8 |
//! | format version (u32) | 4 |
//! | GUID length (u32) + GUID (UTF-8) | 4 + n |
//! | machine state code (u8) | 1 |
//! | start time, time base, step size (f64 ×3), step count (u64), last successful time (f64), stop time defined (u8), stop time (f64), terminate flag (u8) | 8·3 + 8 + 8 + 1 + 8 + 1 |
//! | slot count (u32), then per slot: tag (u8: 0 Real, 1 Integer, 2 Boolean, 3 String) + payload (f64 / i32 / u8 / u32 length + UTF-8) | … |
//! | model state length (u64) + bytes | 8 + n |
//! | FNV-1a 64 checksum of everything before (u64) | 8 |
//!
//! A snapshot of another FMU (different GUID), another format version, a wrong checksum, a
//! truncated buffer or a slot list that does not match the declaration is rejected.

#![forbid(unsafe_code)]

pub use crate::clock::Clock;
use crate::state_machine::MachineState;
use crate::values::{Value, Values};
use model_description::ModelInfo;

const MAGIC: &[u8; 8] = b"PFMUSTAT";
/// Current format version.
pub const FORMAT_VERSION: u32 = 1;

/// A complete copy of an instance's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// GUID of the FMU the snapshot belongs to.
    pub guid: String,
    /// State-machine state at the time of the snapshot.
    pub machine: MachineState,
    /// Time bookkeeping.
    pub clock: Clock,
    /// All variable values.
    pub values: Values,
    /// The model's own state bytes.
    pub model: Vec<u8>,
}

fn fnv1a(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl Snapshot {
    /// Serializes into the version-1 byte format.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut o = Vec::with_capacity(256 + self.model.len());
        o.extend_from_slice(MAGIC);
        o.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        o.extend_from_slice(&(self.guid.len() as u32).to_le_bytes());
        o.extend_from_slice(self.guid.as_bytes());
        o.push(self.machine.code());
        let c = &self.clock;
        for x in [c.start_time, c.time_base, c.step_size] {
            o.extend_from_slice(&x.to_le_bytes());
        }
        o.extend_from_slice(&c.n_steps.to_le_bytes());
        o.extend_from_slice(&c.last_successful_time.to_le_bytes());
        o.push(u8::from(c.stop_time.is_some()));
        o.extend_from_slice(&c.stop_time.unwrap_or(0.0).to_le_bytes());
        o.push(u8::from(c.terminate));
        o.extend_from_slice(&(self.values.slots().len() as u32).to_le_bytes());
        for v in self.values.slots() {
            match v {
                Value::Real(x) => {
                    o.push(0);
                    o.extend_from_slice(&x.to_le_bytes());
                }
                Value::Integer(x) => {
                    o.push(1);
                    o.extend_from_slice(&x.to_le_bytes());
                }
                Value::Boolean(x) => {
                    o.push(2);
                    o.push(u8::from(*x));
                }
                Value::String(s) => {
                    o.push(3);
                    o.extend_from_slice(&(s.len() as u32).to_le_bytes());
                    o.extend_from_slice(s.as_bytes());
                }
            }
        }
        o.extend_from_slice(&(self.model.len() as u64).to_le_bytes());
        o.extend_from_slice(&self.model);
        let sum = fnv1a(&o);
        o.extend_from_slice(&sum.to_le_bytes());
        o
    }

    /// Parses bytes written by [`Snapshot::to_bytes`] for the FMU with `guid` and declaration
    /// `info`; any mismatch is an error saying what was wrong.
    pub fn from_bytes(bytes: &[u8], guid: &str, info: &ModelInfo) -> Result<Snapshot, String> {
        if bytes.len() < MAGIC.len() + 12 || &bytes[..8] != MAGIC {
            return Err("not a pathfmu FMU state (bad magic or too short)".into());
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let sum = u64::from_le_bytes(tail.try_into().map_err(|_| "truncated")?);
        if fnv1a(body) != sum {
            return Err("FMU state checksum mismatch (corrupted or truncated bytes)".into());
        }
        let mut r = Reader { b: body, at: 8 };
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "FMU state format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        let n = r.u32()? as usize;
        let g = r.take(n)?;
        if g != guid.as_bytes() {
            return Err(format!(
                "FMU state belongs to another FMU or version (GUID {}, expected {guid})",
                String::from_utf8_lossy(g)
            ));
        }
        let machine = MachineState::from_code(r.u8()?).ok_or("invalid machine state code")?;
        // Only states a snapshot can be taken in (fmi2GetFMUstate is legal there and pathfmu
        // can reach them).
        if !crate::state_machine::Function::GetFMUstate.allowed_in(machine)
            || matches!(
                machine,
                MachineState::StepInProgress | MachineState::StepCanceled
            )
        {
            return Err(format!(
                "FMU state in machine state {} cannot have been saved by this FMU",
                machine.name()
            ));
        }
        let start_time = r.f64()?;
        let time_base = r.f64()?;
        let step_size = r.f64()?;
        let n_steps = r.u64()?;
        let last_successful_time = r.f64()?;
        let has_stop = r.u8()? != 0;
        let stop = r.f64()?;
        let terminate = r.u8()? != 0;
        let count = r.u32()? as usize;
        if count != info.variables.len() {
            return Err(format!(
                "FMU state has {count} variables, the FMU declares {}",
                info.variables.len()
            ));
        }
        let mut slots = Vec::with_capacity(count);
        for var in &info.variables {
            let v = match r.u8()? {
                0 => Value::Real(r.f64()?),
                1 => Value::Integer(r.i32()?),
                2 => Value::Boolean(r.u8()? != 0),
                3 => {
                    let n = r.u32()? as usize;
                    let s = r.take(n)?;
                    Value::String(
                        String::from_utf8(s.to_vec())
                            .map_err(|_| "non-UTF-8 string in FMU state")?,
                    )
                }
                t => return Err(format!("invalid value tag {t} in FMU state")),
            };
            if v.scalar_type() != var.scalar_type {
                return Err(format!(
                    "FMU state value of '{}' has the wrong type",
                    var.name
                ));
            }
            let admissible = match &v {
                Value::Real(x) => x.is_finite() && var.in_range(*x),
                Value::Integer(i) => var.in_range(f64::from(*i)),
                _ => true,
            };
            if !admissible {
                return Err(format!(
                    "FMU state value of '{}' ({v:?}) is not finite or outside its declared range",
                    var.name
                ));
            }
            slots.push(v);
        }
        let m = r.u64()? as usize;
        let model = r.take(m)?.to_vec();
        if r.at != body.len() {
            return Err("trailing bytes in FMU state".into());
        }
        let times = [start_time, time_base, step_size, last_successful_time, stop];
        if times.iter().any(|t| !t.is_finite()) {
            return Err("non-finite time in FMU state".into());
        }
        Ok(Snapshot {
            guid: guid.to_string(),
            machine,
            clock: Clock {
                start_time,
                time_base,
                step_size,
                n_steps,
                last_successful_time,
                stop_time: has_stop.then_some(stop),
                terminate,
            },
            values: Values::from_slots(slots),
            model,
        })
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.b.len())
            .ok_or("truncated FMU state")?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "truncated")?,
        ))
    }
}

/// Helpers for models to write and read their own state as a sequence of f64.
pub mod f64s {
    /// Appends `xs` little-endian, prefixed by the count.
    pub fn write(out: &mut Vec<u8>, xs: &[f64]) {
        out.extend_from_slice(&(xs.len() as u64).to_le_bytes());
        for x in xs {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }

    /// Reads `data` as exactly one sequence written by [`write()`] (a model state that is nothing
    /// but its f64s); trailing bytes are an error.
    pub fn read_exact(data: &[u8]) -> Result<Vec<f64>, String> {
        let mut at = 0;
        let xs = read(data, &mut at)?;
        if at != data.len() {
            return Err("model state has trailing bytes".into());
        }
        Ok(xs)
    }

    /// Reads a sequence written by [`write()`] starting at `*at`, advancing `*at`.
    pub fn read(data: &[u8], at: &mut usize) -> Result<Vec<f64>, String> {
        let head_end = at.checked_add(8).ok_or("model state length overflow")?;
        let n_bytes = data.get(*at..head_end).ok_or("model state truncated")?;
        let n = u64::from_le_bytes(n_bytes.try_into().map_err(|_| "model state truncated")?);
        let len = usize::try_from(n)
            .ok()
            .and_then(|n| n.checked_mul(8))
            .ok_or("model state length overflow")?;
        let body_end = head_end
            .checked_add(len)
            .ok_or("model state length overflow")?;
        let body = data
            .get(head_end..body_end)
            .ok_or("model state truncated")?;
        *at = body_end;
        Ok(body
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect())
    }
}

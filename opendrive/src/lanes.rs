//! Lanes: the lateral offset t(s) of a lane's centre from the reference line,
//! t = laneOffset(s) ± (Σ widths of the lanes between the centre lane and L + ½·width of L)
//! (+ for left lanes, − for right lanes), with its first two derivatives in s; the checks that the
//! lane exists in every lane section and that its offset is continuous; the default lane.

use crate::JOINT_TOLERANCE;
use crate::error::{Error, ErrorKind, LaneProblem};
use crate::geometry::Limit;
use crate::model::{Cubic, RoadRecord, SectionRecord, push};

/// One lane section of positive length, with the width records of lanes ±1 … L.
struct Section<'r> {
    s: f64,
    byte: usize,
    /// `widths[k]` are the records of lane ±(k + 1).
    widths: Vec<&'r [Cubic]>,
}

/// Offset of a lane centre from the reference line at one station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Offset {
    /// t, dt/ds, d²t/ds² (t > 0 left of the reference line).
    pub t: [f64; 3],
    /// Width of the selected lane \[m\].
    pub width: f64,
    /// The narrowest inner lane (id, width), if there are inner lanes.
    pub narrowest_inner: Option<(i32, f64)>,
}

/// The offset profile of lane `lane` along a road.
pub(crate) struct LaneProfile<'r> {
    /// The selected lane id.
    pub lane: i32,
    sign: f64,
    offsets: &'r [Cubic],
    sections: Vec<Section<'r>>,
}

/// The lane sections that cover \[start, end\] with positive length, as (index, section, end s).
fn covering_sections(
    road: &RoadRecord,
    start: f64,
    end: f64,
) -> Result<Vec<(usize, &SectionRecord, f64)>, Error> {
    if !road.has_lanes || road.sections.is_empty() {
        let (element, parent) = if road.has_lanes {
            ("laneSection", "lanes")
        } else {
            ("lanes", "road")
        };
        return Err(Error::at(
            ErrorKind::MissingElement {
                element,
                parent: parent.into(),
            },
            None,
            Some(road.byte),
        ));
    }
    let order = |sec: &SectionRecord, what: String| {
        Error::at(
            ErrorKind::Order {
                element: "laneSection",
                what,
            },
            None,
            Some(sec.byte),
        )
    };
    let first = &road.sections[0];
    if first.s > start + JOINT_TOLERANCE {
        return Err(order(
            first,
            format!(
                "the first laneSection starts at s = {} m, after the road start {start} m",
                first.s
            ),
        ));
    }
    let mut out = Vec::new();
    for (k, sec) in road.sections.iter().enumerate() {
        if k > 0 && sec.s < road.sections[k - 1].s {
            return Err(order(
                sec,
                format!(
                    "s = {} m is before the previous laneSection's s = {} m",
                    sec.s,
                    road.sections[k - 1].s
                ),
            ));
        }
        if sec.s > end + JOINT_TOLERANCE {
            return Err(order(
                sec,
                format!("s = {} m is beyond the road end {end} m", sec.s),
            ));
        }
        let sec_end = road.sections.get(k + 1).map_or(end, |n| n.s.min(end));
        if sec_end > sec.s.max(start) {
            push(&mut out, (k, sec, sec_end), "lane sections")?;
        }
    }
    if out.is_empty() {
        return Err(order(
            first,
            format!("no laneSection covers the road from {start} m to {end} m"),
        ));
    }
    Ok(out)
}

/// The lane followed when none is given: for right-hand traffic the right lane (id < 0) farthest
/// from the centre that has type `driving` in every lane section; for left-hand traffic (`rule="LHT"`)
/// the left lane (id > 0) farthest from the centre.
pub(crate) fn default_lane(road: &RoadRecord, start: f64, end: f64) -> Result<i32, Error> {
    let sections = covering_sections(road, start, end)?;
    let (sign, side) = if road.left_hand_traffic {
        (1, "left")
    } else {
        (-1, "right")
    };
    let driving_everywhere = |id: i32| {
        sections.iter().all(|(_, sec, _)| {
            sec.lane(id)
                .is_some_and(|l| l.lane_type.eq_ignore_ascii_case("driving"))
        })
    };
    sections[0]
        .1
        .lanes
        .iter()
        .map(|l| l.id)
        .filter(|&id| id * sign > 0 && driving_everywhere(id))
        .max_by_key(|&id| id * sign)
        .ok_or_else(|| Error::at(ErrorKind::NoDrivingLane { side }, None, Some(road.byte)))
}

/// Record `records[i]` in force at `x`, if any: the last starting at or before `x` (`After`) or
/// strictly before `x` (`Before`).
fn record_at(records: &[Cubic], x: f64, limit: Limit) -> Option<&Cubic> {
    let k = match limit {
        Limit::After => records.partition_point(|r| r.start <= x),
        Limit::Before => records.partition_point(|r| r.start < x),
    };
    k.checked_sub(1).map(|i| &records[i])
}

impl<'r> LaneProfile<'r> {
    /// The profile of `lane` (≠ 0) on `road` over the stations \[start, end\]; checks that the
    /// lane and every lane between it and the centre exist with width records in every lane
    /// section, and that the records are ordered.
    pub fn new(road: &'r RoadRecord, lane: i32, start: f64, end: f64) -> Result<Self, Error> {
        if lane == 0 {
            return Err(Error::at(ErrorKind::LaneZero, None, Some(road.byte)));
        }
        for w in road.lane_offsets.windows(2) {
            if w[1].start < w[0].start {
                return Err(Error::at(
                    ErrorKind::Order {
                        element: "laneOffset",
                        what: format!(
                            "s = {} m is before the previous record's s = {} m",
                            w[1].start, w[0].start
                        ),
                    },
                    None,
                    Some(w[1].byte),
                ));
            }
        }
        let mut sections = Vec::new();
        for (k, sec, _) in covering_sections(road, start, end)? {
            let mut widths = Vec::new();
            for m in 1..=lane.unsigned_abs() as i32 {
                let id = m * lane.signum();
                let l = sec.lane(id).ok_or_else(|| {
                    Error::at(
                        ErrorKind::LaneAbsent {
                            lane: id,
                            section: k,
                            s: sec.s,
                        },
                        None,
                        Some(sec.byte),
                    )
                })?;
                check_widths(l.widths.as_slice(), id, k, l.byte)?;
                push(&mut widths, l.widths.as_slice(), "lane width records")?;
            }
            push(
                &mut sections,
                Section {
                    s: sec.s,
                    byte: sec.byte,
                    widths,
                },
                "lane sections",
            )?;
        }
        Ok(LaneProfile {
            lane,
            sign: f64::from(lane.signum()),
            offsets: &road.lane_offsets,
            sections,
        })
    }

    /// Stations where a record starts inside (start, end) (the offset's breakpoints), with the
    /// byte offset of the record.
    pub fn breakpoints(&self, start: f64, end: f64) -> Result<Vec<(f64, usize)>, Error> {
        let mut out = Vec::new();
        let inside = |s: f64| s > start && s < end;
        for r in self.offsets.iter().filter(|r| inside(r.start)) {
            push(&mut out, (r.start, r.byte), "breakpoints")?;
        }
        for (k, sec) in self.sections.iter().enumerate() {
            let sec_end = self.sections.get(k + 1).map_or(end, |n| n.s);
            if inside(sec.s) {
                push(&mut out, (sec.s, sec.byte), "breakpoints")?;
            }
            for r in sec.widths.iter().flat_map(|w| w.iter()) {
                let s = sec.s + r.start;
                if inside(s) && s < sec_end {
                    push(&mut out, (s, r.byte), "breakpoints")?;
                }
            }
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(out)
    }

    fn section(&self, s: f64, limit: Limit) -> &Section<'r> {
        let k = match limit {
            Limit::After => self.sections.partition_point(|sec| sec.s <= s),
            Limit::Before => self.sections.partition_point(|sec| sec.s < s),
        };
        &self.sections[k.saturating_sub(1)]
    }

    /// Byte offset of the lane section in force at station s (to locate errors).
    pub fn section_byte(&self, s: f64, limit: Limit) -> usize {
        self.section(s, limit).byte
    }

    /// The offset at station s.
    pub fn at(&self, s: f64, limit: Limit) -> Offset {
        let sec = self.section(s, limit);
        let ds = s - sec.s;
        let mut t = [0.0; 3];
        let mut width = 0.0;
        let mut narrowest: Option<(i32, f64)> = None;
        let n = sec.widths.len();
        for (m, records) in sec.widths.iter().enumerate() {
            let r = record_at(records, ds, limit).unwrap_or(&records[0]);
            let w = r.eval(ds - r.start);
            let share = if m + 1 == n { 0.5 } else { 1.0 };
            for j in 0..3 {
                t[j] += share * w[j];
            }
            if m + 1 == n {
                width = w[0];
            } else if narrowest.is_none_or(|(_, v)| w[0] < v) {
                narrowest = Some((self.sign as i32 * (m as i32 + 1), w[0]));
            }
        }
        let off = record_at(self.offsets, s, limit).map_or([0.0; 3], |r| r.eval(s - r.start));
        Offset {
            t: [
                off[0] + self.sign * t[0],
                off[1] + self.sign * t[1],
                off[2] + self.sign * t[2],
            ],
            width,
            narrowest_inner: narrowest,
        }
    }

    /// Checks that the offset is continuous (within [`JOINT_TOLERANCE`]) at every breakpoint.
    pub fn check_continuity(&self, breakpoints: &[(f64, usize)]) -> Result<(), Error> {
        for &(s, byte) in breakpoints {
            let jump = (self.at(s, Limit::After).t[0] - self.at(s, Limit::Before).t[0]).abs();
            if jump > JOINT_TOLERANCE {
                return Err(Error::at(
                    ErrorKind::Lane {
                        lane: self.lane,
                        s,
                        problem: LaneProblem::Jump { jump },
                    },
                    None,
                    Some(byte),
                ));
            }
        }
        Ok(())
    }
}

/// Width records of lane `id` in section `k`: present, in order, the first at sOffset 0.
fn check_widths(widths: &[Cubic], id: i32, k: usize, byte: usize) -> Result<(), Error> {
    let Some(first) = widths.first() else {
        return Err(Error::at(
            ErrorKind::NoWidth {
                lane: id,
                section: k,
            },
            None,
            Some(byte),
        ));
    };
    let order = |r: &Cubic, what: String| {
        Error::at(
            ErrorKind::Order {
                element: "width",
                what,
            },
            None,
            Some(r.byte),
        )
    };
    if first.start > JOINT_TOLERANCE {
        return Err(order(
            first,
            format!(
                "the first width of lane {id} in laneSection {k} starts at sOffset = {} m, not 0",
                first.start
            ),
        ));
    }
    for w in widths.windows(2) {
        if w[1].start < w[0].start {
            return Err(order(
                &w[1],
                format!(
                    "sOffset = {} m of lane {id} in laneSection {k} is before the previous record's {} m",
                    w[1].start, w[0].start
                ),
            ));
        }
    }
    Ok(())
}

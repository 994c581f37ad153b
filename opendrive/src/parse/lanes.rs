//! The `<lanes>` part of the walk: `<laneOffset>`, `<laneSection>`s, their left/centre/right
//! `<lane>`s and the lanes' `<width>` records.

use super::{Child, Parser};
use crate::attrs::{Attrs, Range};
use crate::error::Error;
use crate::model::{Cubic, LaneRecord, RoadRecord, SectionRecord, push};

impl<'a> Parser<'a> {
    pub(super) fn lanes(&mut self, c: &Child<'a>, road: &mut RoadRecord) -> Result<(), Error> {
        if c.empty {
            return Ok(());
        }
        self.children("lanes", c.byte, |p, g| match g.name.as_str() {
            "laneOffset" => {
                let a = Attrs::read(&g.start, "laneOffset", g.byte)?;
                let r = Cubic {
                    start: a.f64("s", Range::Station)?,
                    coef: a.coefficients(["a", "b", "c", "d"])?,
                    byte: g.byte,
                };
                push(&mut road.lane_offsets, r, "laneOffset records")?;
                p.leaf(&g)
            }
            "laneSection" => {
                let r = p.section(&g)?;
                push(&mut road.sections, r, "lane sections")
            }
            _ => p.ignorable(&g, "lanes"),
        })
    }

    fn section(&mut self, c: &Child<'a>) -> Result<SectionRecord, Error> {
        let a = Attrs::read(&c.start, "laneSection", c.byte)?;
        let mut section = SectionRecord {
            s: a.f64("s", Range::Station)?,
            lanes: Vec::new(),
            byte: c.byte,
        };
        let mut seen = [false; 3];
        if c.empty {
            return Ok(section);
        }
        self.children("laneSection", c.byte, |p, g| {
            let side = match g.name.as_str() {
                "left" => 0,
                "center" => 1,
                "right" => 2,
                _ => return p.ignorable(&g, "laneSection"),
            };
            if seen[side] {
                return Err(Self::duplicate(&g, "laneSection"));
            }
            seen[side] = true;
            if g.empty {
                return Ok(());
            }
            let side_name = g.name.clone();
            p.children(&side_name, g.byte, |p, l| {
                if l.name != "lane" {
                    return p.ignorable(&l, &side_name);
                }
                let lane = p.lane(&l, side)?;
                if section.lanes.iter().any(|o| o.id == lane.id) {
                    return Err(Self::duplicate(&l, "laneSection"));
                }
                if side != 1 {
                    push(&mut section.lanes, lane, "lanes")?;
                }
                Ok(())
            })
        })?;
        Ok(section)
    }

    /// One `<lane>` in `<left>` (side 0), `<center>` (1) or `<right>` (2).
    fn lane(&mut self, c: &Child<'a>, side: usize) -> Result<LaneRecord, Error> {
        let a = Attrs::read(&c.start, "lane", c.byte)?;
        let id = a.int("id")?;
        let sign_ok = match side {
            0 => id > 0,
            1 => id == 0,
            _ => id < 0,
        };
        if !sign_ok {
            let expected = [
                "a positive id in <left>",
                "id 0 in <center>",
                "a negative id in <right>",
            ];
            return Err(a.bad_value("id", expected[side]));
        }
        let mut lane = LaneRecord {
            id,
            lane_type: a.str("type")?.trim().to_string(),
            widths: Vec::new(),
            byte: c.byte,
        };
        if !c.empty {
            self.children("lane", c.byte, |p, g| {
                if g.name != "width" {
                    // Road marks, speed, material, height, border (unsupported: reported as a
                    // missing width when the lane is needed), …: they do not shape the line.
                    return p.skip(&g);
                }
                let a = Attrs::read(&g.start, "width", g.byte)?;
                let r = Cubic {
                    start: a.f64("sOffset", Range::Station)?,
                    coef: a.coefficients(["a", "b", "c", "d"])?,
                    byte: g.byte,
                };
                push(&mut lane.widths, r, "lane width records")?;
                p.leaf(&g)
            })?;
        }
        Ok(lane)
    }
}

//! [`Road`]: one road read from a file (its memory grows with the road's records, not its
//! length), to sample lane centre lines from or to evaluate the reference line at any station.

use crate::error::{Error, ErrorKind};
use crate::geometry::{Limit, Pose, ReferenceLine, Walker};
use crate::lanes::{LaneProfile, default_lane};
use crate::model::RoadRecord;
use crate::{JOINT_TOLERANCE, LaneLine, Limits, MAX_SPACING, sample, wrap_angle};

/// One road of an OpenDRIVE document: its reference line (joints checked) and its lanes.
#[derive(Debug, Clone)]
pub struct Road<'t> {
    text: &'t str,
    record: RoadRecord,
    reference: ReferenceLine,
}

impl<'t> Road<'t> {
    /// Reads road `road` (by id; `None`: the first road outside junctions) from OpenDRIVE text,
    /// with default [`Limits`].
    pub fn parse(xml: &'t str, road: Option<&str>) -> Result<Road<'t>, Error> {
        Road::parse_with_limits(xml, road, &Limits::default())
    }

    /// [`Road::parse`] with explicit limits: `max_input_bytes`, and `max_samples` refuses roads
    /// longer than 4·`max_samples`·[`MAX_SPACING`] before their curves are integrated.
    pub fn parse_with_limits(
        xml: &'t str,
        road: Option<&str>,
        limits: &Limits,
    ) -> Result<Road<'t>, Error> {
        if xml.len() > limits.max_input_bytes {
            return Err(Error::new(ErrorKind::TooLarge {
                bytes: xml.len() as u64,
                limit: limits.max_input_bytes as u64,
            }));
        }
        let text = xml.strip_prefix('\u{feff}').unwrap_or(xml);
        if text.trim().is_empty() {
            return Err(Error::new(ErrorKind::Empty));
        }
        let record = crate::parse::read_road(text, road).map_err(|e| e.locate(text))?;
        let road = |mut e: Error| {
            e.road = Some(record.id.clone());
            e.locate(text)
        };
        // Building the curves integrates spirals and polynomials over their whole length: a road
        // too long to be sampled even at the largest spacing is refused before that work.
        let total: f64 = record.geometries.iter().map(|g| g.length).sum();
        if total > 4.0 * limits.max_samples as f64 * MAX_SPACING {
            return Err(road(Error::new(ErrorKind::TooManySamples {
                needed: total / MAX_SPACING,
                limit: limits.max_samples,
                length: total,
                spacing: MAX_SPACING,
            })));
        }
        let reference = ReferenceLine::new(&record.geometries);
        let reference = reference.map_err(road)?;
        let plan_view = reference.end() - reference.start();
        if (record.length - plan_view).abs() > JOINT_TOLERANCE {
            return Err(road(Error::at(
                ErrorKind::RoadLength {
                    attribute: record.length,
                    plan_view,
                },
                None,
                Some(record.byte),
            )));
        }
        Ok(Road {
            text,
            record,
            reference,
        })
    }

    fn error(&self, mut e: Error) -> Error {
        e.road = Some(self.record.id.clone());
        e.locate(self.text)
    }

    /// The road id, as written in the file.
    pub fn id(&self) -> &str {
        &self.record.id
    }

    /// First station of the reference line \[m\].
    pub fn start(&self) -> f64 {
        self.reference.start()
    }

    /// Last station of the reference line \[m\].
    pub fn end(&self) -> f64 {
        self.reference.end()
    }

    /// Whether the road has `rule="LHT"` (left-hand traffic).
    pub fn left_hand_traffic(&self) -> bool {
        self.record.left_hand_traffic
    }

    /// The reference line at station s (clamped to the road); at a geometry joint `limit`
    /// chooses the geometry ending there or the one starting there. A spiral, poly3 or
    /// paramPoly3 is integrated from its start, so the cost grows with s minus the geometry start.
    pub fn reference_pose(&self, s: f64, limit: Limit) -> Result<Pose, Error> {
        Walker::new(&self.reference)
            .peek(s.clamp(self.start(), self.end()), limit)
            .map_err(|e| self.error(e))
    }

    /// The lane followed when none is given (see the crate documentation).
    pub fn default_lane(&self) -> Result<i32, Error> {
        default_lane(&self.record, self.start(), self.end()).map_err(|e| self.error(e))
    }

    /// The centre line of lane `lane` (`None`: [`Road::default_lane`]) in its driving direction,
    /// sampled at ≤ `max_spacing` metres, at most `limits.max_samples` samples.
    pub fn lane_centre_line(
        &self,
        lane: Option<i32>,
        max_spacing: f64,
        limits: &Limits,
    ) -> Result<LaneLine, Error> {
        check_spacing(max_spacing)?;
        let lane_id = match lane {
            Some(l) => l,
            None => self.default_lane()?,
        };
        let (start, end) = (self.start(), self.end());
        let sampled = (|| {
            let profile = LaneProfile::new(&self.record, lane_id, start, end)?;
            let breakpoints = profile.breakpoints(start, end)?;
            profile.check_continuity(&breakpoints)?;
            sample::sample(
                &self.reference,
                Some((&profile, &breakpoints)),
                max_spacing,
                limits,
            )
        })();
        let mut samples = sampled.map_err(|e| self.error(e))?;
        // Right lanes run along s in right-hand traffic, left lanes in left-hand traffic.
        let reversed = (lane_id > 0) != self.record.left_hand_traffic;
        if reversed {
            sample::reverse(&mut samples);
        }
        Ok(self.line(lane_id, reversed, samples))
    }

    /// The reference line (lane id 0) along increasing s, sampled at ≤ `max_spacing` metres.
    pub fn reference_line(&self, max_spacing: f64, limits: &Limits) -> Result<LaneLine, Error> {
        check_spacing(max_spacing)?;
        let samples = sample::sample(&self.reference, None, max_spacing, limits)
            .map_err(|e| self.error(e))?;
        Ok(self.line(0, false, samples))
    }

    fn line(&self, lane_id: i32, reversed: bool, mut samples: Vec<crate::Sample>) -> LaneLine {
        // Start the unwrapped heading in (−π, π].
        if let Some(first) = samples.first() {
            let shift = wrap_angle(first.psi) - first.psi;
            for p in samples.iter_mut() {
                p.psi += shift;
            }
        }
        LaneLine {
            road_id: self.record.id.clone(),
            lane_id,
            reversed,
            samples,
        }
    }
}

fn check_spacing(max_spacing: f64) -> Result<(), Error> {
    if max_spacing.is_finite() && max_spacing > 0.0 && max_spacing <= MAX_SPACING {
        Ok(())
    } else {
        Err(Error::new(ErrorKind::InvalidSpacing { value: max_spacing }))
    }
}

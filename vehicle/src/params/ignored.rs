//! The parameters the selected model ignores ([`PlantParams::ignored`]): set away from their
//! defaults they have no effect, so FMUs report them at initialization.

use super::{ModelKind, PlantParams};
use std::fmt;

/// A parameter set away from its default that the selected model does not use: it has no effect
/// on the run (FMUs report it as a warning at initialization).
#[derive(Debug, Clone, PartialEq)]
pub struct IgnoredParam {
    /// Parameter name as exposed by the FMU.
    pub name: &'static str,
    /// The value set.
    pub value: f64,
    /// The model that ignores it.
    pub model: ModelKind,
    /// Which parameter to use instead, or which model uses it.
    pub hint: &'static str,
}

impl fmt::Display for IgnoredParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let model = match self.model {
            ModelKind::SingleTrack => "model = 1 (single-track, linear tyres)",
            ModelKind::TwoTrack => "model = 2 (two-track, MF 5.2 tyres)",
        };
        write!(
            f,
            "parameter `{}` = {} has no effect with {model}: {}",
            self.name, self.value, self.hint
        )
    }
}

impl PlantParams {
    /// The parameters that differ from their defaults but that the selected model does not use
    /// (each model's equations in `docs/plant.md`):
    /// - `model = 2` ignores `Cf`, `Cr` (its MF 5.2 tyres' cornering stiffness Kyα follows the
    ///   wheel load; it is scaled with `tyre_lky`);
    /// - `model = 1` ignores the two-track quantities: `track_f`, `track_r`, `h_cg`, `Iw`,
    ///   `tau_load`, `roll_share_f`, `drive_share_f`, `c_low` and the tyre scale factors
    ///   `tyre_lmux`, `tyre_lmuy`, `tyre_lkx`, `tyre_lky`.
    pub fn ignored(&self) -> Vec<IgnoredParam> {
        const LKY: &str = "the tyres' cornering stiffness is scaled with `tyre_lky` (axle cornering stiffness at the static load = 2 Kya(Fz) * tyre_lky)";
        const TWO_TRACK: &str = "only model = 2 uses it";
        let d = PlantParams::default();
        let (t, dt) = (&self.tyre, &d.tyre);
        let candidates: Vec<(&'static str, f64, f64, &'static str)> = match self.model {
            ModelKind::TwoTrack => vec![("Cf", self.cf, d.cf, LKY), ("Cr", self.cr, d.cr, LKY)],
            ModelKind::SingleTrack => [
                ("track_f", self.track_f, d.track_f),
                ("track_r", self.track_r, d.track_r),
                ("h_cg", self.h_cg, d.h_cg),
                ("Iw", self.iw, d.iw),
                ("tau_load", self.tau_load, d.tau_load),
                ("roll_share_f", self.roll_share_f, d.roll_share_f),
                ("drive_share_f", self.drive_share_f, d.drive_share_f),
                ("c_low", self.c_low, d.c_low),
                ("tyre_lmux", t.lmux, dt.lmux),
                ("tyre_lmuy", t.lmuy, dt.lmuy),
                ("tyre_lkx", t.lkx, dt.lkx),
                ("tyre_lky", t.lky, dt.lky),
            ]
            .into_iter()
            .map(|(n, v, d)| (n, v, d, TWO_TRACK))
            .collect(),
        };
        candidates
            .into_iter()
            .filter(|&(_, value, default, _)| value != default)
            .map(|(name, value, _, hint)| IgnoredParam {
                name,
                value,
                model: self.model,
                hint,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ignored_parameters_are_those_the_model_does_not_read() {
        // Defaults: nothing to report for either model.
        for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
            let p = PlantParams {
                model,
                ..PlantParams::default()
            };
            assert_eq!(p.ignored(), vec![], "{model:?}");
        }
        // The single-track stiffnesses under model 2: reported, pointing at tyre_lky.
        let mut p = PlantParams {
            cf: 50_000.0,
            h_cg: 0.7,
            ..PlantParams::default()
        };
        let two = p.ignored();
        assert_eq!(two.len(), 1, "{two:?}");
        assert_eq!((two[0].name, two[0].value), ("Cf", 50_000.0));
        let text = two[0].to_string();
        assert!(
            text.contains("`Cf` = 50000 has no effect with model = 2")
                && text.contains("`tyre_lky`"),
            "{text}"
        );
        // Under model 1 Cf is used, h_cg (load transfer) is not.
        p.model = ModelKind::SingleTrack;
        p.tyre.lky = 1.5;
        let one: Vec<_> = p.ignored().iter().map(|i| i.name).collect();
        assert_eq!(one, ["h_cg", "tyre_lky"]);
    }
}

//! OpenDRIVE roads as PathController's path through its C ABI: the shipped `mixed_road.xodr`
//! (looked up in the FMU's resources), the lane chosen by `road_id` / `lane_id`, and bad ids or
//! files as an `fmi2Error` at exit of initialization with the reader's message in the log.

use control::path::{LaneChoice, from_xodr_file};
use fmi2::sys::*;
use fmi2::testing::{Fmu, Level, has};
use fmu_controller::*;

type Ctrl = Fmu<ControllerModel>;

const RESOURCES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/resources");

/// An instance whose resources are this crate's `resources/` (as in the packaged FMU).
fn ctrl() -> Ctrl {
    Ctrl::with("xodr", true, Some(&format!("file://{RESOURCES}")))
}

/// Feeds a vehicle at (x, y) heading psi at 20 m/s.
fn feed(c: &Ctrl, x: f64, y: f64, psi: f64) {
    for (n, v) in [
        ("X", x),
        ("Y", y),
        ("psi", psi),
        ("vx", 20.0),
        ("vy", 0.0),
        ("r", 0.0),
    ] {
        assert_eq!(c.set_real(n, v), 0);
    }
}

#[test]
fn the_shipped_road_loads_from_the_resources_and_is_followed() {
    let path = from_xodr_file(
        &format!("{RESOURCES}/mixed_road.xodr"),
        &LaneChoice::default(),
    )
    .expect("the shipped road");
    assert!(path.length() >= 2000.0, "length {}", path.length());
    let i = 40; // 10 m along the lane
    let (x, y, psi) = (
        path.x_samples()[i],
        path.y_samples()[i],
        path.psi_samples()[i],
    );
    let c = ctrl();
    assert_eq!(c.set_string("path", "mixed_road.xodr"), 0);
    assert_eq!(c.set_real("v_cruise", 20.0), 0);
    // 0.3 m to the left of the lane centre, on its heading.
    let (xl, yl) = (x - 0.3 * psi.sin(), y + 0.3 * psi.cos());
    feed(&c, xl, yl, psi);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK, "{:?}", c.logs());
    assert_eq!(c.step(0.0, 0.01), 0);
    let (s, e_y) = (c.real("s"), c.real("e_y"));
    assert!((s - path.s_samples()[i]).abs() < 1e-6, "s {s}");
    assert!((e_y - 0.3).abs() < 1e-6, "e_y {e_y}");
    assert!(c.real("delta_fb") < 0.0, "left of the lane: steer right");
}

#[test]
fn bad_road_or_lane_ids_fail_exit_initialization_with_the_readers_message() {
    for (road, lane, words) in [
        (
            "no-such-road",
            0,
            vec!["no-such-road", "road_id 'no-such-road'"],
        ),
        ("", 7, vec!["lane_id 7", "mixed_road.xodr"]),
    ] {
        let c = ctrl();
        assert_eq!(c.set_string("path", "mixed_road.xodr"), 0);
        assert_eq!(c.set_string("road_id", road), 0);
        assert_eq!(c.set_integer("lane_id", lane), 0);
        feed(&c, 0.0, 0.0, 0.0);
        assert_eq!(
            c.try_init(),
            fmi2Status_fmi2Error,
            "road {road:?} lane {lane}"
        );
        let logs = c.logs();
        let mut all = words.clone();
        all.push("OpenDRIVE");
        assert!(has(&logs, Level::Error, &all), "{logs:?}");
        // The instance recovers after a reset with the default lane.
        assert_eq!(c.reset(), 0);
        assert_eq!(c.set_string("path", "mixed_road.xodr"), 0);
        feed(&c, 0.0, 0.0, 0.0);
        assert_eq!(c.try_init(), fmi2Status_fmi2OK, "{:?}", c.logs());
    }
    // Out of the declared range: refused when set.
    let c = ctrl();
    assert_eq!(c.set_integer("lane_id", 1000), fmi2Status_fmi2Error);
    // A file that is not OpenDRIVE, and one that does not exist.
    let broken = std::env::temp_dir().join(format!("pathfmu-broken-{}.xodr", std::process::id()));
    std::fs::write(
        &broken,
        "<OpenDRIVE><header revMajor=\"1\" revMinor=\"6\"/>",
    )
    .unwrap();
    for file in [
        broken.to_string_lossy().into_owned(),
        "/no/such/road.xodr".into(),
    ] {
        let c = ctrl();
        assert_eq!(c.set_string("path", &file), 0);
        feed(&c, 0.0, 0.0, 0.0);
        assert_eq!(c.try_init(), fmi2Status_fmi2Error, "{file}");
        assert!(
            has(&c.logs(), Level::Error, &["OpenDRIVE", &file]),
            "{:?}",
            c.logs()
        );
    }
    std::fs::remove_file(broken).ok();
}

#[test]
fn a_lane_choice_without_an_opendrive_path_is_a_warning() {
    let c = ctrl();
    assert_eq!(c.set_integer("lane_id", -1), 0);
    feed(&c, 0.0, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    assert!(
        has(
            &c.logs(),
            Level::Warn,
            &["lane_id -1", "not an OpenDRIVE file"]
        ),
        "{:?}",
        c.logs()
    );
}

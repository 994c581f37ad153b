//! Helpers shared by the PathController integration tests (`mod common;` in each test file).

use fmi2::testing::Fmu;
use fmu_controller::ControllerModel;

/// PathController driven through its exported C functions.
pub type Ctrl = Fmu<ControllerModel>;

/// Feeds a vehicle driving straight along y = `offset` at 25 m/s, at X = 25 t (the DLC's
/// straight lead-in).
pub fn feed(c: &Ctrl, t: f64, offset: f64) {
    for (n, x) in [
        ("X", 25.0 * t),
        ("Y", offset),
        ("psi", 0.0),
        ("vx", 25.0),
        ("vy", 0.0),
        ("r", 0.0),
    ] {
        assert_eq!(c.set_real(n, x), 0);
    }
}

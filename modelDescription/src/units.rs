//! The units pathfmu's FMUs use, with their SI base-unit exponents for `UnitDefinitions`.

/// SI base-unit exponents of a unit (FMI 2.0 `BaseUnit`: kg, m, s, A, K, mol, cd, rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BaseUnit {
    /// kilogram exponent
    pub kg: i32,
    /// metre exponent
    pub m: i32,
    /// second exponent
    pub s: i32,
    /// radian exponent
    pub rad: i32,
}

const fn bu(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit { kg, m, s, rad }
}

/// Every unit name an FMU may use, with its base units (names follow FMI/Modelica conventions).
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("1", bu(0, 0, 0, 0)),
    ("s", bu(0, 0, 1, 0)),
    ("m", bu(0, 1, 0, 0)),
    ("1/m", bu(0, -1, 0, 0)),
    ("m2", bu(0, 2, 0, 0)),
    ("kg", bu(1, 0, 0, 0)),
    ("kg.m2", bu(1, 2, 0, 0)),
    ("kg/m3", bu(1, -3, 0, 0)),
    ("rad", bu(0, 0, 0, 1)),
    ("rad/s", bu(0, 0, -1, 1)),
    ("m/s", bu(0, 1, -1, 0)),
    ("m/s2", bu(0, 1, -2, 0)),
    ("m/s3", bu(0, 1, -3, 0)),
    ("N", bu(1, 1, -2, 0)),
    ("N.m", bu(1, 2, -2, 0)),
    ("N/rad", bu(1, 1, -2, -1)),
    ("N/m", bu(1, 0, -2, 0)),
    ("N.s/m", bu(1, 0, -1, 0)),
    ("1/s", bu(0, 0, -1, 0)),
    ("s2/m", bu(0, -1, 2, 0)),
    ("rad.s2/m", bu(0, -1, 2, 1)),
    ("m.s", bu(0, 1, 1, 0)),
];

/// Base units of a unit name, if it is in [`UNITS`].
pub fn lookup(name: &str) -> Option<BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
}

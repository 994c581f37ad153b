//! FMU interface declarations and the artefacts derived from them.
//!
//! An FMU crate declares its variables once, as an enum of handles (see [`variables!`]) plus one
//! [`Variable`] per handle, and its parameters as tables over the fields of its parameter struct
//! (see [`param_table`] and [`param!`]: one entry per parameter, from which the variable, its
//! start value, the value→struct mapping and the range check derive). From that single
//! declaration this crate derives:
//! - the `modelDescription.xml` ([`xml::model_description`]), valid against the FMI 2.0 XSD;
//! - the GUID, a hash of the interface ([`guid::interface_guid`]), so a changed interface changes it;
//! - the `.fmu` archive layout ([`package::pack_fmu`]).
//!
//! The FMI 2.0 export layer (`fmi2` crate) derives the instance storage, start values and the
//! get/set dispatch from the same [`ModelInfo`].
#![deny(unsafe_code)]

pub mod guid;
pub mod info;
pub mod package;
pub mod param_table;
pub mod units;
pub mod variable;
pub mod xml;

pub use info::{DefaultExperiment, LogCategory, ModelInfo, ModelInfoError};
pub use param_table::{Param, ParamTable, ParamValue, ParameterError};
pub use variable::{Causality, Initial, ScalarType, Start, Variability, Variable};

/// Declares the variable handles of an FMU: a `#[repr(u32)]` enum whose discriminant is the
/// value reference, plus `ALL`, the handles in declaration order.
///
/// ```
/// model_description::variables! {
///     /// Variables of a demo model.
///     pub enum DemoVar { Speed, Gain }
/// }
/// assert_eq!(DemoVar::ALL.len(), 2);
/// assert_eq!(DemoVar::Gain.vr(), 1);
/// ```
#[macro_export]
macro_rules! variables {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($(#[$vmeta:meta])* $variant:ident),+ $(,)? }) => {
        $(#[$meta])*
        #[repr(u32)]
        #[allow(missing_docs)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name { $($(#[$vmeta])* $variant),+ }

        impl $name {
            /// Every handle, in declaration (= value reference) order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
            /// The FMI value reference of this variable.
            pub const fn vr(self) -> u32 { self as u32 }
        }

        impl From<$name> for u32 {
            fn from(v: $name) -> u32 { v as u32 }
        }
    };
}

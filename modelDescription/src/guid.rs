//! The GUID: a SHA-256 hash of the interface, formatted as an RFC 4122-shaped string.
//!
//! The hash covers the complete `modelDescription.xml` written with an empty GUID, so any change
//! to a name, type, causality, variability, start value, unit, range, description or capability
//! changes the GUID, and an FMU state or an importer built against another interface is rejected.

use sha2::{Digest, Sha256};

/// GUID of an interface whose XML (written with an empty GUID) is `xml_without_guid`.
pub fn guid_of(xml_without_guid: &str) -> String {
    let d = Sha256::digest(xml_without_guid.as_bytes());
    let h: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// GUID of a model interface.
pub fn interface_guid(info: &crate::ModelInfo) -> String {
    guid_of(&crate::xml::write(info, ""))
}

//! FMU variable declarations and modelDescription.xml generation.

//! VehiclePlant FMU.

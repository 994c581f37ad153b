//! PathController FMU: the paper's integrated path-following controller (not yet implemented).

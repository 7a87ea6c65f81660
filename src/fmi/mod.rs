//! The FMI 2.0 Co-Simulation boundary (being written).

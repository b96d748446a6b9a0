//! mimic co-simulation core.

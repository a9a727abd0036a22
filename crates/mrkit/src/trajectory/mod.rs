//! The `trajectory` domain of the core.

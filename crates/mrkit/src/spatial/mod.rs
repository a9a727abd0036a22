//! The `spatial` domain of the core.

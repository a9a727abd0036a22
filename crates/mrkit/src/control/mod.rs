//! The `control` domain of the core.

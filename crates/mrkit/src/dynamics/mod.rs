//! The `dynamics` domain of the core.

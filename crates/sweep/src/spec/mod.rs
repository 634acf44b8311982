//! Sweep specs (`sweeps/*.json`): parsing, validation and resolution.
//!
//! [`schema`] is the spec as written, [`grid`] its grids' values, `validate` the checks of
//! sections against the rest, `resolve` the resolution into a [`Sweep`], `classifier` the
//! classifier overrides and `fingerprint` the hash tying chunk files to their spec.

mod classifier;
mod fingerprint;
pub mod grid;
mod resolve;
pub mod schema;
mod validate;

pub use resolve::{Axis, Sweep, Variant, MAX_MODEL_AXES};
pub use schema::{
    AxisSpec, BoundarySpec, ContinuationSpec, Follow, Grid, IntegratorSpec, Kind, LyapunovSpec,
    SweepSpec, DEFAULT_CHUNK_SIZE,
};

#[cfg(test)]
mod tests;

//! `freeplay._native`: the Rust half of the `freeplay` Python package (`python/`).
//!
//! Every function calls the same library functions as the matching `freeplay` subcommand
//! and returns the same `Serialize` result type converted to Python objects
//! (`convert::to_python`), so the package and the CLI cannot drift. Each computation runs
//! with the GIL released and inside a panic guard (`guard::compute`): a Rust panic is a
//! `freeplay.FreeplayError`, never an abort of the interpreter.

mod args;
mod boundary;
mod cache;
mod classify;
mod continuation;
mod convert;
mod dataset;
mod error;
mod guard;
mod model;
mod simulate;
mod sweep;
mod table;

use pyo3::prelude::*;

/// The module `freeplay._native`; the public names are re-exported by `freeplay`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(guard::test_panic, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::part_files, m)?)?;
    m.add_function(wrap_pyfunction!(classify::classify, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

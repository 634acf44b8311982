//! Where the tables of a sweep dataset are: the part files that `freeplay.read` opens
//! with pyarrow (the names and their order are the sweep dataset module's).

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::error::Error;
use crate::guard::compute;

/// The tables of a dataset directory.
const TABLES: [&str; 4] = ["map", "bifurcation", "branches", "boundaries"];

/// The part files of `DIR/<table>/` (`table` one of "map", "bifurcation", "branches",
/// "boundaries") in part order, the order in which the CLI reads the rows.
#[pyfunction]
pub fn part_files(py: Python<'_>, dir: PathBuf, table: String) -> PyResult<Vec<PathBuf>> {
    compute(py, || {
        if !TABLES.contains(&table.as_str()) {
            return Err(Error::argument(
                "table",
                format!("expected one of {TABLES:?}, got {table:?}"),
            ));
        }
        freeplay_sweep::dataset::part_files(&dir, &table).map_err(|e| {
            if e.is_input() {
                Error::input(None, e.to_string())
            } else {
                Error::Runtime(e.to_string())
            }
        })
    })
}

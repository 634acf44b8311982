//! The dataset: the one owner of every Parquet file freeplay writes or reads.
//!
//! # Layout of an output directory `DIR`
//! - `DIR/map/part-NNNNN.parquet`: one row per grid point ([`MapRow`]);
//! - `DIR/bifurcation/part-NNNNN.parquet` (bifurcation sweeps): one row per α at α̇ = 0
//!   after the transient ([`BifurcationRow`]);
//! - `DIR/branches/part-NNNNN.parquet`: one row per point of continued limit-cycle branch
//!   NNNNN ([`BranchRow`]);
//! - `DIR/boundaries/part-NNNNN.parquet`: one row per point of continued stability
//!   boundary NNNNN ([`BoundaryRow`], `freeplay boundary --output DIR`, or entry NNNNN of
//!   a spec's `boundaries`, staged and moved in as the branches);
//! - `DIR/_SUCCESS` once every table is complete: every chunk of the sweep on disk and
//!   verified ([`verify_part`]), and the branches of a spec's `continuation` moved in
//!   from their staging directory `DIR/.continuation-<pid>.tmp/` ([`staging_dir`]);
//! - a run file `RUN.parquet` of `freeplay simulate --output`: one row per sample
//!   ([`RunSample`]).
//!
//! Every part file carries the key–value metadata of [`keys`] (the program version, the
//! resolved spec and model, the spec's fingerprint, the chunk number, the counts, the
//! model-field axes). A file is written to `.NAME.<pid>.tmp` in its directory, fsynced,
//! renamed to its final name and the directory fsynced: a reader, `--resume` or
//! `--status` never sees a partial file under a `.parquet` name, and the listing skips
//! the temporary names ([`part_files`]).
//!
//! # One row type per table
//! Each table is a row type implementing [`Record`]: its [`Record::columns`] list (name,
//! Parquet type, nullability, and the function that takes the value out of a row) is the
//! only statement of the schema. The Parquet message, the writer ([`write_part`],
//! [`write_file`]) and the reader ([`read_table`], [`read_file`], by column name) follow
//! from it. The sweep engine, `--status`, `--compare`, `freeplay continue`, `simulate
//! --output`, the plot crate and the tests all read and write through these types.
//!
//! # Adding a column: one edit, in the table's file
//! Say every map row should also record the number of Poincaré points, `section_points`
//! (`INT64`, null when the point failed). In `dataset/map.rs`:
//!
//! ```text
//! pub struct MapRow {
//!     …
//!     /// Section points after the transient.
//!     pub section_points: Option<i64>,            // 1. the field
//! }
//!
//! // 2. in `impl Record for MapRow`, `columns`, where the column should go:
//! Column::optional("section_points", Int64, |r: &MapRow| Value::Int64(r.section_points)),
//!
//! // 3. in `from_fields`:
//!     section_points: row.i64("section_points")?,
//! ```
//!
//! Then fill the field where rows are made (the engine's point, `engine/point.rs`). The
//! writer, the readers, `--status`, `--compare` and the figures need no change; an older
//! file without the column reads as `None`. The schema test in `tests/tests/sweep.rs`
//! lists the columns a user sees and is updated with them (it is the published schema).
//!
//! The sweep engine's chunk writing, `--status` and the resume scan are in `dataset/scan.rs` and
//! `crate::engine`; every file operation they do is one of this module's.

mod bifurcation;
mod boundaries;
mod branches;
mod column;
mod file;
pub mod keys;
mod map;
mod run;
pub(crate) mod scan;
pub use scan::{
    boundaries_state, branches_state, remove_stale_staging, stage_table, staging_dir, staging_dirs,
    Branches,
};
mod table;
mod verify;

pub use bifurcation::BifurcationRow;
pub use boundaries::{boundary_metadata, next_curve, read_boundaries, write_boundary, BoundaryRow};
pub use branches::{next_branch, write_branch, write_branch_with, BranchMetadata, BranchRow};
pub use column::{Column, ColumnType, Fields, Getter, Value};
pub use file::{is_stale_temp, process_alive, read_footer, sync_dir, temp_pid, write_atomic};
pub use map::{read_failed, Counts, FailedPoint, MapRow, Status};
pub use run::{
    flap_run_rows, read_flap_run, read_run, write_flap_run_with, write_run, write_run_with,
    FlapRunSample, RunMetadata, RunSample,
};
pub use table::{
    axes_of, part_files, part_number, part_numbers, part_path, read_file, read_table,
    temp_part_number, write_file, write_part, Record, Shape, Table,
};
pub use verify::{verify_boundary, verify_branch, verify_part, Verified};

/// The map table (`DIR/map/`).
pub type MapTable = Table<MapRow>;

/// The bifurcation table (`DIR/bifurcation/`).
pub type BifurcationTable = Table<BifurcationRow>;

/// Read `DIR/map/part-*.parquet`.
pub fn read_map(dir: &std::path::Path) -> Result<MapTable, crate::SweepError> {
    read_table(dir)
}

/// Read `DIR/bifurcation/part-*.parquet`.
pub fn read_bifurcation(dir: &std::path::Path) -> Result<BifurcationTable, crate::SweepError> {
    read_table(dir)
}

/// Read every branch of `DIR/branches/`, in part order. Each must be of one model: the
/// map's (its chunks' `freeplay.model`) when `DIR` has a map, else the first branch's;
/// a branch of another model, or whose rows are of another branch number, is refused
/// ([`verify_branch`]).
pub fn read_branches(dir: &std::path::Path) -> Result<Vec<Table<BranchRow>>, crate::SweepError> {
    let map_model = part_numbers(dir, MapRow::TABLE)?.into_iter().find_map(|n| {
        let (kv, _) = read_footer(&part_path(dir, MapRow::TABLE, n)).ok()?;
        model_of(&kv)
    });
    read_branches_of(dir, map_model.as_ref())
}

/// The model recorded in a file's metadata (`freeplay.model`), as a JSON value.
pub fn model_of(
    metadata: &std::collections::BTreeMap<String, String>,
) -> Option<serde_json::Value> {
    metadata
        .get(keys::MODEL)
        .and_then(|t| serde_json::from_str(t).ok())
}

/// Read every branch of `DIR/branches/`, in part order, each verified to be of `model`
/// (when `None`, of the first branch's model).
pub fn read_branches_of(
    dir: &std::path::Path,
    model: Option<&serde_json::Value>,
) -> Result<Vec<Table<BranchRow>>, crate::SweepError> {
    let tables: Vec<Table<BranchRow>> = part_files(dir, BranchRow::TABLE)?
        .iter()
        .map(|p| read_file(p))
        .collect::<Result<_, _>>()?;
    let first = tables.first().and_then(|t| model_of(&t.metadata));
    let model = model.or(first.as_ref());
    for n in part_numbers(dir, BranchRow::TABLE)? {
        verify_branch(&part_path(dir, BranchRow::TABLE, n), n, model)
            .map_err(crate::SweepError::DamagedBranch)?;
    }
    Ok(tables)
}

#[cfg(test)]
mod tests;

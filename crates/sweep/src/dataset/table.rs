//! A table of a dataset: a directory `DIR/<table>/` of part files `part-NNNNN.parquet`,
//! one row type per table ([`Record`]) from which its columns, writer and reader follow.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use parquet::file::reader::FileReader;

use super::column::{Column, Fields};
use super::file::{key_values, open, parquet_error, write_parquet};
use super::keys;
use crate::error::SweepError;

/// What varies between datasets of one table: the model-field axes (one `DOUBLE` column
/// each, named by its path, after `a0_ratio`) and whether the map table has the
/// bifurcation kind's `branch` column.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Shape {
    /// The model-field axes' paths, in the spec's order.
    pub axes: Vec<String>,
    /// The map table of a bifurcation sweep: a `branch` column.
    pub with_branch: bool,
    /// The map table of a model with several nonlinearities or one off pitch: one
    /// `amplitude_ratio_<dof>` column per nonlinear DOF (`pitch`, `flap`), in the model's
    /// order; empty for a pitch-only model (whose table is as before).
    pub amplitude_dofs: Vec<String>,
}

/// The prefix of a map table's per-DOF amplitude columns ([`Shape::amplitude_dofs`]).
pub const AMPLITUDE_PREFIX: &str = "amplitude_ratio_";

/// A row type of one table: its columns, in file order, and how a read row becomes one.
///
/// The column list is the single statement of the table's schema: the Parquet message,
/// the writer and the column names the reader asks for are all taken from it.
pub trait Record: Sized {
    /// The table's directory under `DIR` (and its Parquet message name).
    const TABLE: &'static str;

    /// The columns of a file of this table with `shape`, in order.
    fn columns(shape: &Shape) -> Vec<Column<Self>>;

    /// One row back from a read file's fields (by column name).
    fn from_fields(fields: &Fields<'_>, shape: &Shape) -> Result<Self, SweepError>;
}

/// One table of a dataset directory: its rows and the first part file's metadata.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table<R> {
    /// The first part file's key–value metadata (the keys of [`keys`]).
    pub metadata: BTreeMap<String, String>,
    /// The model-field axes (their column names, [`keys::AXES`]): each row's
    /// `parameters` in this order; empty for a velocity × α₀/s dataset.
    pub axes: Vec<String>,
    /// Every row of every part file, in part order.
    pub rows: Vec<R>,
}

/// `DIR/<table>/part-NNNNN.parquet`.
pub fn part_path(dir: &Path, table: &str, part: usize) -> PathBuf {
    dir.join(table).join(format!("part-{part:05}.parquet"))
}

/// The part number of a `part-NNNNN.parquet` file name.
pub fn part_number(name: &str) -> Option<usize> {
    name.strip_prefix("part-")?
        .strip_suffix(".parquet")?
        .parse()
        .ok()
}

/// The part number of a temporary part file `.part-NNNNN.parquet.<pid>.tmp`.
pub fn temp_part_number(name: &str) -> Option<usize> {
    let (part, _) = name.strip_prefix('.')?.split_once(".parquet.")?;
    part_number(&format!("{part}.parquet"))
}

/// The part numbers present in `DIR/<table>/` (none when the directory does not exist).
pub fn part_numbers(dir: &Path, table: &str) -> Result<Vec<usize>, SweepError> {
    let sub = dir.join(table);
    let entries = match std::fs::read_dir(&sub) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(SweepError::io(format!("reading {}", sub.display()), e)),
    };
    let mut numbers: Vec<usize> = entries
        .flatten()
        .filter_map(|e| part_number(e.file_name().to_str()?))
        .collect();
    numbers.sort_unstable();
    Ok(numbers)
}

/// The `part-*.parquet` files of `DIR/<table>/`, sorted (temporary names skipped); an error
/// naming the directory when there are none.
pub fn part_files(dir: &Path, table: &str) -> Result<Vec<PathBuf>, SweepError> {
    let sub = dir.join(table);
    let entries = std::fs::read_dir(&sub).map_err(|e| SweepError::NotADataset {
        path: sub.clone(),
        problem: format!("{e} (is {} a sweep output directory?)", dir.display()),
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| part_number(n).is_some())
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(SweepError::NotADataset {
            path: sub,
            problem: format!(
                "no part-*.parquet files (is {} a sweep output directory?)",
                dir.display()
            ),
        });
    }
    Ok(files)
}

/// Write `rows` to the file `path` of table `R` atomically, with `metadata`.
pub fn write_file<R: Record>(
    path: &Path,
    rows: &[R],
    shape: &Shape,
    metadata: &[(String, String)],
) -> Result<(), SweepError> {
    write_parquet(path, R::TABLE, &R::columns(shape), rows, metadata)
}

/// Write `rows` as part `part` of table `R` of dataset `dir` (`DIR/<table>/part-NNNNN.parquet`)
/// atomically. The table directory must exist.
pub fn write_part<R: Record>(
    dir: &Path,
    part: usize,
    rows: &[R],
    shape: &Shape,
    metadata: &[(String, String)],
) -> Result<PathBuf, SweepError> {
    let path = part_path(dir, R::TABLE, part);
    write_file(&path, rows, shape, metadata)?;
    Ok(path)
}

/// The model-field axes recorded in a file's metadata ([`keys::AXES`]).
pub fn axes_of(
    metadata: &BTreeMap<String, String>,
    path: &Path,
) -> Result<Vec<String>, SweepError> {
    match metadata.get(keys::AXES) {
        None => Ok(Vec::new()),
        Some(text) => serde_json::from_str(text).map_err(|e| SweepError::NotADataset {
            path: path.to_path_buf(),
            problem: format!("metadata {}: {e}", keys::AXES),
        }),
    }
}

/// One file of table `R`: its metadata and rows (read by column name, so a reader never
/// depends on the column order).
pub fn read_file<R: Record>(path: &Path) -> Result<Table<R>, SweepError> {
    let reader = open(path)?;
    let context = format!("reading {}", path.display());
    let parquet = parquet_error(&context);
    let metadata = key_values(&reader);
    let axes = axes_of(&metadata, path)?;
    let with_branch = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .any(|c| c.name() == "branch");
    let amplitude_dofs = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .filter_map(|c| c.name().strip_prefix(AMPLITUDE_PREFIX).map(String::from))
        .collect();
    let shape = Shape {
        axes: axes.clone(),
        with_branch,
        amplitude_dofs,
    };
    let mut rows = Vec::new();
    for record in reader.get_row_iter(None).map_err(&parquet)? {
        let record = record.map_err(&parquet)?;
        let fields = Fields {
            fields: record
                .get_column_iter()
                .map(|(k, v)| (k.as_str(), v))
                .collect(),
            file: path,
        };
        rows.push(R::from_fields(&fields, &shape)?);
    }
    Ok(Table {
        metadata,
        axes,
        rows,
    })
}

/// Every part file of table `R` of dataset `dir`, in part order; all must have the same
/// axes.
pub fn read_table<R: Record>(dir: &Path) -> Result<Table<R>, SweepError> {
    let mut table = Table {
        metadata: BTreeMap::new(),
        axes: Vec::new(),
        rows: Vec::new(),
    };
    for (i, path) in part_files(dir, R::TABLE)?.iter().enumerate() {
        let part = read_file::<R>(path)?;
        if i == 0 {
            table.metadata = part.metadata;
            table.axes = part.axes;
        } else if part.axes != table.axes {
            return Err(SweepError::NotADataset {
                path: path.clone(),
                problem: format!(
                    "axes {:?}, the first part file has {:?}",
                    part.axes, table.axes
                ),
            });
        }
        table.rows.extend(part.rows);
    }
    Ok(table)
}

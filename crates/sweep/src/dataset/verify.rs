//! Verifying one part file of a sweep's dataset: the one check behind `--finalize`,
//! `--resume` and `--status` (and the readers that refuse damaged data).
//!
//! A part file `DIR/<table>/part-NNNNN.parquet` is chunk NNNNN of the sweep when
//! - it is of this sweep: its `freeplay.fingerprint` is the sweep's (else the directory
//!   holds another sweep: an input error, nothing is computed over it) and NNNNN is one
//!   of the sweep's chunk numbers;
//! - its identity is its name: its `freeplay.chunk` is NNNNN, and its rows are exactly
//!   the chunk's grid points (the map table: one row per point, in the chunk's task order,
//!   so none is missing and none is there twice; the bifurcation table: every row at one
//!   of the chunk's points);
//! - its content is whole: the columns and Parquet types of the table's schema for this
//!   sweep (no column missing, none added, none of another type), every row decodable,
//!   and the class counts of its rows equal to its `freeplay.counts`.
//!
//! Anything else is *damaged*: `--status` reports it, `--finalize` refuses to write
//! `_SUCCESS` (exit 3), `--resume` computes the chunk again.

use std::path::Path;

use parquet::file::reader::FileReader;
use parquet::schema::parser::parse_message_type;
use parquet::schema::types::SchemaDescriptor;

use super::bifurcation::BifurcationRow;
use super::column::message_type;
use super::file::open;
use super::keys;
use super::map::{Counts, FailedPoint, MapRow, Status};
use super::table::{read_file, Record, Shape};
use crate::error::SweepError;
use crate::plan::{Branch, Chunk};
use crate::spec::{Kind, Sweep};

/// A verified chunk file: the counts of its rows (the map table's; empty for the others)
/// and its failed rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Verified {
    /// Rows per class and failed rows.
    pub counts: Counts,
    /// The `status = "failed"` rows, in row order.
    pub failed: Vec<FailedPoint>,
}

/// The grid value of one point: the axes' values, velocity, α₀/s (bits) and the branch.
type GridKey = (Vec<u64>, u64, u64, Option<Branch>);

fn grid_key(parameters: &[f64], velocity: f64, a0_ratio: f64, branch: Option<Branch>) -> GridKey {
    (
        parameters.iter().map(|p| p.to_bits()).collect(),
        velocity.to_bits(),
        a0_ratio.to_bits(),
        branch,
    )
}

fn describe(key: &GridKey) -> String {
    let params: String = key
        .0
        .iter()
        .map(|p| format!(", {}", f64::from_bits(*p)))
        .collect();
    let branch = key
        .3
        .map_or(String::new(), |b| format!(", branch {}", b.as_str()));
    format!(
        "U = {} m/s, a0/s = {}{params}{branch}",
        f64::from_bits(key.1),
        f64::from_bits(key.2)
    )
}

/// The grid points of `chunk`, in row order (the map table's rows).
fn chunk_points(sweep: &Sweep, chunk: &Chunk) -> Vec<GridKey> {
    let bifurcation = sweep.spec.kind == Kind::Bifurcation;
    chunk
        .tasks
        .iter()
        .flat_map(|task| {
            task.points.iter().map(move |p| {
                grid_key(
                    &sweep.variants[p.variant].values,
                    sweep.velocities[p.velocity],
                    sweep.a0_ratios[p.a0],
                    bifurcation.then_some(task.branch),
                )
            })
        })
        .collect()
}

/// The table's columns for `sweep` as the file's leaves would be: path, physical type,
/// definition and repetition levels.
fn leaves(schema: &SchemaDescriptor) -> Vec<(String, String, i16, i16)> {
    schema
        .columns()
        .iter()
        .map(|c| {
            (
                c.path().string(),
                format!("{:?}", c.physical_type()),
                c.max_def_level(),
                c.max_rep_level(),
            )
        })
        .collect()
}

/// Whether the file's schema is the table's for this sweep; the first difference.
fn check_schema<R: Record>(file: &SchemaDescriptor, shape: &Shape) -> Result<(), String> {
    let message = message_type(R::TABLE, &R::columns(shape));
    let expected = parse_message_type(&message).map_err(|e| format!("schema: {e}"))?;
    let expected = leaves(&SchemaDescriptor::new(std::sync::Arc::new(expected)));
    let found = leaves(file);
    for e in &expected {
        match found.iter().find(|f| f.0 == e.0) {
            None => return Err(format!("column `{}` is missing", e.0)),
            Some(f) if f != e => {
                return Err(format!(
                    "column `{}` is {} (levels {}, {}), the schema's is {} (levels {}, {})",
                    e.0, f.1, f.2, f.3, e.1, e.2, e.3
                ))
            }
            Some(_) => {}
        }
    }
    if let Some(extra) = found.iter().find(|f| !expected.iter().any(|e| e.0 == f.0)) {
        return Err(format!("column `{}` is not in the schema", extra.0));
    }
    Ok(())
}

/// Verify the part file `path` of `table` as chunk `number` of `sweep` (`all` its
/// chunks). `Ok(Ok(_))`: valid; `Ok(Err(why))`: damaged; `Err`: the file is of another
/// sweep ([`SweepError::ForeignChunks`]).
pub fn verify_part(
    path: &Path,
    table: &str,
    number: usize,
    sweep: &Sweep,
    all: &[Chunk],
) -> Result<Result<Verified, String>, SweepError> {
    let reader = match open(path) {
        Ok(r) => r,
        Err(e) => return Ok(Err(e.to_string())),
    };
    let kv = super::file::key_values(&reader);
    let fp = kv.get(keys::FINGERPRINT).map(String::as_str);
    let foreign = |why: String| SweepError::ForeignChunks {
        dir: path
            .parent()
            .and_then(Path::parent)
            .unwrap_or(Path::new("."))
            .to_path_buf(),
        file: path.to_path_buf(),
        why,
    };
    if fp != Some(sweep.fingerprint.as_str()) {
        return Err(foreign(format!(
            "spec fingerprint {} ≠ {}",
            fp.unwrap_or("none"),
            sweep.fingerprint
        )));
    }
    let Some(chunk) = all.get(number) else {
        return Err(foreign(format!(
            "chunk {number} beyond the sweep's {}",
            all.len()
        )));
    };
    let named = kv.get(keys::CHUNK).map(String::as_str);
    if named != Some(number.to_string().as_str()) {
        return Ok(Err(format!(
            "its metadata names chunk {}, its file name chunk {number}",
            named.unwrap_or("none")
        )));
    }
    let Some(claimed) = kv.get(keys::COUNTS).and_then(|c| Counts::from_json(c)) else {
        return Ok(Err("no counts in its metadata".into()));
    };
    let shape = Shape {
        axes: sweep.axes.iter().map(|a| a.path.clone()).collect(),
        with_branch: sweep.spec.kind == Kind::Bifurcation,
        amplitude_dofs: sweep.amplitude_dofs(),
    };
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    drop(reader);
    let points = chunk_points(sweep, chunk);
    if table == MapRow::TABLE {
        // A flap model's chunk written before the per-DOF amplitude columns existed (the
        // same rows without them) stays valid: old datasets resume, compare and plot.
        let before = Shape {
            amplitude_dofs: Vec::new(),
            ..shape.clone()
        };
        if let Err(why) = check_schema::<MapRow>(&schema, &shape) {
            if shape.amplitude_dofs.is_empty() || check_schema::<MapRow>(&schema, &before).is_err()
            {
                return Ok(Err(why));
            }
        }
        let rows = match read_file::<MapRow>(path) {
            Ok(t) => t.rows,
            Err(e) => return Ok(Err(e.to_string())),
        };
        Ok(verify_map_rows(&rows, &points, &claimed))
    } else if table == BifurcationRow::TABLE {
        if let Err(why) = check_schema::<BifurcationRow>(&schema, &shape) {
            return Ok(Err(why));
        }
        let rows = match read_file::<BifurcationRow>(path) {
            Ok(t) => t.rows,
            Err(e) => return Ok(Err(e.to_string())),
        };
        let stray = rows.iter().enumerate().find_map(|(i, r)| {
            let key = grid_key(&r.parameters, r.velocity, r.a0_ratio, Some(r.branch));
            (!points.contains(&key)).then_some((i, key))
        });
        Ok(match stray {
            Some((i, key)) => Err(format!(
                "row {i} ({}) is not a grid point of the chunk",
                describe(&key)
            )),
            None => Ok(Verified {
                counts: claimed,
                failed: Vec::new(),
            }),
        })
    } else {
        Ok(Err(format!("`{table}` is not a table of a sweep's chunks")))
    }
}

/// The map rows of a chunk against its points (in order) and its claimed counts.
fn verify_map_rows(
    rows: &[MapRow],
    points: &[GridKey],
    claimed: &Counts,
) -> Result<Verified, String> {
    if rows.len() != points.len() {
        return Err(format!(
            "{} rows in its row groups, the chunk has {} points",
            rows.len(),
            points.len()
        ));
    }
    for (i, (row, point)) in rows.iter().zip(points).enumerate() {
        let key = grid_key(&row.parameters, row.velocity, row.a0_ratio, row.branch);
        if &key != point {
            let twice = rows[..i]
                .iter()
                .any(|r| grid_key(&r.parameters, r.velocity, r.a0_ratio, r.branch) == key);
            let what = if twice {
                "twice"
            } else if points.contains(&key) {
                "out of the chunk's order"
            } else {
                "not a grid point of the chunk"
            };
            return Err(format!(
                "row {i} ({}) is {what}; the chunk's point {i} is {}",
                describe(&key),
                describe(point)
            ));
        }
    }
    let mut counts = Counts::default();
    for row in rows {
        counts.add(row);
    }
    if &counts != claimed {
        return Err(format!("its rows count {counts}, its metadata {claimed}"));
    }
    Ok(Verified {
        counts,
        failed: rows
            .iter()
            .filter(|r| r.status == Status::Failed)
            .map(FailedPoint::from)
            .collect(),
    })
}

/// Verify the branch file `path` (branch `number` of `DIR/branches/`): decodable, every
/// row of branch `number`, at least one row, and, when `model` is given, continued on
/// that model (its `freeplay.model`, compared as JSON values). `Err(why)`: damaged or
/// foreign.
pub fn verify_branch(
    path: &Path,
    number: usize,
    model: Option<&serde_json::Value>,
) -> Result<(), String> {
    let table = read_file::<super::branches::BranchRow>(path).map_err(|e| e.to_string())?;
    if table.rows.is_empty() {
        return Err(format!("{}: no rows", path.display()));
    }
    if let Some(r) = table.rows.iter().find(|r| r.branch != number as i64) {
        return Err(format!(
            "{}: a row of branch {}, the file is branch {number}",
            path.display(),
            r.branch
        ));
    }
    if let Some(model) = model {
        same_model(path, &table.metadata, model)?;
    }
    Ok(())
}

/// `Err(why)` unless the file at `path`, with `metadata`, was computed on `model` (its
/// `freeplay.model`, compared as JSON values).
fn same_model(
    path: &Path,
    metadata: &std::collections::BTreeMap<String, String>,
    model: &serde_json::Value,
) -> Result<(), String> {
    let theirs = metadata
        .get(keys::MODEL)
        .and_then(|m| serde_json::from_str::<serde_json::Value>(m).ok());
    if theirs.as_ref() != Some(model) {
        return Err(format!(
            "{}: continued on another model than the dataset's (its {} differs)",
            path.display(),
            keys::MODEL
        ));
    }
    Ok(())
}

/// Check the boundary part file at `path`: readable, at least one row, every row of curve
/// `number`, of the bifurcation `kind` over `parameter_path`, continued on `model`.
/// `Err(why)`: damaged or foreign.
pub fn verify_boundary(
    path: &Path,
    number: usize,
    kind: &str,
    parameter_path: &str,
    model: &serde_json::Value,
) -> Result<(), String> {
    let table = read_file::<super::boundaries::BoundaryRow>(path).map_err(|e| e.to_string())?;
    if table.rows.is_empty() {
        return Err(format!("{}: no rows", path.display()));
    }
    if let Some(r) = table
        .rows
        .iter()
        .find(|r| r.curve != number as i64 || r.kind != kind || r.parameter_path != parameter_path)
    {
        return Err(format!(
            "{}: a row of curve {} ({} over {}), the spec's boundaries[{number}] is {kind} over {parameter_path}",
            path.display(),
            r.curve,
            r.kind,
            r.parameter_path
        ));
    }
    same_model(path, &table.metadata, model)
}

//! The boundary table `DIR/boundaries/`: one part file per continued stability boundary
//! (`freeplay boundary --output DIR`), one row per point of the curve.

use std::path::{Path, PathBuf};

use freeplay_core::continuation::boundary::BoundaryCurve;

use super::column::{Column, ColumnType, Fields, Value};
use super::keys;
use super::table::{part_files, part_numbers, read_file, write_part, Record, Shape, Table};
use crate::error::SweepError;

/// One point of a stability boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryRow {
    /// The curve number: the NNNNN of its file.
    pub curve: i64,
    /// Index along the curve from the located bifurcation, negative on the backward side.
    pub point: i64,
    /// The bifurcation followed (`fold`, …).
    pub kind: String,
    /// The parameter's dotted path (`structure.pitch_stiffness`).
    pub parameter_path: String,
    /// The parameter's value, in the field's units.
    pub parameter: f64,
    /// Airspeed, m/s.
    pub velocity: f64,
    /// Period of the bifurcating orbit, s.
    pub period: f64,
    /// Its frequency, Hz.
    pub frequency_hz: f64,
    /// Its max |α| / s.
    pub pitch_amplitude_ratio: f64,
    /// Its region signature, e.g. `U G L G`.
    pub signature: String,
    /// The defining condition's test function (0 on the curve, to the corrector's
    /// tolerance).
    pub test_function: f64,
    /// The orbit's start state (a pitch maximum), in the state order of `model --export`.
    pub state: Vec<f64>,
}

impl BoundaryRow {
    /// The rows of `curve`, numbered `number`.
    pub fn of(number: u32, curve: &BoundaryCurve) -> Vec<BoundaryRow> {
        curve
            .points
            .iter()
            .map(|p| BoundaryRow {
                curve: i64::from(number),
                point: p.point,
                kind: curve.kind.name().to_string(),
                parameter_path: curve.parameter_path.clone(),
                parameter: p.parameter,
                velocity: p.summary.velocity,
                period: p.summary.period,
                frequency_hz: p.summary.frequency_hz,
                pitch_amplitude_ratio: p.summary.pitch_amplitude_ratio,
                signature: p.summary.signature.clone(),
                test_function: p.test_function,
                state: p.summary.state.clone(),
            })
            .collect()
    }
}

impl Record for BoundaryRow {
    const TABLE: &'static str = "boundaries";

    fn columns(_: &Shape) -> Vec<Column<BoundaryRow>> {
        use ColumnType::{DoubleList, Int64, Utf8};
        let text = |name: &str, g: fn(&BoundaryRow) -> String| {
            Column::required(name, Utf8, move |r: &BoundaryRow| Value::Utf8(Some(g(r))))
        };
        vec![
            Column::required("curve", Int64, |r: &BoundaryRow| {
                Value::Int64(Some(r.curve))
            }),
            Column::required("point", Int64, |r: &BoundaryRow| {
                Value::Int64(Some(r.point))
            }),
            text("kind", |r| r.kind.clone()),
            text("parameter_path", |r| r.parameter_path.clone()),
            Column::double("parameter", |r: &BoundaryRow| r.parameter),
            Column::double("velocity", |r: &BoundaryRow| r.velocity),
            Column::double("period", |r: &BoundaryRow| r.period),
            Column::double("frequency_hz", |r: &BoundaryRow| r.frequency_hz),
            Column::double("pitch_amplitude_ratio", |r: &BoundaryRow| {
                r.pitch_amplitude_ratio
            }),
            text("signature", |r| r.signature.clone()),
            Column::double("test_function", |r: &BoundaryRow| r.test_function),
            Column::required("state", DoubleList, |r: &BoundaryRow| {
                Value::DoubleList(r.state.clone())
            }),
        ]
    }

    fn from_fields(row: &Fields<'_>, _: &Shape) -> Result<BoundaryRow, SweepError> {
        Ok(BoundaryRow {
            curve: row.required_i64("curve")?,
            point: row.required_i64("point")?,
            kind: row.required_str("kind")?,
            parameter_path: row.required_str("parameter_path")?,
            parameter: row.required_f64("parameter")?,
            velocity: row.required_f64("velocity")?,
            period: row.required_f64("period")?,
            frequency_hz: row.required_f64("frequency_hz")?,
            pitch_amplitude_ratio: row.required_f64("pitch_amplitude_ratio")?,
            signature: row.required_str("signature")?,
            test_function: row.required_f64("test_function")?,
            state: row.double_list("state")?,
        })
    }
}

/// Read every curve of `DIR/boundaries/` (one table per part file, in part order); an
/// error naming the directory when it has none.
pub fn read_boundaries(dir: &Path) -> Result<Vec<Table<BoundaryRow>>, SweepError> {
    part_files(dir, BoundaryRow::TABLE)?
        .iter()
        .map(|p| read_file(p))
        .collect()
}

/// The number after the highest curve already in `DIR/boundaries/` (0 when none); an
/// input error when it would not fit in a `u32`.
pub fn next_curve(dir: &Path) -> Result<u32, SweepError> {
    let Some(highest) = part_numbers(dir, BoundaryRow::TABLE)?.into_iter().max() else {
        return Ok(0);
    };
    u32::try_from(highest)
        .ok()
        .and_then(|n| n.checked_add(1))
        .ok_or_else(|| SweepError::NoNextBranch {
            table: dir.join(BoundaryRow::TABLE),
            highest,
        })
}

/// A boundary file's key–value metadata: the version, the model (`model_json`) and the
/// curve's summary (`summary_json`, [`crate::boundary::summary_json`]).
pub fn boundary_metadata(model_json: &str, summary_json: &str) -> Vec<(String, String)> {
    vec![
        (keys::VERSION.to_string(), crate::VERSION.to_string()),
        (keys::MODEL.to_string(), model_json.to_string()),
        (keys::BOUNDARY.to_string(), summary_json.to_string()),
    ]
}

/// Write `curve` to `DIR/boundaries/part-NNNNN.parquet` (`NNNNN` = `number`) atomically,
/// with the model (`model_json`), the curve's summary (`summary_json`: its codim-2 points
/// and stops) and the version as metadata; creates the directories. Returns the path.
pub fn write_boundary(
    dir: &Path,
    number: u32,
    curve: &BoundaryCurve,
    model_json: &str,
    summary_json: &str,
) -> Result<PathBuf, SweepError> {
    let table = dir.join(BoundaryRow::TABLE);
    std::fs::create_dir_all(&table)
        .map_err(|e| SweepError::io(format!("creating {}", table.display()), e))?;
    let metadata = boundary_metadata(model_json, summary_json);
    let rows = BoundaryRow::of(number, curve);
    write_part(dir, number as usize, &rows, &Shape::default(), &metadata)
}

//! The map table `DIR/map/`: one row per grid point.

use std::collections::BTreeMap;
use std::path::Path;

use freeplay_classify::ResponseClass;

use super::column::{Column, ColumnType, Fields, Value};
use super::table::{read_file, Record, Shape, AMPLITUDE_PREFIX};
use crate::error::SweepError;
use crate::plan::Branch;

/// Whether a point's response was computed and classified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Classified.
    Ok,
    /// Failed: integration error, NaN, panic, or no class (see `error`).
    Failed,
}

impl Status {
    /// `"ok"` or `"failed"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// One grid point of `DIR/map/`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRow {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// α₀/s.
    pub a0_ratio: f64,
    /// The value of each model-field axis, in the spec's order (one column each, named by
    /// its path; empty without axes).
    pub parameters: Vec<f64>,
    /// Bifurcation kind only: `none`, `up` or `down`.
    pub branch: Option<Branch>,
    /// The class (`None` when failed).
    pub class: Option<ResponseClass>,
    /// Period n of a periodic orbit.
    pub period: Option<i32>,
    /// max |α|/s after the transient.
    pub pitch_amplitude_ratio: Option<f64>,
    /// Each nonlinear DOF's `max |x|` after the transient over that DOF's own half-gap
    /// (column `amplitude_ratio_<dof>`, [`Shape::amplitude_dofs`]'s order; `None` when
    /// failed): only for a model with several nonlinearities or one off pitch, else empty.
    pub amplitude_ratios: Vec<Option<f64>>,
    /// Dominant frequency, Hz (`None` at rest or diverged).
    pub frequency_hz: Option<f64>,
    /// Largest Lyapunov exponent, 1/s, when the classifier estimated it.
    pub largest_lyapunov: Option<f64>,
    /// `ok` or `failed`.
    pub status: Status,
    /// Why it failed.
    pub error: Option<String>,
    /// Integrator steps.
    pub steps: Option<i64>,
    /// Freeplay boundary crossings.
    pub switches: Option<i64>,
    /// The classifier's reason for the class.
    pub note: Option<String>,
    /// Wall time of this point, s: the only column that differs between runs.
    pub elapsed_s: f64,
}

impl MapRow {
    /// A point at `(velocity, a0_ratio)` with the axes' `parameters` and nothing measured,
    /// marked [`Status::Failed`] until a result fills it in (how the sweep's runner starts
    /// every row; a caller sets the fields it has with struct-update syntax).
    pub fn failed(velocity: f64, a0_ratio: f64, parameters: Vec<f64>) -> MapRow {
        MapRow {
            velocity,
            a0_ratio,
            parameters,
            branch: None,
            class: None,
            period: None,
            pitch_amplitude_ratio: None,
            amplitude_ratios: Vec::new(),
            frequency_hz: None,
            largest_lyapunov: None,
            status: Status::Failed,
            error: None,
            steps: None,
            switches: None,
            note: None,
            elapsed_s: 0.0,
        }
    }
}

/// One `DOUBLE` column per model-field axis: the `i`-th parameter of every row.
pub(crate) fn axis_columns<R: 'static>(
    shape: &Shape,
    parameters: fn(&R) -> &[f64],
) -> impl Iterator<Item = Column<R>> + '_ {
    shape.axes.iter().enumerate().map(move |(i, axis)| {
        Column::required(axis.clone(), ColumnType::Double, move |r: &R| {
            Value::Double(parameters(r).get(i).copied())
        })
    })
}

/// The `branch` column's value (`none`, `up`, `down`).
pub(crate) fn branch_of(fields: &Fields<'_>) -> Result<Option<Branch>, SweepError> {
    fields
        .str("branch")?
        .map(|name| {
            Branch::from_name(&name)
                .ok_or_else(|| fields.bad("branch", &format!("unknown `{name}`")))
        })
        .transpose()
}

/// The axes' columns of a read row, in the file's axis order.
pub(crate) fn parameters_of(fields: &Fields<'_>, shape: &Shape) -> Result<Vec<f64>, SweepError> {
    shape.axes.iter().map(|a| fields.required_f64(a)).collect()
}

impl Record for MapRow {
    const TABLE: &'static str = "map";

    fn columns(shape: &Shape) -> Vec<Column<MapRow>> {
        use ColumnType::{Double, Int32, Int64, Utf8};
        let mut columns = vec![
            Column::double("velocity", |r: &MapRow| r.velocity),
            Column::double("a0_ratio", |r: &MapRow| r.a0_ratio),
        ];
        columns.extend(axis_columns(shape, |r: &MapRow| &r.parameters));
        if shape.with_branch {
            columns.push(Column::required("branch", Utf8, |r: &MapRow| {
                Value::Utf8(Some(r.branch.unwrap_or(Branch::None).as_str().into()))
            }));
        }
        columns.extend([
            Column::optional("class", Utf8, |r: &MapRow| {
                Value::Utf8(r.class.map(|c| c.name().into()))
            }),
            Column::optional("period", Int32, |r: &MapRow| Value::Int32(r.period)),
            Column::optional("pitch_amplitude_ratio", Double, |r: &MapRow| {
                Value::Double(r.pitch_amplitude_ratio)
            }),
        ]);
        columns.extend(shape.amplitude_dofs.iter().enumerate().map(|(i, dof)| {
            Column::optional(
                format!("{AMPLITUDE_PREFIX}{dof}"),
                Double,
                move |r: &MapRow| Value::Double(r.amplitude_ratios.get(i).copied().flatten()),
            )
        }));
        columns.extend([
            Column::optional("frequency_hz", Double, |r: &MapRow| {
                Value::Double(r.frequency_hz)
            }),
            Column::optional("largest_lyapunov", Double, |r: &MapRow| {
                Value::Double(r.largest_lyapunov)
            }),
            Column::required("status", Utf8, |r: &MapRow| {
                Value::Utf8(Some(r.status.as_str().into()))
            }),
            Column::optional("error", Utf8, |r: &MapRow| Value::Utf8(r.error.clone())),
            Column::optional("steps", Int64, |r: &MapRow| Value::Int64(r.steps)),
            Column::optional("switches", Int64, |r: &MapRow| Value::Int64(r.switches)),
            Column::optional("note", Utf8, |r: &MapRow| Value::Utf8(r.note.clone())),
            Column::double("elapsed_s", |r: &MapRow| r.elapsed_s),
        ]);
        columns
    }

    fn from_fields(row: &Fields<'_>, shape: &Shape) -> Result<MapRow, SweepError> {
        let class = match row.str("class")? {
            None => None,
            Some(name) => Some(
                ResponseClass::from_name(&name)
                    .ok_or_else(|| row.bad("class", &format!("unknown `{name}`")))?,
            ),
        };
        let status = match row.str("status")?.as_deref() {
            Some("ok") => Status::Ok,
            Some("failed") => Status::Failed,
            Some(other) => return Err(row.bad("status", &format!("unknown `{other}`"))),
            None => return Err(row.bad("status", "missing or null")),
        };
        Ok(MapRow {
            velocity: row.required_f64("velocity")?,
            a0_ratio: row.required_f64("a0_ratio")?,
            parameters: parameters_of(row, shape)?,
            branch: branch_of(row)?,
            class,
            period: row.i32("period")?,
            pitch_amplitude_ratio: row.f64("pitch_amplitude_ratio")?,
            amplitude_ratios: shape
                .amplitude_dofs
                .iter()
                .map(|dof| row.f64(&format!("{AMPLITUDE_PREFIX}{dof}")))
                .collect::<Result<_, _>>()?,
            frequency_hz: row.f64("frequency_hz")?,
            largest_lyapunov: row.f64("largest_lyapunov")?,
            status,
            error: row.str("error")?,
            steps: row.i64("steps")?,
            switches: row.i64("switches")?,
            note: row.str("note")?,
            elapsed_s: row.f64("elapsed_s")?.unwrap_or(0.0),
        })
    }
}

/// Rows per class plus failed rows.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Counts {
    /// Per class name.
    pub classes: BTreeMap<String, u64>,
    /// `status = "failed"` rows.
    pub failed: u64,
}

impl Counts {
    /// Count one row.
    pub fn add(&mut self, row: &MapRow) {
        if row.status == Status::Failed {
            self.failed += 1;
        } else if let Some(c) = row.class {
            *self.classes.entry(c.name().to_string()).or_default() += 1;
        }
    }

    /// Add another count.
    pub fn merge(&mut self, other: &Counts) {
        for (k, v) in &other.classes {
            *self.classes.entry(k.clone()).or_default() += v;
        }
        self.failed += other.failed;
    }

    /// Total rows.
    pub fn total(&self) -> u64 {
        self.classes.values().sum::<u64>() + self.failed
    }

    /// As JSON: `{"damped": 3, ..., "failed": 0}`.
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (k, v) in &self.classes {
            m.insert(k.clone(), (*v).into());
        }
        m.insert("failed".into(), self.failed.into());
        serde_json::Value::Object(m)
    }

    /// From [`Counts::to_json`]'s text.
    pub fn from_json(text: &str) -> Option<Counts> {
        let v: serde_json::Value = serde_json::from_str(text).ok()?;
        let mut counts = Counts::default();
        for (k, n) in v.as_object()? {
            let n = n.as_u64()?;
            if k == "failed" {
                counts.failed = n;
            } else {
                counts.classes.insert(k.clone(), n);
            }
        }
        Some(counts)
    }
}

impl std::fmt::Display for Counts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, v) in &self.classes {
            write!(f, "{k} {v}, ")?;
        }
        write!(f, "failed {}", self.failed)
    }
}

/// A `status = "failed"` row of a map part file.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedPoint {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// α₀/s.
    pub a0_ratio: f64,
    /// `none`, `up` or `down` for bifurcation sweeps.
    pub branch: Option<String>,
    /// Why it failed.
    pub error: String,
}

impl From<&MapRow> for FailedPoint {
    fn from(row: &MapRow) -> FailedPoint {
        FailedPoint {
            velocity: row.velocity,
            a0_ratio: row.a0_ratio,
            branch: row.branch.map(|b| b.as_str().to_string()),
            error: row.error.clone().unwrap_or_default(),
        }
    }
}

/// The failed rows of the map part file at `path`, in row order (read as [`MapRow`]s,
/// like every reader of the table).
pub fn read_failed(path: &Path) -> Result<Vec<FailedPoint>, SweepError> {
    Ok(read_file::<MapRow>(path)?
        .rows
        .iter()
        .filter(|r| r.status == Status::Failed)
        .map(FailedPoint::from)
        .collect())
}

//! The bifurcation table `DIR/bifurcation/` (bifurcation sweeps): one row per α at α̇ = 0
//! after the transient.

use super::column::{Column, ColumnType, Fields, Value};
use super::map::{axis_columns, branch_of, parameters_of};
use super::table::{Record, Shape};
use crate::error::SweepError;
use crate::plan::Branch;

/// One α at α̇ = 0 after the transient, of `DIR/bifurcation/`.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationRow {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// α₀/s of the branch (the initial condition of its first speed).
    pub a0_ratio: f64,
    /// The model-field axes' values, as in [`super::MapRow::parameters`].
    pub parameters: Vec<f64>,
    /// `none`, `up` or `down`.
    pub branch: Branch,
    /// α/s at α̇ = 0.
    pub alpha_ratio: f64,
}

impl Record for BifurcationRow {
    const TABLE: &'static str = "bifurcation";

    fn columns(shape: &Shape) -> Vec<Column<BifurcationRow>> {
        use ColumnType::Utf8;
        let mut columns = vec![
            Column::double("velocity", |r: &BifurcationRow| r.velocity),
            Column::double("a0_ratio", |r: &BifurcationRow| r.a0_ratio),
        ];
        columns.extend(axis_columns(shape, |r: &BifurcationRow| &r.parameters));
        columns.extend([
            Column::required("branch", Utf8, |r: &BifurcationRow| {
                Value::Utf8(Some(r.branch.as_str().into()))
            }),
            Column::double("alpha_ratio", |r: &BifurcationRow| r.alpha_ratio),
        ]);
        columns
    }

    fn from_fields(row: &Fields<'_>, shape: &Shape) -> Result<BifurcationRow, SweepError> {
        Ok(BifurcationRow {
            velocity: row.required_f64("velocity")?,
            a0_ratio: row.required_f64("a0_ratio")?,
            parameters: parameters_of(row, shape)?,
            branch: branch_of(row)?.unwrap_or(Branch::None),
            alpha_ratio: row.required_f64("alpha_ratio")?,
        })
    }
}

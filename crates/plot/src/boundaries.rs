//! Stability boundaries (`freeplay boundary --out BDIR`, `DIR/boundaries/`) read for
//! drawing: each curve's kind, parameter and its (parameter, airspeed) points.

use std::path::Path;

use freeplay_sweep::dataset;

use crate::PlotError;

/// One continued boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryCurve {
    /// The curve number (its file's NNNNN).
    pub curve: i64,
    /// The bifurcation followed (`fold`, `period_doubling`).
    pub kind: String,
    /// The parameter's dotted path.
    pub parameter_path: String,
    /// `(parameter, airspeed m/s)` in curve order.
    pub points: Vec<(f64, f64)>,
}

/// The boundaries of a directory, for `freeplay plot boundary`.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryData {
    /// Every curve, in file order.
    pub curves: Vec<BoundaryCurve>,
    /// Figure title.
    pub title: String,
}

/// Read every curve of `DIR/boundaries/` (through the dataset module), in file order,
/// its points ordered by their index along the curve. An empty curve is refused.
pub fn read_boundaries(dir: &Path) -> Result<Vec<BoundaryCurve>, PlotError> {
    let tables = dataset::read_boundaries(dir)?;
    tables
        .into_iter()
        .map(|table| {
            let mut rows = table.rows;
            rows.sort_by_key(|r| r.point);
            let first = rows.first().ok_or_else(|| {
                PlotError::Data(format!("{}: a boundary file without points", dir.display()))
            })?;
            Ok(BoundaryCurve {
                curve: first.curve,
                kind: first.kind.clone(),
                parameter_path: first.parameter_path.clone(),
                points: rows.iter().map(|r| (r.parameter, r.velocity)).collect(),
            })
        })
        .collect()
}

impl BoundaryCurve {
    /// The label of a curve: `fold (curve 0)`, with its parameter when `with_path`
    /// (`fold over structure.pitch_stiffness (curve 0)`: a figure of several parameters).
    pub fn label(&self, with_path: bool) -> String {
        let kind = self.kind.replace('_', " ");
        if with_path {
            format!("{kind} over {} (curve {})", self.parameter_path, self.curve)
        } else {
            format!("{kind} (curve {})", self.curve)
        }
    }

    /// The points on a chart of `x` against `y` (`velocity` and the curve's parameter
    /// path, either way round), or `None` when the chart's axes are not those.
    pub fn on_axes(&self, x: &str, y: &str) -> Option<Vec<(f64, f64)>> {
        let path = self.parameter_path.as_str();
        if x == "velocity" && y == path {
            Some(self.points.iter().map(|&(p, u)| (u, p)).collect())
        } else if x == path && y == "velocity" {
            Some(self.points.clone())
        } else {
            None
        }
    }
}

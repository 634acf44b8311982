//! Stability boundaries: the airspeed of each continued curve against its parameter, one
//! line per curve, drawn alone or over a map whose axes are the airspeed and that parameter.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{
    chart, legend, marker, mesh, palette, range, Backend, Chart, DrawResult, Key, Shape,
};
use super::Figure;
use crate::boundaries::{BoundaryCurve, BoundaryData};
use crate::selection::axis_label;

/// Draw curve `i` (`c`) through `points` on `ch`, solid for a fold and dashed for the
/// other kinds, in the `i`-th colour; its legend key (naming the parameter when
/// `with_path`).
fn draw_curve<DB: Backend>(
    ch: &mut Chart<'_, '_, DB>,
    i: usize,
    c: &BoundaryCurve,
    points: Vec<(f64, f64)>,
    with_path: bool,
) -> Result<(Key, String), Box<dyn std::error::Error>> {
    let style = palette(i + 1).stroke_width(3);
    let key = if c.kind == "fold" {
        ch.draw_series(LineSeries::new(points, style))?;
        Key::Line(style)
    } else {
        ch.draw_series(DashedLineSeries::new(points, 12, 6, style))?;
        Key::Dashed(style)
    };
    Ok((key, c.label(with_path)))
}

/// Draw the `curves` whose parameter is an axis of a chart of `x` against `y` on `ch`;
/// their legend keys.
pub(super) fn draw_curves<DB: Backend>(
    ch: &mut Chart<'_, '_, DB>,
    curves: &[BoundaryCurve],
    x: &str,
    y: &str,
) -> Result<Vec<(Key, String)>, Box<dyn std::error::Error>> {
    let mut keys = Vec::new();
    for (i, c) in curves.iter().enumerate() {
        if let Some(points) = c.on_axes(x, y) {
            keys.push(draw_curve(ch, i, c, points, false)?);
        }
    }
    Ok(keys)
}

pub(crate) struct Boundary<'a>(pub &'a BoundaryData);

impl Figure for Boundary<'_> {
    fn draw<DB: Backend>(&self, body: &DrawingArea<DB, Shift>) -> DrawResult {
        let d = self.0;
        let all = || d.curves.iter().flat_map(|c| c.points.iter());
        let x = range(all().map(|p| p.0), 0.04);
        let y = range(all().map(|p| p.1), 0.06);
        // One parameter: its path labels the axis; several: each curve's legend names its.
        let paths: std::collections::BTreeSet<&str> =
            d.curves.iter().map(|c| c.parameter_path.as_str()).collect();
        let x_label = match paths.iter().next() {
            Some(p) if paths.len() == 1 => axis_label(p),
            _ => "parameter".into(),
        };
        let mut ch = chart(body, "", x, y)?;
        mesh(&mut ch, &x_label, &axis_label("velocity"))?;
        let mut keys = Vec::new();
        for (i, c) in d.curves.iter().enumerate() {
            keys.push(draw_curve(
                &mut ch,
                i,
                c,
                c.points.clone(),
                paths.len() > 1,
            )?);
            for &p in &c.points {
                marker(ch.plotting_area(), p, Shape::Circle, palette(i + 1), 4)?;
            }
        }
        let (w, _) = body.dim_in_pixel();
        legend(body, (w as i32 - 420, 60), &keys)?;
        Ok(())
    }
}

//! The stability map: the class of every grid point over airspeed and initial pitch.

use freeplay_classify::ResponseClass;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{chart, legend, marker, mesh, range, vline, Backend, DrawResult, Key, Shape};
use super::Figure;
use crate::boundaries::BoundaryCurve;
use crate::data::MapData;
use crate::selection::{axis_label, MapView, Panel};

/// The map of `data` as `view` shows it, in `panels` (from [`MapData::select`]).
pub(crate) struct Map<'a> {
    pub data: &'a MapData,
    pub view: &'a MapView,
    pub panels: Vec<Panel<'a>>,
    /// Continued boundaries drawn over every panel whose axes are theirs.
    pub boundaries: &'a [BoundaryCurve],
}

/// Class, legend label, marker and colour, in legend order.
const CLASSES: [(ResponseClass, &str, Shape, RGBColor); 5] = [
    (
        ResponseClass::Damped,
        "damped",
        Shape::Circle,
        RGBColor(0, 114, 178),
    ),
    (
        ResponseClass::Lco,
        "LCO (period 1)",
        Shape::Triangle,
        RGBColor(0, 158, 115),
    ),
    (
        ResponseClass::Periodic,
        "periodic (n > 1)",
        Shape::Diamond,
        RGBColor(230, 159, 0),
    ),
    (
        ResponseClass::Chaotic,
        "chaotic",
        Shape::Cross,
        RGBColor(213, 94, 0),
    ),
    (
        ResponseClass::Divergent,
        "divergent",
        Shape::Square,
        RGBColor(60, 60, 60),
    ),
];

impl Figure for Map<'_> {
    fn draw<DB: Backend>(&self, body: &DrawingArea<DB, Shift>) -> DrawResult {
        let Map {
            data,
            view,
            panels,
            boundaries,
        } = self;
        let (w, _) = body.dim_in_pixel();
        let (plot_area, side) = body.split_horizontally(w as i32 - 320);
        // The flutter line belongs to the dataset's one model, on an airspeed axis.
        let flutter = data
            .flutter_speed
            .filter(|_| view.x == "velocity" && data.axes.is_empty());
        let all = || panels.iter().flat_map(|p| p.points.iter());
        let mut xs: Vec<f64> = all().map(|p| p.0).collect();
        xs.extend(flutter);
        let x = range(xs, 0.04);
        let y = range(all().map(|p| p.1), 0.05);
        let columns = (panels.len() as f64).sqrt().ceil().max(1.0) as usize;
        let rows = panels.len().div_ceil(columns).max(1);
        let areas = plot_area.split_evenly((rows, columns));
        let size = if panels.len() > 1 { 5 } else { 7 };
        let mut curve_keys = Vec::new();
        let (x_label, y_label) = (axis_label(&view.x), axis_label(&view.y));
        for (panel, area) in panels.iter().zip(&areas) {
            let mut ch = chart(area, panel.caption.as_deref().unwrap_or(""), x, y)?;
            mesh(&mut ch, &x_label, &y_label)?;
            let plot = ch.plotting_area().clone();
            // Class by class in legend order, failed points last.
            let styles = CLASSES.iter().map(|c| (Some(c.0), c.2, c.3));
            for (class, shape, color) in styles.chain([(None, FAILED.0, FAILED.1)]) {
                for &(px, py, _) in panel.points.iter().filter(|p| p.2.class == class) {
                    marker(&plot, (px, py), shape, color, size)?;
                }
            }
            if let Some(uf) = flutter {
                vline(&mut ch, uf, BLACK.stroke_width(2))?;
            }
            curve_keys = super::boundary::draw_curves(&mut ch, boundaries, &view.x, &view.y)?;
        }
        let mut keys = Vec::new();
        for (name, label, shape, color) in CLASSES {
            let n = all().filter(|p| p.2.class == Some(name)).count();
            if n > 0 {
                keys.push((Key::Marker(shape, color), format!("{label} ({n})")));
            }
        }
        let failed = all().filter(|p| p.2.class.is_none()).count();
        if failed > 0 {
            keys.push((
                Key::Marker(FAILED.0, FAILED.1),
                format!("failed ({failed})"),
            ));
        }
        if let Some(uf) = flutter {
            keys.push((
                Key::Dashed(BLACK.stroke_width(2)),
                format!("linear flutter {uf:.1} m/s"),
            ));
        }
        keys.append(&mut curve_keys);
        legend(&side, (4, 30), &keys)?;
        Ok(())
    }
}

/// Marker of a failed point.
const FAILED: (Shape, RGBColor) = (Shape::Plus, RGBColor(150, 150, 150));

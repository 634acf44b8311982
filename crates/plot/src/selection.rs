//! Which axes of a stability map a figure shows: `x` and `y` by name, `--where` filters
//! fixing other axes, and one panel per value of at most one remaining axis.
//!
//! A map dataset has the axes `velocity`, `a0_ratio` and the model-field axes of its
//! spec (columns named by their paths, e.g. `structure.pitch_stiffness`).

use crate::data::{MapData, MapRow};
use crate::PlotError;

/// The most panels one figure draws (one per value of the free axis).
pub const MAX_PANELS: usize = 12;

/// What to show of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapView {
    /// The horizontal axis (default `velocity`).
    pub x: String,
    /// The vertical axis (default `a0_ratio`).
    pub y: String,
    /// Axes fixed at a value: only points with that value are drawn.
    pub filters: Vec<(String, f64)>,
}

impl Default for MapView {
    fn default() -> Self {
        MapView {
            x: "velocity".into(),
            y: "a0_ratio".into(),
            filters: Vec::new(),
        }
    }
}

impl MapView {
    /// Parse a `--where` filter `PATH=VALUE`.
    pub fn parse_filter(text: &str) -> Result<(String, f64), PlotError> {
        let (name, value) = text.split_once('=').ok_or_else(|| {
            PlotError::Data(format!(
                "--where {text:?}: expected AXIS=VALUE, e.g. structure.pitch_stiffness=800"
            ))
        })?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| PlotError::Data(format!("--where {text:?}: {value:?} is not a number")))?;
        Ok((name.trim().to_string(), value))
    }
}

/// One panel: its caption (the free axis's value) and its points as `(x, y, point)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel<'a> {
    /// `axis = value`, or `None` for a figure of one panel.
    pub caption: Option<String>,
    /// The points drawn, at their `(x, y)`.
    pub points: Vec<(f64, f64, &'a MapRow)>,
}

/// The axis label of a map axis.
pub fn axis_label(name: &str) -> String {
    match name {
        "velocity" => "Airspeed U (m/s)".into(),
        "a0_ratio" => "Initial pitch α₀/s".into(),
        other => other.into(),
    }
}

/// Equal to 1e-9 relative: a value typed on the command line against a grid value.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

impl MapData {
    /// Every axis of the dataset: `velocity`, `a0_ratio`, then the model-field axes.
    pub fn axis_names(&self) -> Vec<String> {
        let mut names = vec!["velocity".to_string(), "a0_ratio".to_string()];
        names.extend(self.axes.iter().cloned());
        names
    }

    /// The value of axis `name` at `p` (`None` when the dataset has no such axis).
    pub fn coordinate(&self, p: &MapRow, name: &str) -> Option<f64> {
        match name {
            "velocity" => Some(p.velocity),
            "a0_ratio" => Some(p.a0_ratio),
            _ => self
                .axes
                .iter()
                .position(|a| a == name)
                .and_then(|i| p.parameters.get(i).copied()),
        }
    }

    fn check_axis(&self, name: &str, what: &str) -> Result<(), PlotError> {
        if self.axis_names().iter().any(|a| a == name) {
            return Ok(());
        }
        Err(PlotError::Data(format!(
            "{what} {name:?} is not an axis of this dataset (its axes: {})",
            self.axis_names().join(", ")
        )))
    }

    /// The distinct values of axis `name` over `points`, ascending.
    fn values<'a>(&self, points: impl Iterator<Item = &'a MapRow>, name: &str) -> Vec<f64> {
        let mut v: Vec<f64> = points.filter_map(|p| self.coordinate(p, name)).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| same(*a, *b));
        v
    }

    /// The panels of `view`: the points that pass its filters, split by the one remaining
    /// axis with several values (an error when two remain: fix one with a filter).
    pub fn select<'a>(&'a self, view: &MapView) -> Result<Vec<Panel<'a>>, PlotError> {
        self.check_axis(&view.x, "--x")?;
        self.check_axis(&view.y, "--y")?;
        if view.x == view.y {
            return Err(PlotError::Data(format!(
                "--x and --y are both {:?}: give two different axes",
                view.x
            )));
        }
        let mut kept: Vec<&'a MapRow> = self.points.iter().collect();
        for (name, value) in &view.filters {
            self.check_axis(name, "--where")?;
            if *name == view.x || *name == view.y {
                return Err(PlotError::Data(format!(
                    "--where {name}={value}: {name} is the figure's --x or --y axis"
                )));
            }
            let available = self.values(kept.iter().copied(), name);
            kept.retain(|p| self.coordinate(p, name).is_some_and(|v| same(v, *value)));
            if kept.is_empty() {
                let shown: Vec<String> = available.iter().take(10).map(f64::to_string).collect();
                return Err(PlotError::Data(format!(
                    "--where {name}={value}: no point has this value (values: {}{})",
                    shown.join(", "),
                    if available.len() > 10 { ", …" } else { "" }
                )));
            }
        }
        let free: Vec<(String, Vec<f64>)> = self
            .axis_names()
            .into_iter()
            .filter(|a| *a != view.x && *a != view.y)
            .filter(|a| !view.filters.iter().any(|(f, _)| f == a))
            .map(|a| {
                let v = self.values(kept.iter().copied(), &a);
                (a, v)
            })
            .filter(|(_, v)| v.len() > 1)
            .collect();
        let at = |p: &'a MapRow| -> Option<(f64, f64, &'a MapRow)> {
            Some((
                self.coordinate(p, &view.x)?,
                self.coordinate(p, &view.y)?,
                p,
            ))
        };
        match free.as_slice() {
            [] => Ok(vec![Panel {
                caption: None,
                points: kept.into_iter().filter_map(at).collect(),
            }]),
            [(name, values)] => {
                if values.len() > MAX_PANELS {
                    return Err(PlotError::Data(format!(
                        "{name} has {} values, more than the {MAX_PANELS} panels of one figure: fix it with --where {name}=VALUE or make it --x or --y",
                        values.len()
                    )));
                }
                Ok(values
                    .iter()
                    .map(|v| Panel {
                        caption: Some(format!("{name} = {v}")),
                        points: kept
                            .iter()
                            .copied()
                            .filter(|p| self.coordinate(p, name).is_some_and(|c| same(c, *v)))
                            .filter_map(at)
                            .collect(),
                    })
                    .collect())
            }
            more => Err(PlotError::Data(format!(
                "the axes {} each have several values besides --x {} and --y {}: fix all but one with --where AXIS=VALUE",
                more.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", "),
                view.x,
                view.y
            ))),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use freeplay_classify::ResponseClass;
    use freeplay_sweep::Status;

    /// A damped map row at `(u, a0)` with the axes' `parameters`.
    pub(crate) fn point(u: f64, a0: f64, parameters: &[f64]) -> MapRow {
        MapRow {
            class: Some(ResponseClass::Damped),
            status: Status::Ok,
            ..MapRow::failed(u, a0, parameters.to_vec())
        }
    }

    fn data() -> MapData {
        let mut points = Vec::new();
        for k in [800.0, 2400.0] {
            for m in [0.0, 0.5, 1.0] {
                for u in [100.0, 200.0] {
                    points.push(point(u, 2.0, &[k, m]));
                }
            }
        }
        MapData {
            points,
            axes: vec![
                "structure.pitch_stiffness".into(),
                "freeplay.inner_stiffness_ratio".into(),
            ],
            ..MapData::default()
        }
    }

    #[test]
    fn views_select_filter_and_split() {
        let d = data();
        let k_by_u = MapView {
            x: "velocity".into(),
            y: "structure.pitch_stiffness".into(),
            filters: vec![],
        };
        // M_f has three values: three panels of 2 × 2 points.
        let panels = d.select(&k_by_u).unwrap();
        assert_eq!(panels.len(), 3);
        assert_eq!(
            panels[1].caption.as_deref(),
            Some("freeplay.inner_stiffness_ratio = 0.5")
        );
        assert_eq!(panels[1].points.len(), 4);
        assert!(panels[1]
            .points
            .iter()
            .all(|(_, _, p)| p.parameters[1] == 0.5));
        assert_eq!(panels[1].points[0].1, 800.0, "y is the stiffness");
        // Fixed by a filter: one panel.
        let one = MapView {
            filters: vec![("freeplay.inner_stiffness_ratio".into(), 1.0)],
            ..k_by_u.clone()
        };
        let panels = d.select(&one).unwrap();
        assert_eq!(panels.len(), 1);
        assert_eq!(panels[0].caption, None);
        assert_eq!(panels[0].points.len(), 4);
        // The default view leaves two free axes with several values.
        let e = d.select(&MapView::default()).unwrap_err().to_string();
        assert!(
            e.contains("structure.pitch_stiffness, freeplay.inner_stiffness_ratio"),
            "{e}"
        );
        let e = d
            .select(&MapView {
                x: "structure.chord".into(),
                ..MapView::default()
            })
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--x \"structure.chord\"") && e.contains("its axes: velocity"),
            "{e}"
        );
        let e = d
            .select(&MapView {
                filters: vec![("structure.pitch_stiffness".into(), 900.0)],
                ..k_by_u.clone()
            })
            .unwrap_err()
            .to_string();
        assert!(e.contains("is the figure's"), "{e}");
        let e = d
            .select(&MapView {
                filters: vec![("freeplay.inner_stiffness_ratio".into(), 0.25)],
                ..k_by_u
            })
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no point has this value (values: 0, 0.5, 1)"),
            "{e}"
        );
        assert_eq!(
            MapView::parse_filter("freeplay.preload = 2.5").unwrap(),
            ("freeplay.preload".to_string(), 2.5)
        );
        assert!(MapView::parse_filter("freeplay.preload").is_err());
        assert!(MapView::parse_filter("freeplay.preload=x").is_err());
    }
}

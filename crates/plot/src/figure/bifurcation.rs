//! The bifurcation diagram: α/s at α̇ = 0 against airspeed, with continued branches.

use freeplay_sweep::Branch;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::branches::{draw_branches, mark_alpha};
use super::style::{
    chart, hline, legend, mesh, palette, range, vline, Backend, DrawResult, Key, Shape,
};
use super::Figure;
use crate::data::{BifurcationData, BranchPoint};

pub(crate) struct Bifurcation<'a>(pub &'a BifurcationData);

impl Figure for Bifurcation<'_> {
    fn draw<DB: Backend>(&self, body: &DrawingArea<DB, Shift>) -> DrawResult {
        let data = self.0;
        let branch_points = || data.branches.iter().flat_map(|b| b.points.iter());
        let mut xs: Vec<f64> = data.points.iter().map(|p| p.velocity).collect();
        xs.extend(data.flutter_speed);
        if let Some((a, b)) = data.velocity_range {
            xs.extend([a, b]);
        }
        xs.extend(branch_points().map(|p| p.velocity));
        let x = range(xs, 0.03);
        let mut ys: Vec<f64> = data.points.iter().map(|p| p.alpha_ratio).collect();
        let (lower, upper) = data.gap_edges.unwrap_or((-1.0, 1.0));
        ys.extend([lower, upper]);
        ys.extend(branch_points().flat_map(|p| [p.max_alpha_ratio, p.min_alpha_ratio]));
        let y = range(ys, 0.05);
        let mut ch = chart(body, "", x, y)?;
        mesh(&mut ch, "Airspeed U (m/s)", "Pitch α/s at dα/dt = 0")?;
        // One colour per (α₀/s, branch) group.
        let mut groups: Vec<(f64, Branch)> = Vec::new();
        for p in &data.points {
            if !groups
                .iter()
                .any(|(a, b)| *a == p.a0_ratio && *b == p.branch)
            {
                groups.push((p.a0_ratio, p.branch));
            }
        }
        let mut keys = Vec::new();
        let gap = RGBColor(120, 120, 120).stroke_width(2);
        hline(&mut ch, upper, gap)?;
        hline(&mut ch, lower, gap)?;
        let edges = match data.gap_edges {
            None => "freeplay edges α = ±s".to_string(),
            Some((lo, hi)) => format!("freeplay edges α/s = {lo:.3}, {hi:.3}"),
        };
        keys.push((Key::Dashed(gap), edges));
        for (i, (a0, branch)) in groups.iter().enumerate() {
            let color = if groups.len() == 1 { BLACK } else { palette(i) };
            ch.draw_series(
                data.points
                    .iter()
                    .filter(|p| p.a0_ratio == *a0 && p.branch == *branch)
                    .map(|p| Circle::new((p.velocity, p.alpha_ratio), 2, color.filled())),
            )?;
            let label = match branch {
                Branch::None => format!("α₀/s = {a0}"),
                other => format!("α₀/s = {a0}, {}", other.as_str()),
            };
            keys.push((Key::Marker(Shape::Circle, color), label));
        }
        keys.extend(draw_branches(
            &mut ch,
            &data.branches,
            &[
                &|p: &BranchPoint| (p.velocity, p.max_alpha_ratio),
                &|p: &BranchPoint| (p.velocity, p.min_alpha_ratio),
            ],
            &mark_alpha,
        )?);
        if let Some(uf) = data.flutter_speed {
            let style = RGBColor(213, 94, 0).stroke_width(2);
            vline(&mut ch, uf, style)?;
            keys.push((Key::Dashed(style), format!("linear flutter {uf:.1} m/s")));
        }
        legend(body, (120, 30), &keys)?;
        Ok(())
    }
}

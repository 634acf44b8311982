//! Events inside one cell: which cells to open, and the extrema and crossings in an opened
//! one, located on the cell's Taylor polynomial of `α`.

use super::poly::{class, Poly};
use crate::region::Region;
use freeplay_numerics::brent;

/// What a guard does when it falls below zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Action {
    /// Switch to this region.
    Switch(Region),
    /// The divergence bound: stop.
    Stop,
}

/// A guard `g = σ(α − level) ≥ 0` of a band.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Guard {
    pub sigma: f64,
    pub level: f64,
    pub action: Action,
}

impl Guard {
    #[inline]
    pub fn value(&self, alpha: f64) -> f64 {
        self.sigma * (alpha - self.level)
    }
}

/// The guards of `band` (the band edges `lower < upper`, and `±bound` when given); at most
/// four.
pub(crate) fn guards(
    band: Region,
    lower: f64,
    upper: f64,
    bound: Option<f64>,
    out: &mut [Guard; 4],
) -> usize {
    let mut n = 0;
    let mut push = |g: Guard| {
        out[n] = g;
        n += 1;
    };
    for k in 0..band.exit_count() {
        let exit = band.exit(k, lower, upper);
        push(Guard {
            sigma: exit.sign(),
            level: exit.edge,
            action: Action::Switch(exit.to),
        });
    }
    if let Some(b) = bound {
        push(Guard {
            sigma: -1.0,
            level: b,
            action: Action::Stop,
        });
        push(Guard {
            sigma: 1.0,
            level: -b,
            action: Action::Stop,
        });
    }
    n
}

/// Whether a cell with end values `v0 = [α, α̇, α̈](0)`, `v1 = [α, α̇, α̈](δ)` may hold an
/// event: a guard negative at the end (guards are non-negative at a cell's start by
/// construction), `α̇` changing sign, or `α̈` changing sign with the cubic Hermite model of
/// `α̇` coming within 10 % of zero between the ends (two extrema inside).
#[inline(always)]
pub(crate) fn needs_opening(guards: &[Guard], v0: &[f64; 3], v1: &[f64; 3], delta: f64) -> bool {
    if guards.iter().any(|g| g.value(v1[0]) < 0.0) {
        return true;
    }
    if class(v0[1]) != class(v1[1]) {
        return true;
    }
    if class(v0[2]) == class(v1[2]) {
        return false;
    }
    let (d0, d1) = (v0[1], v1[1]);
    let (s0, s1) = (v0[2] * delta, v1[2] * delta);
    let sign = if d0 >= 0.0 { 1.0 } else { -1.0 };
    let margin = 0.1 * d0.abs().max(d1.abs());
    (1..8).any(|i| {
        let u = i as f64 / 8.0;
        let (u2, u3) = (u * u, u * u * u);
        let h = (2.0 * u3 - 3.0 * u2 + 1.0) * d0
            + (u3 - 2.0 * u2 + u) * s0
            + (-2.0 * u3 + 3.0 * u2) * d1
            + (u3 - u2) * s1;
        sign * h < margin
    })
}

/// An extremum of `α` inside a cell.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extremum {
    pub tau: f64,
    pub alpha: f64,
    pub maximum: bool,
}

/// What an opened cell holds, in time order: extrema (at most two) and the first guard
/// crossing.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Found {
    pub extrema: [Option<Extremum>; 2],
    pub crossing: Option<(f64, Action)>,
}

/// Locate the extrema and the first guard crossing in `[0, δ]` on `p`, with the exact end
/// values `v0`, `v1` deciding the signs at the ends (so that the state carried to the next
/// cell and the located events agree). Region guards count as non-negative at `τ = 0`:
/// the start of a cell is never a crossing.
#[inline]
pub(crate) fn locate(
    p: &Poly,
    guards: &[Guard],
    v0: &[f64; 3],
    v1: &[f64; 3],
    delta: f64,
) -> Found {
    // Extrema: roots of α̇, split at the root of α̈ when α̈ changes sign.
    let mut knots = [(0.0, v0[1]), (delta, v1[1]), (delta, v1[1])];
    let mut n_knots = 2;
    if class(v0[2]) != class(v1[2]) {
        let tm = brent(|t| p.curvature(t), 0.0, delta, v0[2], v1[2], 0.0);
        if tm > 0.0 && tm < delta {
            knots = [(0.0, v0[1]), (tm, p.rate(tm)), (delta, v1[1])];
            n_knots = 3;
        }
    }
    let mut found = Found::default();
    let mut n_extrema = 0;
    for w in knots[..n_knots].windows(2) {
        let ((a, ra), (b, rb)) = (w[0], w[1]);
        if class(ra) != class(rb) {
            let tau = brent(|t| p.rate(t), a, b, ra, rb, 0.0);
            found.extrema[n_extrema] = Some(Extremum {
                tau,
                alpha: p.value(tau),
                maximum: class(ra),
            });
            n_extrema += 1;
        }
    }
    // Monotone pieces of α between the extrema.
    let mut points = [(0.0, v0[0]); 4];
    let mut n_points = 1;
    for e in found.extrema.iter().flatten() {
        points[n_points] = (e.tau, e.alpha);
        n_points += 1;
    }
    points[n_points] = (delta, v1[0]);
    n_points += 1;
    let mut best: Option<(f64, Action)> = None;
    for g in guards {
        for (i, w) in points[..n_points].windows(2).enumerate() {
            let ((a, alpha_a), (b, alpha_b)) = (w[0], w[1]);
            let mut ga = g.value(alpha_a);
            if i == 0 && matches!(g.action, Action::Switch(_)) {
                ga = ga.max(0.0);
            }
            let gb = g.value(alpha_b);
            if class(ga) && !class(gb) {
                let tau = brent(|t| g.value(p.value(t)), a, b, ga, gb, 0.0);
                if best.map_or(true, |(t, _)| tau < t) {
                    best = Some((tau, g.action));
                }
                break;
            }
        }
    }
    if let Some((tc, _)) = best {
        for e in &mut found.extrema {
            if e.is_some_and(|e| e.tau > tc) {
                *e = None;
            }
        }
    }
    found.crossing = best;
    found
}

//! A continued branch: its points and bifurcations, and [`follow`], which walks it both ways
//! from a corrected orbit (`walk.rs`) and finds its folds and bifurcations between the
//! points.

use super::arclength::Frame;
use super::course::{both_ways, run, Step};
use super::options::ContinuationOptions;
use super::orbit::{amplitude_keys, summarize, system_at, Orbit, OrbitSummary};
use super::walk::Walk;
use super::ContinuationError;
use crate::aero::RationalApproximation;
use crate::model::NonlinearDof;
use crate::Airfoil;

/// A turning point of the branch in airspeed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fold {
    /// Airspeed, m/s (vertex of the parabola through the three points around the turn).
    pub velocity: f64,
    /// max |x_s| / s there (interpolated the same way): the switching output's, named in
    /// the JSON by its DOF as in [`OrbitSummary`].
    pub pitch_amplitude_ratio: f64,
    /// The DOF of the switching output (not serialized: it names the amplitude key).
    pub dof: NonlinearDof,
}

/// A bifurcation located between two points of a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bifurcation {
    /// `fold` (turning point in airspeed), `period_doubling` (a real multiplier through −1),
    /// `neimark_sacker` (a complex pair through the unit circle) or `branch_point` (a real
    /// multiplier through +1 without a turn: symmetry breaking).
    pub kind: &'static str,
    /// Airspeed, m/s: the fold's parabola vertex, else where the crossing multiplier's
    /// modulus reaches 1 (linear interpolation between the two points).
    pub velocity: f64,
    /// max |x_s| / s there (interpolated the same way), named as in [`Fold`].
    pub pitch_amplitude_ratio: f64,
    /// The DOF of the switching output (not serialized: it names the amplitude key).
    pub dof: NonlinearDof,
}

impl serde::Serialize for Fold {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut out = serializer.serialize_struct("Fold", 2)?;
        out.serialize_field("velocity", &self.velocity)?;
        out.serialize_field(amplitude_keys(self.dof)[0], &self.pitch_amplitude_ratio)?;
        out.end()
    }
}

impl serde::Serialize for Bifurcation {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut out = serializer.serialize_struct("Bifurcation", 3)?;
        out.serialize_field("kind", self.kind)?;
        out.serialize_field("velocity", &self.velocity)?;
        out.serialize_field(amplitude_keys(self.dof)[0], &self.pitch_amplitude_ratio)?;
        out.end()
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BranchPoint {
    /// Index along the branch from the start (negative: the other direction).
    pub point: i64,
    /// The orbit.
    #[serde(flatten)]
    pub summary: OrbitSummary,
    /// The kind of a [`Bifurcation`] between this point and the previous one, else `None`.
    pub bifurcation: Option<&'static str>,
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Branch {
    /// Points ordered by arclength, from one end to the other.
    pub points: Vec<BranchPoint>,
    /// Turning points in airspeed.
    pub folds: Vec<Fold>,
    /// Every bifurcation found, folds included, in branch order.
    pub bifurcations: Vec<Bifurcation>,
    /// Why each direction stopped.
    pub stops: Vec<String>,
    /// The located period-doubling orbits (a real multiplier at −1), in the order found,
    /// to switch to the doubled branch from ([`super::follow_period_doubling`]).
    #[serde(skip)]
    pub period_doublings: Vec<Orbit>,
}

impl Branch {
    /// The lowest airspeed on the branch (a fold's when one is lower than every point).
    pub fn lowest_speed(&self) -> Option<f64> {
        self.points
            .iter()
            .map(|p| p.summary.velocity)
            .chain(self.folds.iter().map(|f| f.velocity))
            .reduce(f64::min)
    }
}

/// Follow the corrected `start` orbit in airspeed both ways by pseudo-arclength
/// continuation: predictor along the tangent, Newton corrector on the shooting equations
/// plus `t·(w − w_pred) = 0`, step doubled after quick convergence (≤ 3 iterations) and
/// halved after a failure. At every point the Floquet multipliers and the stability; folds
/// where the airspeed component of the tangent changes sign; a real multiplier through −1
/// is refined by regula falsi to the period-doubling orbit (kept in
/// [`Branch::period_doublings`] for [`super::follow_period_doubling`]). Where a corrected
/// point is no longer a true orbit of its signature (a segment vanished or an extremum
/// crossed an edge: grazing), the contact is located, reported as a `grazing` point, and
/// the branch goes on in the new signature (`grazing.rs`). A direction ends at the
/// speed range, after `max_points`, at a grazing with no freeplay orbit beyond, or when the
/// step falls below `min_step`.
pub fn follow(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    start: &Orbit,
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    options.validate()?;
    super::require_freeplay(airfoil)?;
    let (first_frame, w0, t0) = Frame::start(airfoil, rfa, start)?;
    let m = w0.len() - 1;
    let ss0 = system_at(airfoil, rfa, start.velocity)?;
    let first = summarize(&ss0, start)?;
    let mut sides: Vec<Vec<Step>> = Vec::new();
    let mut period_doublings = Vec::new();
    let stops = both_ways(|direction| {
        let start_point = (&w0, &t0);
        let mut walk = Walk::new(
            airfoil,
            rfa,
            options,
            direction,
            &first_frame,
            start_point,
            &ss0,
            start,
        );
        let stop = run(&mut walk)?;
        period_doublings.append(&mut walk.period_doublings);
        sides.push(walk.course.steps);
        Ok(stop)
    })?;
    let start_step = Step::start(first, t0[m]);
    Ok(assemble(&sides, start_step, stops, period_doublings))
}

/// The branch from its two walked sides (`sides[0]` forward, `sides[1]` backward) and the
/// start: the points in arclength order, and between neighbours the grazing points, the
/// folds (the tangent's airspeed component changes sign: the vertex of the parabola through
/// three points around it), the refined period doublings, and the other multipliers
/// through the unit circle (the count of unstable ones changes: [`crossing`]).
pub(super) fn assemble(
    sides: &[Vec<Step>],
    start: Step,
    stops: Vec<String>,
    period_doublings: Vec<Orbit>,
) -> Branch {
    // Order: backward side reversed, the start, the forward side.
    let start_index = sides[1].len();
    let mut ordered: Vec<Step> = sides[1].iter().rev().cloned().collect();
    ordered.push(start);
    ordered.extend(sides[0].iter().cloned());
    let mut folds = Vec::new();
    let mut bifurcations = Vec::new();
    let mut points: Vec<BranchPoint> = ordered
        .iter()
        .enumerate()
        .map(|(i, s)| BranchPoint {
            point: i as i64 - start_index as i64,
            summary: s.summary.clone(),
            bifurcation: None,
        })
        .collect();
    let unstable = |s: &OrbitSummary| {
        s.multipliers
            .iter()
            .skip(1)
            .filter(|m| (m[0] * m[0] + m[1] * m[1]).sqrt() > 1.0)
            .count()
    };
    for i in 1..ordered.len() {
        let (a, b) = (&ordered[i - 1], &ordered[i]);
        // A refined crossing is kept on the later point in travel order.
        let refined = if i > start_index {
            b.refined
        } else {
            a.refined
        };
        // A grazing orbit is a point of the branch (the first one too, at the far end of
        // the backward side).
        for (j, p) in [(i - 1, a), (i, b)] {
            if p.grazing && points[j].bifurcation.is_none() {
                points[j].bifurcation = Some("grazing");
                bifurcations.push(Bifurcation {
                    kind: "grazing",
                    velocity: p.summary.velocity,
                    pitch_amplitude_ratio: p.summary.pitch_amplitude_ratio,
                    dof: p.summary.dof,
                });
            }
        }
        // The tangent's airspeed component changes sign across a fold.
        if a.speed_tangent * b.speed_tangent < 0.0 {
            let bracket = (a.arclength, b.arclength);
            let (a, b, c) = if i + 1 < ordered.len() {
                (a, b, &ordered[i + 1])
            } else if i >= 2 {
                (&ordered[i - 2], a, b)
            } else {
                continue;
            };
            let located = vertex(
                [a.arclength, b.arclength, c.arclength],
                [a.summary.velocity, b.summary.velocity, c.summary.velocity],
                [
                    a.summary.pitch_amplitude_ratio,
                    b.summary.pitch_amplitude_ratio,
                    c.summary.pitch_amplitude_ratio,
                ],
                a.summary.dof,
                bracket,
            );
            // A vertex far outside the bracket is no fold location ([`vertex`]).
            let Some(fold) = located else { continue };
            folds.push(fold);
            bifurcations.push(Bifurcation {
                kind: "fold",
                velocity: fold.velocity,
                pitch_amplitude_ratio: fold.pitch_amplitude_ratio,
                dof: fold.dof,
            });
            points[i].bifurcation.get_or_insert("fold");
        } else if let Some(found) = refined.or_else(|| {
            (unstable(&a.summary) != unstable(&b.summary)).then(|| crossing(&a.summary, &b.summary))
        }) {
            points[i].bifurcation.get_or_insert(found.kind);
            bifurcations.push(found);
        }
    }
    Branch {
        points,
        folds,
        bifurcations,
        stops,
        period_doublings,
    }
}

/// The multiplier that crossed the unit circle between `a` and `b` (the one of `b`'s
/// non-trivial multipliers whose modulus is nearest 1 on the other side of it from its
/// counterpart in `a`), its kind from its position, and where its modulus is 1.
fn crossing(a: &OrbitSummary, b: &OrbitSummary) -> Bifurcation {
    let modulus = |m: &[f64; 2]| (m[0] * m[0] + m[1] * m[1]).sqrt();
    let nearest = |s: &OrbitSummary| {
        s.multipliers
            .iter()
            .skip(1)
            .min_by(|x, y| {
                (modulus(x) - 1.0)
                    .abs()
                    .partial_cmp(&(modulus(y) - 1.0).abs())
                    .unwrap()
            })
            .copied()
            .unwrap_or([0.0, 0.0])
    };
    let (ma, mb) = (nearest(a), nearest(b));
    let kind = if mb[1].abs() > 1e-6 * modulus(&mb) {
        "neimark_sacker"
    } else if mb[0] < 0.0 {
        "period_doubling"
    } else {
        "branch_point"
    };
    let (ra, rb) = (modulus(&ma) - 1.0, modulus(&mb) - 1.0);
    let w = if ra != rb { ra / (ra - rb) } else { 0.5 };
    let w = w.clamp(0.0, 1.0);
    Bifurcation {
        kind,
        velocity: a.velocity + w * (b.velocity - a.velocity),
        pitch_amplitude_ratio: a.pitch_amplitude_ratio
            + w * (b.pitch_amplitude_ratio - a.pitch_amplitude_ratio),
        dof: a.dof,
    }
}

/// The extremum of the parabola `U(σ)` through three points, and `A(σ)` there (of the
/// switching output on `dof`); `None` when it lies further than the bracket's width outside
/// `bracket`, the arclengths of the two points between which the tangent's airspeed
/// component changes sign: `U(σ)` turns between them, and a vertex that far is an
/// extrapolation the points do not support (it came of a tangent mis-oriented past a
/// vanishing excursion: 42 widths out, 0.4 m/s below every point). A genuine fold next to
/// a grazing has its vertex just outside (the 21.2297 m/s fold of the two-output branch in
/// `tests/tests/continue_several.rs`: 0.07 widths), where the parabola's asymmetry error is.
fn vertex(
    s: [f64; 3],
    u: [f64; 3],
    a: [f64; 3],
    dof: NonlinearDof,
    bracket: (f64, f64),
) -> Option<Fold> {
    let fit = |y: [f64; 3]| {
        let (x0, x1, x2) = (s[0], s[1], s[2]);
        let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
        let p = (x2 * (y[1] - y[0]) + x1 * (y[0] - y[2]) + x0 * (y[2] - y[1])) / d;
        let q = (x2 * x2 * (y[0] - y[1]) + x1 * x1 * (y[2] - y[0]) + x0 * x0 * (y[1] - y[2])) / d;
        let r =
            (x1 * x2 * (x1 - x2) * y[0] + x2 * x0 * (x2 - x0) * y[1] + x0 * x1 * (x0 - x1) * y[2])
                / d;
        (p, q, r)
    };
    let (p, q, r) = fit(u);
    let sv = if p != 0.0 { -q / (2.0 * p) } else { s[1] };
    let (lo, hi) = (bracket.0.min(bracket.1), bracket.0.max(bracket.1));
    if !(2.0 * lo - hi..=2.0 * hi - lo).contains(&sv) {
        return None;
    }
    let (pa, qa, ra) = fit(a);
    Some(Fold {
        velocity: p * sv * sv + q * sv + r,
        pitch_amplitude_ratio: pa * sv * sv + qa * sv + ra,
        dof,
    })
}

#[cfg(test)]
mod vertex_tests {
    use super::*;

    /// Closed form: the parabola `U = 21 + (σ − c)²`, `A = 2 + σ` sampled at σ = 0, 0.1,
    /// 0.2, the turn bracketed by (0.1, 0.2): its vertex is `(c, 21, 2 + c)` to round-off
    /// (measured: the speed 7.1e-15, the amplitude 3.9e-14, at c = 0.29; allowed 5e-14 and
    /// 2e-13, 7× and 5×) while within one bracket width of the bracket
    /// (c = 0.15 inside, c = 0.29 by the limit), and no fold location beyond (c = 0.31, and
    /// c = −0.5 on the other side).
    #[test]
    fn a_fold_vertex_is_located_only_near_its_bracket() {
        let s = [0.0, 0.1, 0.2];
        let at = |c: f64| {
            let u = s.map(|x| 21.0 + (x - c) * (x - c));
            vertex(s, u, s.map(|x| 2.0 + x), NonlinearDof::Pitch, (0.1, 0.2))
        };
        for c in [0.15, 0.29] {
            let fold = at(c).unwrap_or_else(|| panic!("no fold at c = {c}"));
            assert!((fold.velocity - 21.0).abs() < 5e-14, "{fold:?}");
            assert!(
                (fold.pitch_amplitude_ratio - (2.0 + c)).abs() < 2e-13,
                "{fold:?}"
            );
        }
        for c in [0.31, -0.5] {
            assert!(at(c).is_none(), "c = {c}");
        }
    }
}

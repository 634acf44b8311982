//! Grazing: where an orbit's excursion touches a band edge and its segment signature
//! changes.
//!
//! Along a branch with a fixed signature every segment must stay in its region. Two things
//! end that, each measured by a margin that is positive on a true orbit, zero at grazing and
//! negative beyond it (where the shooting equations still have a smooth "virtual" solution:
//! the affine flows do not care about the regions):
//!
//! * **vanishing**: an excursion (a segment between two segments of one other region, e.g.
//!   the `L` of `G L G`) shrinks to a tangency with the edge; margin `τ_k / T`;
//! * **appearing**: an interior extremum of α inside a segment (e.g. the minimum of the `G`
//!   of `U G U`) reaches the edge of the next region; margin its distance to that edge / s.
//!
//! The extrema are the zeros of `α̇` on the segment's own affine flow, bracketed on 32
//! samples and refined by safeguarded Newton steps on the exact flow. The orbit's start
//! (a pitch maximum, where the first and last segments meet) is checked the same way, but a
//! contact there is not continued through: its excursion is split across the orbit's ends.
//!
//! The traversal (the second half of this file) carries a branch through a contact: the
//! contact located on the family smooth through it ([`past_appearing`], [`past_vanishing`]),
//! the branch re-segmented into its new signature beyond it, or restarted at another
//! maximum when the contact is at the orbit's start ([`rephased`]).

mod neutral;

use freeplay_ode::Region;
use nalgebra::DVector;

use super::arclength::{locate, Frame};
use super::orbit::{correct, edge, segment_flow, system_at, Orbit, Segment};
use super::ContinuationError;
use crate::aero::RationalApproximation;
use crate::statespace::StateSpace;
use crate::Airfoil;

/// Samples per segment on which the zeros of `α̇` are bracketed.
const SAMPLES: usize = 32;

/// What is about to change in an orbit's signature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Contact {
    /// Segment `segment`, an excursion between two segments of one region, shrinks.
    Vanishing {
        /// Its index.
        segment: usize,
    },
    /// An interior extremum of α in segment `segment` reaches the edge of region `into`.
    Appearing {
        /// Its index.
        segment: usize,
        /// The region beyond the edge.
        into: Region,
    },
    /// The excursion through the orbit's start (its first and last segments) or the start
    /// maximum itself reaches an edge.
    AtStart,
}

/// The smallest margin of an orbit and what it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Margin {
    /// Where.
    pub contact: Contact,
    /// The margin (positive on a true orbit).
    pub value: f64,
}

/// The state after `t` on `region`'s flow from `x`.
fn flow(ss: &StateSpace, region: Region, x: &DVector<f64>, t: f64) -> DVector<f64> {
    let (phi, gamma) = segment_flow(ss, region, t);
    phi * x + gamma
}

/// Samples `x(j τ / SAMPLES)`, `j = 0 … SAMPLES`, of `region`'s flow from `x`.
fn samples(ss: &StateSpace, region: Region, x: &DVector<f64>, tau: f64) -> Vec<DVector<f64>> {
    let (phi, gamma) = segment_flow(ss, region, tau / SAMPLES as f64);
    let mut out = vec![x.clone()];
    for _ in 0..SAMPLES {
        let next = &phi * out.last().unwrap() + &gamma;
        out.push(next);
    }
    out
}

/// The zero of `g(t) = row·x(t)` in `[lo, hi]` (`g(lo)`, `g(hi)` of opposite signs) on
/// `region`'s flow from `x`: Newton steps with `g' = row·(A x + b)`, kept inside the bracket
/// by bisection, to 1e-14 of the bracket.
fn zero_of(
    ss: &StateSpace,
    region: Region,
    x: &DVector<f64>,
    row: &DVector<f64>,
    level: f64,
    (mut lo, mut hi): (f64, f64),
) -> f64 {
    let (a, b) = ss.region(region);
    let g_lo = row.dot(&flow(ss, region, x, lo)) - level;
    let width = hi - lo;
    let mut t = 0.5 * (lo + hi);
    for _ in 0..60 {
        let y = flow(ss, region, x, t);
        let g = row.dot(&y) - level;
        if (g > 0.0) == (g_lo > 0.0) {
            lo = t;
        } else {
            hi = t;
        }
        let slope = row.dot(&(&a * &y + &b));
        let newton = t - g / slope;
        let next = if slope != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - t).abs() <= 1e-14 * width || hi - lo <= 1e-14 * width {
            return next;
        }
        t = next;
    }
    t
}

/// Interior extrema of α on segment `k` of `orbit`: `(time, α, is a maximum)`. The start
/// maximum (`t = 0` of the first segment, `t = τ` of the last) is not interior.
fn extrema(ss: &StateSpace, orbit: &Orbit, k: usize) -> Vec<(f64, f64, bool)> {
    let seg = orbit.segments[k];
    let x = &orbit.starts[k];
    let rate = &ss.outputs.band_rate;
    let xs = samples(ss, seg.region, x, seg.duration);
    let h = seg.duration / SAMPLES as f64;
    let mut g: Vec<f64> = xs.iter().map(|y| rate.dot(y)).collect();
    // α̇ is zero at the start maximum: just after it α̇ < 0, just before it α̇ > 0.
    if k == 0 {
        g[0] = -f64::MIN_POSITIVE;
    }
    if k + 1 == orbit.segments.len() {
        g[SAMPLES] = f64::MIN_POSITIVE;
    }
    let mut out = Vec::new();
    for j in 0..SAMPLES {
        if (g[j] > 0.0) != (g[j + 1] > 0.0) && g[j] != 0.0 {
            let t = zero_of(
                ss,
                seg.region,
                x,
                rate,
                0.0,
                (j as f64 * h, (j + 1) as f64 * h),
            );
            let alpha = ss.outputs.band.dot(&flow(ss, seg.region, x, t));
            out.push((t, alpha, g[j] > 0.0));
        }
    }
    out
}

/// The signed distance / s of an extremum of α in `region` to the edge it moves towards,
/// and the region beyond: a maximum towards the edge above it, a minimum towards the one
/// below; `None` when there is no edge that way (a maximum in `U`, a minimum in `L`).
fn extremum_margin(
    ss: &StateSpace,
    region: Region,
    alpha: f64,
    maximum: bool,
) -> Option<(f64, Region)> {
    let (lower, upper) = (ss.law.lower_edge(), ss.law.upper_edge());
    let exit = if maximum {
        region.rising_exit(lower, upper)
    } else {
        region.falling_exit(lower, upper)
    };
    exit.map(|exit| (exit.guard(alpha) / ss.gap, exit.to))
}

/// Every margin of `orbit` (see the module docs).
pub(crate) fn margins(ss: &StateSpace, orbit: &Orbit) -> Vec<Margin> {
    let seg = &orbit.segments;
    let s = seg.len();
    let period = orbit.period();
    let mut out = Vec::new();
    for k in 1..s.saturating_sub(1) {
        if seg[k - 1].region == seg[k + 1].region && seg[k].region != seg[k - 1].region {
            out.push(Margin {
                contact: Contact::Vanishing { segment: k },
                value: seg[k].duration / period,
            });
        }
    }
    if s >= 3 && seg[1].region == seg[s - 2].region && seg[0].region != seg[1].region {
        out.push(Margin {
            contact: Contact::AtStart,
            value: (seg[0].duration + seg[s - 1].duration) / period,
        });
    }
    let alpha0 = ss.outputs.band.dot(&orbit.starts[0]);
    if let Some((value, _)) = extremum_margin(ss, seg[0].region, alpha0, true) {
        out.push(Margin {
            contact: Contact::AtStart,
            value,
        });
    }
    for (k, segment) in seg.iter().enumerate() {
        for (_, alpha, maximum) in extrema(ss, orbit, k) {
            if let Some((value, into)) = extremum_margin(ss, segment.region, alpha, maximum) {
                out.push(Margin {
                    contact: Contact::Appearing { segment: k, into },
                    value,
                });
            }
        }
    }
    out
}

/// The smallest margin of `orbit`, if it has any.
pub(crate) fn nearest(ss: &StateSpace, orbit: &Orbit) -> Option<Margin> {
    margins(ss, orbit)
        .into_iter()
        .min_by(|a, b| a.value.total_cmp(&b.value))
}

/// The margin of `contact` on `orbit` (the smallest, when a segment has several extrema
/// towards the same edge); `None` when it no longer exists.
pub(crate) fn margin_of(ss: &StateSpace, orbit: &Orbit, contact: Contact) -> Option<f64> {
    margins(ss, orbit)
        .into_iter()
        .filter(|m| m.contact == contact)
        .map(|m| m.value)
        .reduce(f64::min)
}

/// The orbit `virtual_orbit` (a solution of the shooting equations just past the grazing of
/// `contact`, where that margin is negative) re-segmented into the signature it crossed
/// into, as a guess for Newton's method:
///
/// * vanishing segment `k` (its duration now negative): segments `k − 1 … k + 1` merge
///   into one of their common region, lasting `τ_{k−1} + τ_k + τ_{k+1}` (the two flows
///   differ by `O(τ_k³)` over so short a time);
/// * extremum appearing in segment `k`: it splits at the two times its flow crosses the
///   edge around the extremum into `r_k`, the new region, `r_k`.
///
/// `None` when the new signature is no freeplay orbit (one region only) or the crossing
/// times are not found.
pub(crate) fn resegment(ss: &StateSpace, virtual_orbit: &Orbit, contact: Contact) -> Option<Orbit> {
    let mut segments = virtual_orbit.segments.clone();
    let mut starts = virtual_orbit.starts.clone();
    match contact {
        Contact::AtStart => return None,
        Contact::Vanishing { segment: k } => {
            let duration =
                segments[k - 1].duration + segments[k].duration + segments[k + 1].duration;
            if duration <= 0.0 {
                return None;
            }
            segments[k - 1].duration = duration;
            segments.drain(k..=k + 1);
            starts.drain(k..=k + 1);
        }
        Contact::Appearing { segment: k, into } => {
            let seg = segments[k];
            let x = starts[k].clone();
            let level = edge(seg.region, into, &ss.law);
            let (t_extremum, _, _) = extrema(ss, virtual_orbit, k)
                .into_iter()
                .filter(|&(_, a, max)| {
                    extremum_margin(ss, seg.region, a, max).is_some_and(|(_, r)| r == into)
                })
                .min_by(|a, b| {
                    let m = |e: &(f64, f64, bool)| {
                        extremum_margin(ss, seg.region, e.1, e.2).map_or(f64::INFINITY, |m| m.0)
                    };
                    m(a).total_cmp(&m(b))
                })?;
            let c = &ss.outputs.band;
            let xs = samples(ss, seg.region, &x, seg.duration);
            let h = seg.duration / SAMPLES as f64;
            // The sign of α − level at the extremum (beyond the edge) and the crossings
            // of that level on either side of it.
            let side = (c.dot(&flow(ss, seg.region, &x, t_extremum)) - level).signum();
            let j_ext = ((t_extremum / h) as usize).min(SAMPLES - 1);
            let outside = |j: usize| (c.dot(&xs[j]) - level).signum() != side;
            let before = (0..=j_ext).rev().find(|&j| outside(j))?;
            let after = (j_ext + 1..=SAMPLES).find(|&j| outside(j))?;
            let t1 = zero_of(
                ss,
                seg.region,
                &x,
                c,
                level,
                (before as f64 * h, ((before + 1) as f64 * h).min(t_extremum)),
            );
            let t2 = zero_of(
                ss,
                seg.region,
                &x,
                c,
                level,
                (((after - 1) as f64 * h).max(t_extremum), after as f64 * h),
            );
            if !(t1 > 0.0 && t2 > t1 && t2 < seg.duration) {
                return None;
            }
            let pieces = [
                Segment {
                    region: seg.region,
                    duration: t1,
                },
                Segment {
                    region: into,
                    duration: t2 - t1,
                },
                Segment {
                    region: seg.region,
                    duration: seg.duration - t2,
                },
            ];
            segments.splice(k..=k, pieces);
            starts.splice(
                k + 1..k + 1,
                [flow(ss, seg.region, &x, t1), flow(ss, seg.region, &x, t2)],
            );
        }
    }
    let first = segments[0].region;
    if segments.iter().all(|s| s.region == first) {
        return None;
    }
    Some(Orbit {
        velocity: virtual_orbit.velocity,
        segments,
        starts,
    })
}

/// `orbit` started at another pitch maximum: the largest interior maximum of its segments
/// `1 … S − 2`. Its segment is split there, the segments rotated, and the old first and
/// last segments (one region) merged. `None` when no segment but the first and last has a
/// maximum. Used when the excursion through the start is about to graze: the new start
/// lies elsewhere, and the excursion becomes an interior segment.
pub(crate) fn rephase(ss: &StateSpace, orbit: &Orbit) -> Option<Orbit> {
    let s = orbit.segments.len();
    let (k, t) = (1..s.saturating_sub(1))
        .flat_map(|k| {
            extrema(ss, orbit, k)
                .into_iter()
                .filter(|e| e.2)
                .map(move |(t, alpha, _)| (k, t, alpha))
        })
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(k, t, _)| (k, t))?;
    let seg = orbit.segments[k];
    let x_max = flow(ss, seg.region, &orbit.starts[k], t);
    let mut segments = vec![Segment {
        region: seg.region,
        duration: seg.duration - t,
    }];
    let mut starts = vec![x_max];
    segments.extend_from_slice(&orbit.segments[k + 1..s - 1]);
    starts.extend_from_slice(&orbit.starts[k + 1..s]);
    segments.push(Segment {
        region: orbit.segments[0].region,
        duration: orbit.segments[s - 1].duration + orbit.segments[0].duration,
    });
    segments.extend_from_slice(&orbit.segments[1..k]);
    starts.extend_from_slice(&orbit.starts[1..k]);
    segments.push(Segment {
        region: seg.region,
        duration: t,
    });
    starts.push(orbit.starts[k].clone());
    Some(Orbit {
        velocity: orbit.velocity,
        segments,
        starts,
    })
}

// The traversal: a branch carried through a contact into its new signature.

/// Where the branch goes on after a grazing: the new family's frame, the point to step
/// from and its tangent, and a point past the grazing orbit to record first (with its
/// arclength from the grazing orbit), if any.
pub(super) struct Onward {
    pub(super) frame: Frame,
    pub(super) w: DVector<f64>,
    pub(super) t: DVector<f64>,
    pub(super) point: Option<(Orbit, f64)>,
}

/// A located grazing: the grazing orbit (its margin 0 to [`GRAZING_TOLERANCE`]; `None`
/// where the family ends before it, see [`past_vanishing`]), the arclength to it from the
/// last true orbit and the airspeed component of the tangent there; and the branch past it,
/// or why it ends there.
pub(super) struct Grazing {
    pub(super) orbit: Option<Orbit>,
    pub(super) sigma: f64,
    pub(super) speed_tangent: f64,
    pub(super) onward: Result<Onward, String>,
}

/// The margin to which a grazing is located: 1e-10 (of the period or of s), ten times the
/// noise of margins on orbits corrected to ~1e-11 of their size.
const GRAZING_TOLERANCE: f64 = 1e-10;

/// A vanishing excursion whose margin `τ_k / T` falls below this is removed before it
/// reaches zero (see [`past_vanishing`]).
const VANISHING: f64 = 0.02;

/// A frame, a point in its scaled unknowns and the unit tangent there.
type Reframed = (Frame, DVector<f64>, DVector<f64>);

/// The frame of `orbit`, its scaled unknowns and its unit tangent oriented so that the
/// airspeed moves the way `speed` (a tangent's airspeed component) says.
pub(super) fn reframe(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    orbit: &Orbit,
    speed: f64,
) -> Result<Option<Reframed>, ContinuationError> {
    let frame = Frame::of(orbit);
    let w = frame.sc.scaled(orbit);
    let mut seed = DVector::zeros(w.len());
    seed[w.len() - 1] = if speed < 0.0 { -1.0 } else { 1.0 };
    Ok(frame
        .tangent_at(airfoil, rfa, &w, &seed)?
        .map(|t| (frame, w, t)))
}

/// An extremum of α reaching an edge (`contact` appearing) between the true orbit `w` and
/// the corrected point `ds` along `t`, whose margin is `beyond < 0`: located by regula
/// falsi on the margin along the arclength (the family without the new segment is smooth
/// through the contact), then the family's solution a step `h` past it re-segmented into
/// the new signature ([`resegment`]) and corrected by Newton's method at its
/// airspeed. The orbit is continuous through grazing — the two regions' fields agree on
/// the edge and differ by `O(depth)` over the `O(√depth)` time of a shallow excursion — so
/// that solution is an `O(h^{3/2})` guess of the new family's orbit.
#[allow(clippy::too_many_arguments)]
pub(super) fn past_appearing(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    frame: &Frame,
    w: &DVector<f64>,
    t: &DVector<f64>,
    ds: f64,
    contact: Contact,
    beyond: f64,
) -> Result<Option<Grazing>, ContinuationError> {
    let m = w.len() - 1;
    let margin = |sigma: f64| -> Option<f64> {
        let (_, orbit, ss) = frame.point_at(airfoil, rfa, w, t, sigma)?;
        margin_of(&ss, &orbit, contact)
    };
    let Some(here) = margin(0.0).filter(|m| *m > 0.0) else {
        return Ok(None);
    };
    let Some(sigma) = locate(margin, (0.0, here), (ds, beyond), GRAZING_TOLERANCE) else {
        return Ok(None);
    };
    let Some((w_g, orbit, _)) = frame.point_at(airfoil, rfa, w, t, sigma) else {
        return Ok(None);
    };
    let t_g = frame
        .tangent_at(airfoil, rfa, &w_g, t)?
        .unwrap_or_else(|| t.clone());
    let mut onward = Err(format!(
        "grazing at {:.4} m/s: no orbit of the new signature past it",
        orbit.velocity
    ));
    {
        let mut h = (ds - sigma).max(0.5 * ds);
        for _ in 0..6 {
            if let Some((_, virtual_orbit, ss)) = frame.point_at(airfoil, rfa, &w_g, &t_g, h) {
                let Some(guess) = resegment(&ss, &virtual_orbit, contact) else {
                    break;
                };
                if let Ok(new) = correct(&ss, &guess) {
                    let valid = nearest(&ss, &new).map_or(true, |m| m.value > 0.0);
                    if valid && new.signature() != orbit.signature() {
                        if let Some((frame, w, t)) = reframe(airfoil, rfa, &new, t_g[m])? {
                            onward = Ok(Onward {
                                frame,
                                w,
                                t,
                                point: Some((new, h)),
                            });
                            break;
                        }
                    }
                }
            }
            h /= 2.0;
        }
    }
    Ok(Some(Grazing {
        orbit: Some(orbit),
        sigma,
        speed_tangent: t_g[m],
        onward,
    }))
}

/// An excursion `k` (`contact` vanishing) about to shrink to a tangency with its edge
/// beyond the true orbit `w` (tangent `t`). The family with the excursion is singular at
/// the contact — there the zero-length segment `τ_k = 0` solves the shooting equations of
/// any orbit through the edge, and `τ_k ∝ √|U − U_g|` — so the contact is located on the
/// family without it instead: the orbit at `w` re-segmented ([`resegment`]) and
/// corrected at its airspeed is that family's "virtual" orbit, whose extremum lies just
/// beyond the edge; it is followed the way the branch was going until that extremum's
/// margin changes sign (from `1e-4`, then 1.5 × the secant step to its zero, within
/// 1.1 … 4 times the last, up to 20 × `max_step`), then regula falsi. The branch goes on from the grazing orbit in the new signature.
///
/// Where that family cannot be followed to the contact because the orbit's other
/// excursion vanishes with it (a symmetric `U G L G` orbit shrinking onto the gap), the
/// branch ends at the gap system's neutral oscillation instead (`grazing/neutral.rs`).
pub(super) fn past_vanishing(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    frame: &Frame,
    w: &DVector<f64>,
    t: &DVector<f64>,
    k: usize,
    max_step: f64,
) -> Result<Option<Grazing>, ContinuationError> {
    match past_vanishing_merged(airfoil, rfa, frame, w, t, k, max_step)? {
        Some(found) => Ok(Some(found)),
        None => neutral::both_vanishing(airfoil, rfa, frame, w, t),
    }
}

/// A located grazing orbit is a true orbit when every margin but the grazing contact's is
/// above −this (the contact's own is within ~1e-10 of zero there; the case this guards, a
/// symmetric orbit of two outputs with one of its two vanishing excursions merged, has the
/// other's duration at −8e-3 of the period).
pub(super) const TRUE_ORBIT_MARGIN: f64 = 1e-6;

/// [`past_vanishing`] on the family without the excursion; `None` also when the located
/// grazing orbit is not a true orbit (another margin below −[`TRUE_ORBIT_MARGIN`]).
fn past_vanishing_merged(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    frame: &Frame,
    w: &DVector<f64>,
    t: &DVector<f64>,
    k: usize,
    max_step: f64,
) -> Result<Option<Grazing>, ContinuationError> {
    let m = w.len() - 1;
    let orbit = frame.sc.orbit(&frame.template, w);
    let ss = system_at(airfoil, rfa, orbit.velocity)?;
    let one_region = || {
        Err(format!(
            "grazing near {:.4} m/s: past it the orbit stays in one region (no freeplay limit cycle)",
            orbit.velocity
        ))
    };
    let Some(guess) = resegment(&ss, &orbit, Contact::Vanishing { segment: k }) else {
        return Ok(Some(Grazing {
            orbit: None,
            sigma: 0.0,
            speed_tangent: t[m],
            onward: one_region(),
        }));
    };
    let Ok(merged) = correct(&ss, &guess) else {
        return Ok(None);
    };
    let contact = Contact::Appearing {
        segment: k - 1,
        into: orbit.segments[k].region,
    };
    let Some((new_frame, w_m, t_m)) = reframe(airfoil, rfa, &merged, t[m])? else {
        return Ok(None);
    };
    let margin = |sigma: f64| -> Option<f64> {
        let (_, o, ss) = new_frame.point_at(airfoil, rfa, &w_m, &t_m, sigma)?;
        margin_of(&ss, &o, contact)
    };
    let Some(here) = margin_of(&ss, &merged, contact) else {
        return Ok(None);
    };
    let mut bracket = None;
    if here >= 0.0 {
        bracket = Some(0.0);
    } else {
        let (mut a, mut fa, mut b) = (0.0, here, 1e-4);
        while b <= 20.0 * max_step {
            let Some(fb) = margin(b) else {
                return Ok(None);
            };
            if fb >= 0.0 {
                bracket = locate(margin, (a, fa), (b, fb), GRAZING_TOLERANCE);
                break;
            }
            // 1.5 × the secant step to the zero while the margin rises, within 1.1 … 4 × b.
            let secant = if fb > fa {
                b + 1.5 * (b - a) * (-fb) / (fb - fa)
            } else {
                4.0 * b
            };
            (a, fa, b) = (b, fb, secant.clamp(1.1 * b, 4.0 * b));
        }
    }
    let Some(sigma) = bracket else {
        return Ok(None);
    };
    let Some((w_g, grazing_orbit, ss_g)) = new_frame.point_at(airfoil, rfa, &w_m, &t_m, sigma)
    else {
        return Ok(None);
    };
    // Not a true orbit when another contact is past its edge there.
    let past_edge = margins(&ss_g, &grazing_orbit)
        .iter()
        .any(|m| m.contact != contact && m.value < -TRUE_ORBIT_MARGIN);
    if past_edge {
        return Ok(None);
    }
    let Some(t_g) = new_frame.tangent_at(airfoil, rfa, &w_g, &t_m)? else {
        return Ok(None);
    };
    Ok(Some(Grazing {
        orbit: Some(grazing_orbit),
        sigma,
        speed_tangent: t_g[t_g.len() - 1],
        onward: Ok(Onward {
            frame: new_frame,
            w: w_g,
            t: t_g,
            point: None,
        }),
    }))
}

/// The contact of `margins` to act on before it is reached: a vanishing excursion, or the
/// start's excursion or maximum (`AtStart`), whose margin is below [`VANISHING`] and
/// smaller than on the previous point (`previous`).
pub(super) fn contact_soon(margins: &[Margin], previous: &[Margin]) -> Option<Contact> {
    margins.iter().find_map(|m| match m.contact {
        Contact::Vanishing { .. } | Contact::AtStart
            if m.value < VANISHING
                && previous
                    .iter()
                    .any(|p| p.contact == m.contact && p.value > m.value) =>
        {
            Some(m.contact)
        }
        _ => None,
    })
}

/// The true orbit at `w` started at another maximum ([`rephase`]), corrected, in
/// its own frame with its tangent oriented like `t` in airspeed; `None` if it has no
/// other maximum or its start is as near a contact.
pub(super) fn rephased(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    frame: &Frame,
    w: &DVector<f64>,
    t: &DVector<f64>,
) -> Result<Option<Reframed>, ContinuationError> {
    let orbit = frame.sc.orbit(&frame.template, w);
    let ss = system_at(airfoil, rfa, orbit.velocity)?;
    let Some(new) = rephase(&ss, &orbit).and_then(|o| correct(&ss, &o).ok()) else {
        return Ok(None);
    };
    let clear = margins(&ss, &new)
        .iter()
        .all(|m| m.contact != Contact::AtStart || m.value >= VANISHING);
    if !clear {
        return Ok(None);
    }
    reframe(airfoil, rfa, &new, t[t.len() - 1])
}

/// The interior extremum of α on segment `k` of `orbit` that moves towards the edge of
/// region `into` (the `Appearing { segment: k, into }` contact), the one nearest that
/// edge: its time from the segment's start, s, and its margin (its signed distance to the
/// edge over s). `None` when the segment has no such extremum. A boundary's grazing curve
/// starts from it.
pub(crate) fn extremum_towards(
    ss: &StateSpace,
    orbit: &Orbit,
    k: usize,
    into: Region,
) -> Option<(f64, f64)> {
    let region = orbit.segments[k].region;
    extrema(ss, orbit, k)
        .into_iter()
        .filter_map(|(t, alpha, maximum)| {
            extremum_margin(ss, region, alpha, maximum)
                .filter(|&(_, to)| to == into)
                .map(|(margin, _)| (t, margin))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

//! Grazing of an orbit with several switching outputs: margins that are positive on a true
//! orbit of its signature and change sign where an output's excursion touches an edge.
//!
//! As for one output (`grazing.rs`): a **vanishing** excursion (segment `k` between two
//! segments of one product region) has the margin `τ_k / T`; an **appearing** one, an
//! interior extremum of output `j` in segment `k` moving towards an edge of its band that
//! it has not crossed, the distance to that edge over the output's half-gap; and the
//! orbit's start (a maximum of output 0) the same distance for output 0. With several
//! outputs a segment between crossings of two different outputs may also shrink to zero
//! (a **corner**: both cross at once, then in the other order): margin `τ_k / T`.
//!
//! The second half re-segments an orbit across a contact, as `grazing.rs` does for one
//! output: an appearing extremum splits its segment at the output's two crossings of the
//! edge around it ([`split_appearing`]); a vanishing excursion merges with its neighbours
//! ([`merge_vanishing`]). At a corner the segment between the crossing of output `i`
//! (entering it) and of output `j` (leaving it) is replaced by the one where output `i` is
//! still in its previous region and output `j` already in its next: beyond the corner `j`
//! crosses first, then `i` ([`swap_corner`]). The start's contact is not carried through.

use freeplay_ode::Region;

use super::multi_orbit::{
    junction, output_count, output_dof, output_law, output_row, MultiOrbit, MultiSegment,
};
use super::multi_summary::{extrema, flow_to};
use crate::statespace::StateSpace;

/// Where a margin is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MultiContact {
    /// Segment `segment`, an excursion of output `output` between two segments of one
    /// product region, shrinks.
    Vanishing {
        /// Its index.
        segment: usize,
        /// The output whose excursion it is.
        output: usize,
    },
    /// An interior extremum of output `output` in segment `segment` nears an edge.
    Appearing {
        /// The segment.
        segment: usize,
        /// The output.
        output: usize,
        /// A maximum (else a minimum).
        maximum: bool,
    },
    /// The start maximum of output 0 nears an edge.
    AtStart,
    /// Segment `segment`, between two crossings of different outputs, shrinks: where its
    /// duration reaches 0 both outputs cross at once (a corner of two edges), and beyond
    /// it the crossings come in the other order (the signature changes without grazing).
    Corner {
        /// Its index.
        segment: usize,
    },
}

/// A margin and what it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MultiMargin {
    pub contact: MultiContact,
    pub value: f64,
}

/// The signed distance over `s` of an extremum of value `v` in region `r` to the edge it
/// moves towards (a maximum up, a minimum down), `None` when there is none (a maximum
/// above the band, a minimum below it).
fn towards_edge(r: Region, v: f64, maximum: bool, lower: f64, upper: f64, s: f64) -> Option<f64> {
    match (r, maximum) {
        (Region::Gap, true) => Some((upper - v) / s),
        (Region::Lower, true) => Some((lower - v) / s),
        (Region::Gap, false) => Some((v - lower) / s),
        (Region::Upper, false) => Some((v - upper) / s),
        _ => None,
    }
}

/// Every margin of `orbit` on `ss` (for each contact the smallest).
pub(crate) fn multi_margins(ss: &StateSpace, orbit: &MultiOrbit) -> Vec<MultiMargin> {
    let s = orbit.segments.len();
    let period = orbit.period();
    let mut out: Vec<MultiMargin> = Vec::new();
    let mut push =
        |contact: MultiContact, value: f64| match out.iter_mut().find(|m| m.contact == contact) {
            Some(m) => m.value = m.value.min(value),
            None => out.push(MultiMargin { contact, value }),
        };
    for k in 1..s.saturating_sub(1) {
        let (before, here, after) = (
            &orbit.segments[k - 1].regions,
            &orbit.segments[k].regions,
            &orbit.segments[k + 1].regions,
        );
        if before == after {
            if let Some(output) = (0..here.len()).find(|&j| here[j] != before[j]) {
                push(
                    MultiContact::Vanishing { segment: k, output },
                    orbit.segments[k].duration / period,
                );
            }
        } else {
            push(
                MultiContact::Corner { segment: k },
                orbit.segments[k].duration / period,
            );
        }
    }
    for j in 0..output_count(ss) {
        let law = output_law(ss, j);
        let (lower, upper, half) = (law.lower_edge(), law.upper_edge(), law.half_gap);
        for k in 0..s {
            let r = orbit.segments[k].regions[j];
            for e in extrema(ss, orbit, k, j) {
                if let Some(v) = towards_edge(r, e.value, e.maximum, lower, upper, half) {
                    push(
                        MultiContact::Appearing {
                            segment: k,
                            output: j,
                            maximum: e.maximum,
                        },
                        v,
                    );
                }
            }
        }
    }
    let law = ss.law;
    let v0 = output_row(ss, 0).dot(&orbit.starts[0]);
    let r0 = orbit.segments[0].regions[0];
    if let Some(v) = towards_edge(
        r0,
        v0,
        true,
        law.lower_edge(),
        law.upper_edge(),
        law.half_gap,
    ) {
        push(MultiContact::AtStart, v);
    }
    out
}

/// The margin of `contact` on `orbit`, if it has one.
pub(crate) fn margin_of(ss: &StateSpace, orbit: &MultiOrbit, contact: MultiContact) -> Option<f64> {
    multi_margins(ss, orbit)
        .into_iter()
        .find(|m| m.contact == contact)
        .map(|m| m.value)
}

/// The DOF name of the output at stake in `contact`.
pub(crate) fn contact_dof(ss: &StateSpace, contact: MultiContact) -> &'static str {
    match contact {
        MultiContact::Vanishing { output, .. } | MultiContact::Appearing { output, .. } => {
            output_dof(ss, output).name()
        }
        MultiContact::AtStart | MultiContact::Corner { .. } => output_dof(ss, 0).name(),
    }
}

// Re-segmenting across a contact.

/// Samples per segment on which an output's crossings of a level are bracketed.
const CROSSING_SAMPLES: usize = 64;

/// The edge `(level, region beyond)` that an extremum of output `j` in region `r` moves
/// towards (a maximum up, a minimum down); `None` when there is none.
fn exit_of(ss: &StateSpace, j: usize, r: Region, maximum: bool) -> Option<(f64, Region)> {
    let law = output_law(ss, j);
    let (lower, upper) = (law.lower_edge(), law.upper_edge());
    let exit = if maximum {
        r.rising_exit(lower, upper)
    } else {
        r.falling_exit(lower, upper)
    };
    exit.map(|e| (e.edge, e.to))
}

/// The time in `[lo, hi]` where `g(t) = c·x(t) − level` on the flow of `regions` from `x`
/// changes sign (`g(lo)`, `g(hi)` of opposite signs), by 47 bisections (to 1e-14 of the
/// bracket): a guess Newton's method on the shooting equations then corrects.
fn crossing(
    ss: &StateSpace,
    (regions, x): (&[Region], &nalgebra::DVector<f64>),
    (c, level): (&nalgebra::DVector<f64>, f64),
    (mut lo, mut hi): (f64, f64),
) -> f64 {
    let g = |t: f64| c.dot(&flow_to(ss, regions, x, t)) - level;
    let below = g(lo) < 0.0;
    let width = hi - lo;
    // 47 halvings: below 1e-14 of the bracket.
    for _ in 0..47 {
        let mid = 0.5 * (lo + hi);
        if (g(mid) < 0.0) == below {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    debug_assert!(hi - lo <= 1e-14 * width);
    0.5 * (lo + hi)
}

/// `orbit`, a solution of the shooting equations just past the appearing contact
/// (`segment`, `output`, `maximum`), where the extremum lies beyond its edge: that segment
/// split at the two times its flow crosses the edge around the extremum into
/// `r, r', r` (`r'` the output's region beyond the edge), a guess for Newton's method on
/// the new signature (the orbit is continuous through grazing: the flows of `r` and `r'`
/// agree on the edge). `None` when the extremum is not beyond the edge or the crossings
/// are not inside the segment.
pub(crate) fn split_appearing(
    ss: &StateSpace,
    orbit: &MultiOrbit,
    (segment, output, maximum): (usize, usize, bool),
) -> Option<MultiOrbit> {
    let k = segment;
    let seg = &orbit.segments[k];
    let x = &orbit.starts[k];
    let (level, into) = exit_of(ss, output, seg.regions[output], maximum)?;
    let beyond = |v: f64| if maximum { v > level } else { v < level };
    let top = extrema(ss, orbit, k, output)
        .into_iter()
        .filter(|e| e.maximum == maximum && beyond(e.value))
        .max_by(|a, b| (a.value - level).abs().total_cmp(&(b.value - level).abs()))?;
    let c = output_row(ss, output);
    let h = seg.duration / CROSSING_SAMPLES as f64;
    let inside = |i: usize| !beyond(c.dot(&flow_to(ss, &seg.regions, x, i as f64 * h)));
    let i_top = ((top.t / h) as usize).min(CROSSING_SAMPLES - 1);
    let before = (0..=i_top).rev().find(|&i| inside(i))?;
    let after = (i_top + 1..=CROSSING_SAMPLES).find(|&i| inside(i))?;
    let on = (seg.regions.as_slice(), x);
    let t1 = crossing(
        ss,
        on,
        (c, level),
        (before as f64 * h, ((before + 1) as f64 * h).min(top.t)),
    );
    let t2 = crossing(
        ss,
        on,
        (c, level),
        (((after - 1) as f64 * h).max(top.t), after as f64 * h),
    );
    if !(t1 > 0.0 && t2 > t1 && t2 < seg.duration) {
        return None;
    }
    let mut regions = seg.regions.clone();
    regions[output] = into;
    let piece = |regions: &[Region], duration: f64| MultiSegment {
        regions: regions.to_vec(),
        duration,
    };
    let pieces = [
        piece(&seg.regions, t1),
        piece(&regions, t2 - t1),
        piece(&seg.regions, seg.duration - t2),
    ];
    let mut segments = orbit.segments.clone();
    let mut starts = orbit.starts.clone();
    segments.splice(k..=k, pieces);
    starts.splice(
        k + 1..k + 1,
        [
            flow_to(ss, &seg.regions, x, t1),
            flow_to(ss, &seg.regions, x, t2),
        ],
    );
    Some(MultiOrbit {
        velocity: orbit.velocity,
        segments,
        starts,
    })
}

/// `orbit` with its vanishing excursion `segment` (between two segments of one product
/// region) merged with its neighbours into one segment of their region lasting
/// `τ_{k−1} + τ_k + τ_{k+1}` (the flows differ by `O(τ_k³)` over so short an excursion),
/// and the contact of the merged family that the excursion becomes: the output's extremum
/// in the merged segment `k − 1` moving towards the edge it crossed (a maximum when the
/// excursion went up). `None` when the merged orbit stays in one product region.
pub(crate) fn merge_vanishing(
    orbit: &MultiOrbit,
    segment: usize,
    output: usize,
) -> Option<(MultiOrbit, MultiContact)> {
    let k = segment;
    let mut segments = orbit.segments.clone();
    let mut starts = orbit.starts.clone();
    let up = segments[k].regions[output].index() > segments[k - 1].regions[output].index();
    segments[k - 1].duration += segments[k].duration + segments[k + 1].duration;
    segments.drain(k..=k + 1);
    starts.drain(k..=k + 1);
    if segments.iter().all(|s| s.regions == segments[0].regions) {
        return None;
    }
    let contact = MultiContact::Appearing {
        segment: k - 1,
        output,
        maximum: up,
    };
    let merged = MultiOrbit {
        velocity: orbit.velocity,
        segments,
        starts,
    };
    Some((merged, contact))
}

/// `orbit` with every excursion of `vanishing` (`(segment, output)`, distinct segments)
/// merged by [`merge_vanishing`], the latest segment first so that the earlier indices
/// hold (a symmetric orbit's two excursions vanish at once), and the contacts of the merged
/// family they become, each named by its segment in the merged orbit. `None` when a merge
/// leaves one product region.
pub(crate) fn merge_all_vanishing(
    orbit: &MultiOrbit,
    vanishing: &[(usize, usize)],
) -> Option<(MultiOrbit, Vec<MultiContact>)> {
    let mut order = vanishing.to_vec();
    order.sort_by_key(|&(segment, _)| std::cmp::Reverse(segment));
    let mut merged = orbit.clone();
    let mut contacts = Vec::new();
    for &(segment, output) in &order {
        let (next, contact) = merge_vanishing(&merged, segment, output)?;
        merged = next;
        contacts.push(contact);
    }
    // Each merge of an earlier segment removed two segments before the later contacts.
    let earlier = |k: usize| 2 * order.iter().filter(|&&(j, _)| j < k).count();
    let contacts = order
        .iter()
        .zip(contacts)
        .map(|(&(k, _), contact)| match contact {
            MultiContact::Appearing {
                output, maximum, ..
            } => MultiContact::Appearing {
                segment: k - 1 - earlier(k),
                output,
                maximum,
            },
            other => other,
        })
        .collect();
    Some((merged, contacts))
}

/// `orbit` (a solution just past the appearing `contact`) with every extremum beyond its
/// edge split out ([`split_appearing`], the latest segment first so that the earlier
/// indices hold): `contact`'s, and any other that crossed with it (a symmetric orbit's
/// maximum and minimum graze at once). `None` when `contact` is not beyond its edge or a
/// split fails.
pub(crate) fn split_crossed(
    ss: &StateSpace,
    orbit: &MultiOrbit,
    contact: (usize, usize, bool),
) -> Option<MultiOrbit> {
    let mut crossed: Vec<(usize, usize, bool)> = multi_margins(ss, orbit)
        .iter()
        .filter(|m| m.value < 0.0)
        .filter_map(|m| match m.contact {
            MultiContact::Appearing {
                segment,
                output,
                maximum,
            } => Some((segment, output, maximum)),
            _ => None,
        })
        .collect();
    if !crossed.contains(&contact) {
        return None;
    }
    crossed.sort_by_key(|c| std::cmp::Reverse(c.0));
    crossed
        .into_iter()
        .try_fold(orbit.clone(), |o, c| split_appearing(ss, &o, c))
}

/// `orbit`, a solution of the shooting equations just past the corner at `segment` (the
/// old signature's "virtual" orbit, the segment's duration `τ_k < 0`), with that segment
/// replaced by the one of the crossings' other order: segment `k` (regions `r_k`) lies
/// between the crossing of output `i` (`r_{k−1} → r_k`) and of output `j`
/// (`r_k → r_{k+1}`, `j ≠ i`); the new segment `k` has output `j` in `r_{k+1}`'s region
/// and every other output in `r_{k−1}`'s (so output `j` crosses into it, output `i` out of
/// it). Durations: `τ_{k−1} + τ_k`, `−τ_k`, `τ_{k+1} + τ_k` (the period unchanged: the
/// virtual orbit reaches output `j`'s edge `|τ_k|` before output `i`'s, and the fields of
/// all four product regions agree at the corner, so the true orbit does the same to first
/// order), the starts flowed from `x_{k−1}`: a guess for Newton's method on the new
/// signature. `None` when the segment is not between crossings of two different outputs,
/// its duration is not negative or a neighbour would not keep a positive duration.
pub(crate) fn swap_corner(
    ss: &StateSpace,
    orbit: &MultiOrbit,
    segment: usize,
) -> Option<MultiOrbit> {
    let k = segment;
    if k == 0 || k + 1 >= orbit.segments.len() {
        return None;
    }
    let (before, here, after) = (
        &orbit.segments[k - 1],
        &orbit.segments[k],
        &orbit.segments[k + 1],
    );
    let (i, _) = junction(ss, &before.regions, &here.regions)?;
    let (j, _) = junction(ss, &here.regions, &after.regions)?;
    let tau = here.duration;
    if i == j || !(tau < 0.0 && before.duration + tau > 0.0 && after.duration + tau > 0.0) {
        return None;
    }
    let mut regions = before.regions.clone();
    regions[j] = after.regions[j];
    let x_k = flow_to(
        ss,
        &before.regions,
        &orbit.starts[k - 1],
        before.duration + tau,
    );
    let x_next = flow_to(ss, &regions, &x_k, -tau);
    let mut segments = orbit.segments.clone();
    let mut starts = orbit.starts.clone();
    segments[k - 1].duration += tau;
    segments[k] = MultiSegment {
        regions,
        duration: -tau,
    };
    segments[k + 1].duration += tau;
    starts[k] = x_k;
    starts[k + 1] = x_next;
    Some(MultiOrbit {
        velocity: orbit.velocity,
        segments,
        starts,
    })
}

/// `orbit` (a solution just past the corner at `segment`) with every corner whose duration
/// is negative swapped ([`swap_corner`]): `segment`'s, and any other that passed with it (a
/// symmetric orbit's two corners at once; a swap keeps the segment count, so the indices
/// hold). `None` when `segment`'s is not negative or a swap fails.
pub(crate) fn swap_crossed_corners(
    ss: &StateSpace,
    orbit: &MultiOrbit,
    segment: usize,
) -> Option<MultiOrbit> {
    let crossed: Vec<usize> = multi_margins(ss, orbit)
        .iter()
        .filter(|m| m.value < 0.0)
        .filter_map(|m| match m.contact {
            MultiContact::Corner { segment } => Some(segment),
            _ => None,
        })
        .collect();
    if !crossed.contains(&segment) {
        return None;
    }
    crossed
        .into_iter()
        .try_fold(orbit.clone(), |o, k| swap_corner(ss, &o, k))
}

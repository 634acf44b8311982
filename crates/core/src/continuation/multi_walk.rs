//! Continuation in airspeed of an orbit with several switching outputs: the
//! pseudo-arclength steps of `course.rs` on the shooting equations of `multi_orbit.rs`,
//! folds and multipliers through the unit circle found between the points as for one
//! output (`branch.rs`), and grazing of any output located and carried through into the
//! new signature (`multi_grazing.rs`), as is a corner, where two outputs reach their edges
//! at once (the segment between their crossings swapped for the other order).

use nalgebra::DVector;

use super::arclength::{locate, Frame};
use super::branch::{assemble, Branch};
use super::course::{both_ways, run, Corrected, Course, Step, Visit};
use super::grazing::TRUE_ORBIT_MARGIN;
use super::multi_grazing::{
    contact_dof, margin_of, merge_all_vanishing, multi_margins, split_crossed,
    swap_crossed_corners, MultiContact, MultiMargin,
};
use super::multi_orbit::{correct_multi, multi_system_at, MultiOrbit};
use super::multi_summary::{summarize_multi, Amplitudes};
use super::options::ContinuationOptions;
use super::ContinuationError;
use crate::aero::RationalApproximation;
use crate::statespace::StateSpace;
use crate::Airfoil;

/// A branch of orbits with several switching outputs: the branch (output 0's summaries,
/// signatures of every output, folds, bifurcations, stops) and every point's amplitudes
/// of each output, in the branch's point order.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiBranch {
    /// The branch.
    pub branch: Branch,
    /// Each point's amplitudes.
    pub amplitudes: Vec<Amplitudes>,
    /// The located grazing orbits (and corners), in the order found: forward, then
    /// backward.
    pub grazing_orbits: Vec<MultiOrbit>,
}

/// The margin to which a grazing is located (as for one output: ten times the noise of
/// margins on corrected orbits).
const GRAZING_TOLERANCE: f64 = 1e-10;

/// A vanishing excursion whose margin `τ_k / T` falls below this, and is falling, stops
/// the branch before the family turns singular (`τ_k ∝ √|U − U_g|` there).
const VANISHING: f64 = 0.02;

/// Follow the corrected `start` both ways in airspeed by pseudo-arclength continuation
/// (as [`super::follow`]: step doubled after ≤ 3 Newton iterations, halved after a
/// failure). Folds are where the tangent's airspeed component changes sign, other
/// bifurcations where the count of multipliers outside the unit circle changes (kind from
/// the crossing multiplier: period doubling, Neimark–Sacker, branch point; not refined, no
/// switch onto a doubled branch). A grazing of any output is located by regula falsi on
/// its margin along the arclength (to 1e-10), recorded as a `grazing` point, and the
/// branch goes on in the new signature as for one output: past an extremum reaching its
/// edge, the segment split at the output's two crossings of that edge a step beyond the
/// contact; before an excursion vanishes, the excursion merged into its neighbours and the
/// contact located on the family without it. A direction stops at the speed range, after
/// `max_points`, when the step falls below `min_step`, at a contact at the orbit's start,
/// or where no orbit of the new signature is found past a grazing or a corner. A corner (a
/// segment `k` between crossings of two different outputs `i` then `j` shrinking to zero:
/// both at their edges at once) is located as a grazing is (its margin `τ_k / T`, to
/// 1e-10), recorded as a `grazing` point, and carried through: a step beyond it the
/// family's "virtual" orbit (`τ_k < 0`) has segment `k` replaced by output `i` still in its
/// previous region and output `j` already in its next (`j` crossing first), durations
/// `τ_{k−1} + τ_k`, `−τ_k`, `τ_{k+1} + τ_k`, corrected by Newton's method and kept when
/// every margin is positive; the monodromy is continuous there (every field continuous at
/// both edges: no saltation), and so are the multipliers.
pub fn follow_multi(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    start: &MultiOrbit,
    options: &ContinuationOptions,
) -> Result<MultiBranch, ContinuationError> {
    options.validate()?;
    super::require_freeplay(airfoil)?;
    let (frame, w0, t0) = Frame::start(airfoil, rfa, start)?;
    let m = w0.len() - 1;
    let ss0 = multi_system_at(airfoil, rfa, start.velocity)?;
    let (first, first_amplitudes) = summarize_multi(&ss0, start)?;
    let mut sides = Vec::new();
    let mut side_amplitudes = Vec::new();
    let mut grazing_orbits = Vec::new();
    let stops = both_ways(|direction| {
        let mut walk = MultiWalk {
            course: Course::new((airfoil, rfa, options), direction, &frame, (&w0, &t0)),
            margins: multi_margins(&ss0, start),
            amplitudes: Vec::new(),
            grazing_orbits: Vec::new(),
        };
        let stop = run(&mut walk)?;
        grazing_orbits.append(&mut walk.grazing_orbits);
        sides.push(walk.course.steps);
        side_amplitudes.push(walk.amplitudes);
        Ok(stop)
    })?;
    let branch = assemble(&sides, Step::start(first, t0[m]), stops, Vec::new());
    let mut amplitudes: Vec<Amplitudes> = side_amplitudes[1].iter().rev().cloned().collect();
    amplitudes.push(first_amplitudes);
    amplitudes.extend(side_amplitudes[0].iter().cloned());
    Ok(MultiBranch {
        branch,
        amplitudes,
        grazing_orbits,
    })
}

/// One direction of [`follow_multi`]: its [`Course`], the margins of the last point,
/// every accepted point's amplitudes and the located grazing orbits.
struct MultiWalk<'a> {
    course: Course<'a, MultiOrbit>,
    margins: Vec<MultiMargin>,
    amplitudes: Vec<Amplitudes>,
    grazing_orbits: Vec<MultiOrbit>,
}

impl<'a> Visit<'a, MultiOrbit> for MultiWalk<'a> {
    fn course(&mut self) -> &mut Course<'a, MultiOrbit> {
        &mut self.course
    }

    fn visit(&mut self, point: Corrected<MultiOrbit>) -> Result<Option<String>, ContinuationError> {
        let (w_new, iterations, orbit, ss) = point;
        let margins = multi_margins(&ss, &orbit);
        let crossed = margins
            .iter()
            .filter(|c| c.value < 0.0)
            .filter(|c| {
                self.margins
                    .iter()
                    .any(|p| p.contact == c.contact && p.value > 0.0)
            })
            .min_by(|a, b| a.value.total_cmp(&b.value))
            .copied();
        if let Some(c) = crossed {
            return self.grazing(c);
        }
        let Some(t_new) = self.course.tangent_at(&w_new)? else {
            return Ok(Some("singular tangent".into()));
        };
        let (summary, amplitudes) = summarize_multi(&ss, &orbit)?;
        let (ds, speed) = (self.course.ds, t_new[t_new.len() - 1]);
        self.course.push(summary, ds, speed, false, None);
        self.amplitudes.push(amplitudes);
        let soon: Vec<MultiContact> = margins
            .iter()
            .filter(|m| {
                matches!(
                    m.contact,
                    MultiContact::Vanishing { .. } | MultiContact::AtStart
                ) && m.value < VANISHING
                    && self
                        .margins
                        .iter()
                        .any(|p| p.contact == m.contact && p.value > m.value)
            })
            .map(|m| m.contact)
            .collect();
        // Every excursion about to vanish (a symmetric orbit's two vanish at once).
        let vanishing: Vec<(usize, usize)> = soon
            .iter()
            .filter_map(|c| match *c {
                MultiContact::Vanishing { segment, output } => Some((segment, output)),
                _ => None,
            })
            .collect();
        self.margins = margins;
        self.course.advance(w_new, t_new, iterations);
        match soon.first().copied() {
            Some(MultiContact::Vanishing { .. }) => self.past_vanishing(&vanishing),
            Some(contact) => Ok(Some(format!(
                "grazing ahead of the {} output near {:.3} m/s ({}: an excursion about to vanish, not continued through; signature {})",
                contact_dof(&ss, contact),
                orbit.velocity,
                describe(contact),
                orbit.signature()
            ))),
            None => Ok(None),
        }
    }
}

impl MultiWalk<'_> {
    /// The contact `c` crossed between the last point and the next: located by regula
    /// falsi on its margin along the arclength and recorded as a grazing point. An
    /// appearing extremum and a corner are carried through ([`MultiWalk::past_contact`]);
    /// at the start's contact the direction stops (`Some` reason).
    fn grazing(&mut self, c: MultiMargin) -> Result<Option<String>, ContinuationError> {
        let Some(here) = self
            .margins
            .iter()
            .find(|p| p.contact == c.contact)
            .map(|p| p.value)
        else {
            return Ok(Some(
                "grazing (its margin was not measured on the last point)".into(),
            ));
        };
        let course = &self.course;
        let point = |sigma: f64| course.correct(&(&course.w + &course.t * sigma));
        let margin = |sigma: f64| {
            let (_, _, orbit, ss) = point(sigma)?;
            margin_of(&ss, &orbit, c.contact)
        };
        let located = locate(margin, (0.0, here), (course.ds, c.value), GRAZING_TOLERANCE)
            .and_then(|sigma| point(sigma).map(|p| (sigma, p)));
        let Some((sigma, (_, _, orbit, ss))) = located else {
            return Ok(Some(format!(
                "grazing ({}) after {:.3} m/s: the contact could not be located",
                describe(c.contact),
                course
                    .frame
                    .sc
                    .orbit(&course.frame.template, &course.w)
                    .velocity
            )));
        };
        let w_g = course.frame.sc.scaled(&orbit);
        let t_g = course.tangent_at(&w_g)?;
        let speed = t_g
            .as_ref()
            .map_or(course.t[course.t.len() - 1], |t| t[t.len() - 1]);
        self.record(&ss, &orbit, sigma, speed, true)?;
        self.grazing_orbits.push(orbit.clone());
        let what = match c.contact {
            MultiContact::Corner { .. } => "a corner".to_string(),
            other => format!("grazing of the {} output", contact_dof(&ss, other)),
        };
        let stop = format!(
            "{what} at {:.4} m/s ({}; signature {})",
            orbit.velocity,
            describe(c.contact),
            orbit.signature()
        );
        match (c.contact, t_g) {
            (
                MultiContact::Appearing {
                    segment,
                    output,
                    maximum,
                },
                Some(t_g),
            ) => {
                let contact = (segment, output, maximum);
                let split = |ss: &StateSpace, o: &MultiOrbit| split_crossed(ss, o, contact);
                let onward = self.past_contact((w_g, t_g), sigma, split)?;
                Ok((!onward).then(|| format!("{stop}: no orbit of the new signature past it")))
            }
            (MultiContact::Corner { segment }, Some(t_g)) => {
                let swap = |ss: &StateSpace, o: &MultiOrbit| swap_crossed_corners(ss, o, segment);
                let onward = self.past_contact((w_g, t_g), sigma, swap)?;
                Ok((!onward).then(|| format!("{stop}: no orbit of the new signature past it")))
            }
            _ => Ok(Some(format!("{stop}: not continued through"))),
        }
    }

    /// Record the orbit `orbit` (system `ss`) `increment` along the arclength with the
    /// tangent's airspeed component `speed`, a grazing orbit or not.
    fn record(
        &mut self,
        ss: &StateSpace,
        orbit: &MultiOrbit,
        increment: f64,
        speed: f64,
        grazing: bool,
    ) -> Result<(), ContinuationError> {
        let (summary, amplitudes) = summarize_multi(ss, orbit)?;
        self.course.push(summary, increment, speed, grazing, None);
        self.amplitudes.push(amplitudes);
        Ok(())
    }

    /// Go on in the family of `orbit` (system `ss`) from it, the tangent oriented so that
    /// the airspeed moves the way `speed` says; `false` when its tangent is singular.
    fn reframe(
        &mut self,
        ss: &StateSpace,
        orbit: &MultiOrbit,
        speed: f64,
    ) -> Result<bool, ContinuationError> {
        let frame = Frame::of(orbit);
        let w = frame.sc.scaled(orbit);
        let mut seed = DVector::zeros(w.len());
        seed[w.len() - 1] = speed.signum();
        let c = &self.course;
        let Some(t) = frame.tangent_at(c.airfoil, c.rfa, &w, &seed)? else {
            return Ok(false);
        };
        self.margins = multi_margins(ss, orbit);
        self.course.frame = frame;
        self.course.w = w;
        self.course.t = t;
        Ok(true)
    }

    /// Past the grazing orbit `w_g` (tangent `t_g`, `sigma` from the last point) of an
    /// appearing extremum or a corner: the family's "virtual" solution a step `h` beyond it
    /// (from the rest of the step, at least half the step; halved up to 5 times)
    /// re-segmented by `resegment` (an appearing extremum: split at the output's edge
    /// crossings of every extremum beyond its edge there, [`split_crossed`]; a corner: its
    /// segment swapped for the crossings' other order, [`swap_crossed_corners`]; a
    /// symmetric orbit meets two contacts at once) and corrected at its airspeed, kept when
    /// every margin of it is positive (a true orbit of the new signature): recorded, and
    /// the branch goes on in its family. `false` when none is.
    fn past_contact(
        &mut self,
        (w_g, t_g): (DVector<f64>, DVector<f64>),
        sigma: f64,
        resegment: impl Fn(&StateSpace, &MultiOrbit) -> Option<MultiOrbit>,
    ) -> Result<bool, ContinuationError> {
        let (airfoil, rfa) = (self.course.airfoil, self.course.rfa);
        let mut h = (self.course.ds - sigma).max(0.5 * self.course.ds);
        for _ in 0..6 {
            let beyond = self.course.frame.point_at(airfoil, rfa, &w_g, &t_g, h);
            if let Some((_, virtual_orbit, ss)) = beyond {
                let Some(guess) = resegment(&ss, &virtual_orbit) else {
                    return Ok(false);
                };
                let corrected = correct_multi(&ss, &guess);
                if let Ok(new) = corrected {
                    let valid = multi_margins(&ss, &new).iter().all(|m| m.value > 0.0);
                    let speed = t_g[t_g.len() - 1];
                    if valid && self.reframe(&ss, &new, speed)? {
                        let speed = self.course.t[self.course.t.len() - 1];
                        self.record(&ss, &new, h, speed, false)?;
                        return Ok(true);
                    }
                }
            }
            h /= 2.0;
        }
        Ok(false)
    }

    /// The excursions `vanishing` (`(segment, output)`, the first the one named in a stop)
    /// about to vanish past the last point (a true orbit, `τ_k / T` below [`VANISHING`]
    /// and falling; a symmetric orbit's two at once): the family with them is singular at
    /// the contact (`τ_k ∝ √|U − U_g|`), so the contact is located on the family without
    /// them. The last orbit with all of them merged ([`merge_all_vanishing`]; merging one of
    /// a symmetric pair leaves the other's duration negative, an orbit of no true family)
    /// and corrected at its airspeed is that family's "virtual" orbit, its extrema just
    /// beyond their edges; it is followed the way the branch was going, in steps from 1e-4
    /// doubling up to 20 × `max_step`, until the least of those extrema's margins turns
    /// positive, then regula falsi locates the grazing orbit, recorded when every other
    /// margin of it is positive (a true orbit); the branch goes on from it.
    fn past_vanishing(
        &mut self,
        vanishing: &[(usize, usize)],
    ) -> Result<Option<String>, ContinuationError> {
        let (segment, output) = vanishing[0];
        let c = &self.course;
        let (airfoil, rfa) = (c.airfoil, c.rfa);
        let orbit = c.frame.sc.orbit(&c.frame.template, &c.w);
        let ss = multi_system_at(airfoil, rfa, orbit.velocity)?;
        let stop = |why: &str| -> Result<Option<String>, ContinuationError> {
            Ok(Some(format!(
                "grazing of the {} output near {:.4} m/s (segment {segment} vanishing): {why}",
                contact_dof(&ss, MultiContact::Vanishing { segment, output }),
                orbit.velocity
            )))
        };
        let Some((guess, contacts)) = merge_all_vanishing(&orbit, vanishing) else {
            return stop("past it the orbit stays in one region");
        };
        let Ok(merged) = correct_multi(&ss, &guess) else {
            return stop("the orbit without the excursion is not found");
        };
        let least = |ss: &StateSpace, o: &MultiOrbit| {
            contacts
                .iter()
                .map(|&c| margin_of(ss, o, c))
                .try_fold(f64::INFINITY, |m, v| v.map(|v| m.min(v)))
        };
        let Some(here) = least(&ss, &merged) else {
            return stop("the orbit without the excursion has no extremum there");
        };
        let speed = c.t[c.t.len() - 1];
        if !self.reframe(&ss, &merged, speed)? {
            return stop("the family without the excursion has a singular tangent");
        }
        let c = &self.course;
        let point = |s: f64| c.frame.point_at(airfoil, rfa, &c.w, &c.t, s);
        let margin = |s: f64| point(s).and_then(|(_, o, ss)| least(&ss, &o));
        let mut sigma = (here >= 0.0).then_some(0.0);
        let (mut a, mut fa, mut b) = (0.0, here, 1e-4);
        while sigma.is_none() && b <= 20.0 * c.options.max_step {
            let Some(fb) = margin(b) else { break };
            if fb >= 0.0 {
                sigma = locate(margin, (a, fa), (b, fb), GRAZING_TOLERANCE);
                break;
            }
            (a, fa, b) = (b, fb, 2.0 * b);
        }
        let Some((w_g, grazing_orbit, ss_g)) = sigma.and_then(point) else {
            return stop("the grazing orbit could not be located");
        };
        let past_edge = multi_margins(&ss_g, &grazing_orbit)
            .iter()
            .any(|m| !contacts.contains(&m.contact) && m.value < -TRUE_ORBIT_MARGIN);
        if past_edge {
            return stop(
                "at the grazing orbit another contact is past its edge (not a true orbit)",
            );
        }
        let Some(t_g) = c.tangent_at(&w_g)? else {
            return stop("singular tangent at the grazing orbit");
        };
        let speed = t_g[t_g.len() - 1];
        self.record(&ss_g, &grazing_orbit, sigma.unwrap_or(0.0), speed, true)?;
        self.margins = multi_margins(&ss_g, &grazing_orbit);
        self.grazing_orbits.push(grazing_orbit);
        self.course.w = w_g;
        self.course.t = t_g;
        Ok(None)
    }
}

/// What a contact is, in words.
fn describe(contact: MultiContact) -> String {
    match contact {
        MultiContact::Vanishing { segment, .. } => format!("segment {segment} vanishing"),
        MultiContact::Appearing {
            segment, maximum, ..
        } => format!(
            "a {} in segment {segment} touching an edge",
            if maximum { "maximum" } else { "minimum" }
        ),
        MultiContact::AtStart => "the start maximum touching an edge".into(),
        MultiContact::Corner { segment } => {
            format!("segment {segment} vanishing: two outputs crossing their edges at once")
        }
    }
}

//! Periodic orbits of the freeplay system by multiple shooting on its exact segment flows,
//! their Floquet multipliers, and their continuation in airspeed.
//!
//! A periodic orbit is a sequence of segments, each inside one region `r_k` (upper `U`,
//! gap `G`, lower `L`) for a time `τ_k`, joined on the band edges `α = ±s`. Inside a region
//! the flow is affine and closed-form, `y_k = Φ_k(τ_k) x_k + Γ_k(τ_k)` (the exponential of
//! the augmented matrix, as the exact propagator uses). With the segment start states
//! `x_0 … x_{S−1}` and durations `τ_0 … τ_{S−1}` as unknowns, the orbit solves
//!
//! * continuity: `y_k − x_{k+1} = 0` (`x_S ≡ x_0`), `S·n` equations;
//! * switching: `c·y_k = ±s` at the `S − 1` interior junctions (the edge between `r_k` and
//!   `r_{k+1}`);
//! * phase: `α̇(x_0) = 0` — the orbit starts at a pitch maximum, inside a region, so the
//!   last segment's end is not a switching point.
//!
//! That is `S(n + 1)` equations in `S(n + 1)` unknowns, with the analytic Jacobian
//! `∂y_k/∂x_k = Φ_k`, `∂y_k/∂τ_k = A_k y_k + b_k` (the vector field at the segment's end);
//! the airspeed enters through `A_r(U)`, `b_r(U)` and is differentiated by central
//! differences. Newton's method corrects an orbit at fixed airspeed ([`correct`]);
//! pseudo-arclength continuation follows it in airspeed through folds ([`follow`]).
//!
//! **Floquet multipliers.** The monodromy matrix is `M = Φ_{S−1} ⋯ Φ_1 Φ_0`. No saltation
//! matrix appears at the junctions because the freeplay moment `K_α(α ∓ s)` vanishes on
//! `α = ±s`: the fields of the two regions agree there, so the saltation matrix
//! `I + (f_{k+1} − f_k)∇gᵀ/(∇g·f_k)` is the identity. One multiplier is 1 (the phase
//! direction); the orbit is stable when all others lie inside the unit circle.
//!
//! **Starts.** [`orbit_from_run`] cuts a settled time response at the band edges (stable
//! orbits only: a response settles on attractors). [`orbit_from_df`] reaches unstable ones
//! too: the describing-function LCO of amplitude `A` at its speed `U_DF` ([`df_lco`]) gives
//! the first harmonic `α = A·s·cos ωt`, lifted to the full state by the eigenvector of the
//! equivalent linear system `A_gap + N(A)(A_engaged − A_gap)` for its eigenvalue nearest
//! `iω_DF`; its segments `U G L G U` end at `cos ωt = ±1/A`. Newton corrects it at `U_DF`;
//! where the exact family does not reach `U_DF` (the DF's minimum speed lies below the
//! exact fold) the corrector instead holds `α(x_0) = A·s` and solves for the airspeed — a
//! bordered system like the pseudo-arclength corrector's, well posed through the fold since
//! the amplitude is monotone there.
//!
//! **Grazing.** A branch keeps its signature only while every segment stays in its region.
//! Each corrected point is checked by margins that are positive on a true orbit: the
//! duration `τ_k / T` of an excursion between two segments of one region, and the distance
//! (over s) to the next edge of every interior extremum of α on each segment's own affine
//! flow. Where a margin would change sign the orbit grazes an edge and the signature
//! changes, e.g. `U G U G` ↔ `U G`. The family *without* the segment at stake is smooth
//! through the contact (its shooting equations do not care that its extremum crosses the
//! edge: a "virtual" orbit beyond it); the family *with* it is singular there (a zero-length
//! segment solves the equations of any orbit through the edge, and `τ_k ∝ √|U − U_g|`). So
//! the contact is always located on the former, by regula falsi on the extremum's margin
//! along the arclength, to 1e-10 of s: an appearing extremum on the branch's own family,
//! a vanishing excursion on the family it merges into (re-segmented and corrected at the
//! last true point, where its extremum lies just beyond the edge, then followed until it
//! is on it). The grazing orbit is reported as a `grazing` point and bifurcation, and the
//! branch goes on in the new signature — an appearing extremum's segment is split at its
//! two edge crossings a step past the contact and corrected by Newton's method at that
//! airspeed. No saltation arises at grazing either (the fields agree on the edge), and the
//! orbit changes only by `O(ΔU^{3/2})` across it: the branch is continuous and smooth in
//! amplitude, its multipliers continuous. An excursion through the orbit's start is first
//! moved into the interior by starting the orbit at its largest other maximum. A branch
//! ends at a grazing past which the orbit would stay in one region (a linear system's
//! oscillation, at that region's flutter speed).
//!
//! **Several nonlinearities.** A model with two switches on two outputs (the classified
//! nonlinearity's first): its orbits ([`MultiOrbit`], `multi_orbit.rs`) have one region per
//! output per segment, a junction where one output crosses its edge, the same phase,
//! Jacobian and monodromy (no saltation: every law is continuous at its edges); they start
//! from a settled run ([`multi_orbit_from_run`]) or from the multi-input describing
//! function's first harmonic ([`multi_orbit_from_df`]) and are followed by the same corrector
//! ([`follow_multi`]: folds and multiplier crossings as below, grazing of any output located
//! and carried through into the new signature, a corner located and carried through with
//! its segment swapped for the crossings' other order). The residual, Newton, the corrector and the step loop (`course.rs`) are generic
//! over `shooting.rs`'s trait; the one-output numbers are unchanged by it.
//!
//! **Period doubling.** A real multiplier through −1 is located by regula falsi on
//! `|μ| − 1` along the arclength ([`Branch::period_doublings`]); [`period_doubled`] switches
//! there onto the period-`2T` family (see `doubling.rs`: the null vector of the doubled
//! shooting Jacobian, whose first block is the −1 eigenvector `v`, and the corrector from
//! `x₀ + ε v` on the hyperplane normal to it), which [`follow_period_doubling`] continues.

mod arclength;
pub mod boundary;
mod branch;
mod course;
mod doubling;
mod family;
mod grazing;
mod multi_df_start;
mod multi_family;
mod multi_grazing;
mod multi_orbit;
mod multi_start;
mod multi_summary;
mod multi_walk;
mod options;
mod orbit;
mod shooting;
mod start;
mod walk;

#[cfg(test)]
mod flap_tests;
#[cfg(test)]
mod multi_corner_tests;
#[cfg(test)]
mod multi_df_tests;
#[cfg(test)]
mod multi_tests;
#[cfg(test)]
mod test_flows;
#[cfg(test)]
mod tests;

pub use branch::{follow, Bifurcation, Branch, BranchPoint, Fold};
pub use doubling::{doubled, follow_period_doubling, lap_difference, period_doubled};
pub use family::{
    family, BranchFacts, DoubledBranch, DoubledBranchSummary, DoublingOrigin, Family, FamilyReport,
    FirstBranchSummary, NumberedSummary, PointRow, Start, SwitchFailure,
};
pub use multi_df_start::{df_start, multi_df_lco_with, multi_orbit_from_df, DfStartPath};
pub use multi_family::{multi_family, several_nonlinearities};
pub use multi_orbit::{
    correct_multi, monodromy_multi, multipliers_multi, MultiOrbit, MultiSegment,
};
pub use multi_start::multi_orbit_from_run;
pub use multi_summary::{summarize_multi, Amplitudes, DofAmplitude};
pub use multi_walk::{follow_multi, MultiBranch};
pub use options::ContinuationOptions;
pub use orbit::{correct, monodromy, multipliers, summarize, Orbit, OrbitSummary, Segment};
pub use start::{df_lco, df_lco_with, orbit_from_df, orbit_from_run, DfLco};

use thiserror::Error;

/// Why `spec` has no freeplay limit cycle to continue, or `None` when it has a freeplay
/// law: no nonlinearity at all (neither `freeplay` nor `nonlinearities`), a zero gap, or a
/// law whose stiffness is the same in every region (`inner_stiffness_ratio` 1: the
/// restoring moment K·x plus a constant is linear, whose only periodic motions are the
/// neutral oscillations at the flutter speed; the continuation would follow them as a
/// branch of spurious folds). The law is the classified nonlinearity's
/// ([`crate::ModelSpec::nonlinearity`]: pitch, or a flap hinge); the message names its
/// field, `freeplay.…` or `nonlinearities[i].…`.
pub fn linear_law(spec: &crate::ModelSpec) -> Option<String> {
    let Some((_, fp)) = spec.nonlinearity() else {
        return Some(
            "the model has no \"freeplay\" (continuation follows freeplay limit cycles)".into(),
        );
    };
    let field = if spec.freeplay.is_some() {
        "freeplay".to_string()
    } else {
        format!("nonlinearities[{}]", spec.classified_index())
    };
    let (gap_field, gap) = fp.gap_field();
    if fp.inner_stiffness_ratio() == 1.0 {
        return Some(format!(
            "{field}.inner_stiffness_ratio is 1: the restoring moment has the same stiffness inside and outside the gap, a linear law with no freeplay limit cycle to continue (continuation follows freeplay limit cycles; {gap_field} {gap})"
        ));
    }
    if gap == 0.0 {
        return Some(format!(
            "{field}.{gap_field} is 0: no gap, a linear law with no freeplay limit cycle to continue"
        ));
    }
    None
}

/// [`linear_law`] as an error of the option `freeplay`.
fn require_freeplay(airfoil: &crate::Airfoil) -> Result<(), ContinuationError> {
    match linear_law(&airfoil.spec) {
        Some(problem) => Err(ContinuationError::Option {
            field: if airfoil.spec.nonlinearities.is_some() {
                "nonlinearities"
            } else {
                "freeplay"
            },
            problem,
        }),
        None => Ok(()),
    }
}

/// Errors of orbit correction and continuation.
#[derive(Debug, Error)]
pub enum ContinuationError {
    /// Building the system failed.
    #[error(transparent)]
    Model(#[from] crate::ModelError),
    /// Simulating the starting response failed.
    #[error(transparent)]
    Simulation(#[from] crate::simulate::SimulationError),
    /// The starting response did not settle on a periodic orbit.
    #[error("no periodic orbit to start from: {0}")]
    NoOrbit(String),
    /// Newton's method did not converge.
    #[error("Newton's method did not converge at U = {velocity} m/s: residual {residual:e} after {iterations} iterations")]
    NotConverged {
        /// Airspeed, m/s.
        velocity: f64,
        /// Final scaled residual.
        residual: f64,
        /// Iterations taken.
        iterations: usize,
    },
    /// An option is out of range.
    #[error("{field} {problem}")]
    Option {
        /// The option.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
}

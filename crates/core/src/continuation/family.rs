//! A limit-cycle family: the branch through a starting orbit and, if asked, the
//! period-doubled branches born on it, with their summaries and numbering as reported.

use serde::Serialize;

use super::{
    follow, follow_period_doubling, orbit_from_df, orbit_from_run, Bifurcation, Branch,
    BranchPoint, ContinuationError, ContinuationOptions, DfLco, Fold, Orbit,
};
use crate::aero::RationalApproximation;
use crate::model::NonlinearDof;
use crate::response::ResponseOptions;
use crate::Airfoil;

fn is_pitch(dof: &NonlinearDof) -> bool {
    *dof == NonlinearDof::Pitch
}

/// Where a family's first branch starts. Serialized as `{"from_run": {"velocity",
/// "a0_ratio"}}` or `{"from_df": DfLco}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Start {
    /// The orbit a time response (the default 2-s record) settles on.
    #[serde(rename = "from_run")]
    Run {
        /// Airspeed, m/s.
        velocity: f64,
        /// The switching DOF's initial displacement over its half-gap (α₀/s for pitch,
        /// β₀/s for a flap hinge).
        a0_ratio: f64,
    },
    /// A describing-function LCO.
    #[serde(rename = "from_df")]
    Df(DfLco),
}

impl Start {
    /// The airspeed of the start, m/s.
    pub fn velocity(&self) -> f64 {
        match self {
            Start::Run { velocity, .. } => *velocity,
            Start::Df(df) => df.velocity,
        }
    }

    /// The airspeed range continued when none is given: 0.5·U to 1.5·U of the start's U.
    pub fn default_speed_range(&self) -> (f64, f64) {
        let u = self.velocity();
        (0.5 * u, 1.5 * u)
    }

    /// The starting orbit: the settled time response, or the DF LCO corrected.
    pub fn orbit(
        &self,
        airfoil: &Airfoil,
        rfa: &RationalApproximation,
    ) -> Result<Orbit, ContinuationError> {
        super::require_freeplay(airfoil)?;
        match self {
            Start::Run { velocity, a0_ratio } => orbit_from_run(
                airfoil,
                rfa,
                *velocity,
                *a0_ratio,
                &ResponseOptions::default(),
            ),
            Start::Df(df) => orbit_from_df(airfoil, rfa, df),
        }
    }
}

/// A period-doubled branch and where it was born.
#[derive(Debug, Clone, PartialEq)]
pub struct DoubledBranch {
    /// Airspeed of the period doubling it was born at, m/s.
    pub born: f64,
    /// Period there of the orbit that doubled, s.
    pub period: f64,
    /// The branch of period-2T orbits.
    pub branch: Branch,
}

/// A period doubling whose doubled branch could not be switched onto.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwitchFailure {
    /// Airspeed of the period doubling, m/s.
    pub velocity: f64,
    /// Why the switch failed.
    pub error: String,
}

/// A limit-cycle family: the branch through the start and the period-doubled branches.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// Where the first branch starts.
    pub start: Start,
    /// The first branch.
    pub branch: Branch,
    /// The period-doubled branches, in the order of their period doublings on the first.
    pub doubled: Vec<DoubledBranch>,
    /// The switches that failed; `None` when period doublings were not followed.
    pub switch_failures: Option<Vec<SwitchFailure>>,
    /// With several nonlinearities, every point's amplitude of each output, in the first
    /// branch's point order ([`super::multi_family`]); `None` with one.
    pub amplitudes: Option<Vec<super::Amplitudes>>,
    /// With several nonlinearities and a describing-function start, how its orbit was
    /// reached ([`super::multi_orbit_from_df`]); `None` otherwise.
    pub df_start: Option<super::DfStartPath>,
}

/// Continue the family through `orbit` (the start's, see [`Start::orbit`]) both ways in
/// airspeed and, with `follow_doublings`, switch at every period doubling found onto the
/// period-2T branch and continue it too. A switch that finds no doubled orbit is recorded
/// in [`Family::switch_failures`], not fatal: the first branch stands.
pub fn family(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    start: Start,
    orbit: &Orbit,
    options: &ContinuationOptions,
    follow_doublings: bool,
) -> Result<Family, ContinuationError> {
    let branch = follow(airfoil, rfa, orbit, options)?;
    let mut doubled = Vec::new();
    let mut failures = Vec::new();
    if follow_doublings {
        for pd in &branch.period_doublings {
            match follow_period_doubling(airfoil, rfa, pd, options) {
                Ok(b) => doubled.push(DoubledBranch {
                    born: pd.velocity,
                    period: pd.period(),
                    branch: b,
                }),
                Err(e) => failures.push(SwitchFailure {
                    velocity: pd.velocity,
                    error: e.to_string(),
                }),
            }
        }
    }
    Ok(Family {
        start,
        branch,
        doubled,
        switch_failures: follow_doublings.then_some(failures),
        amplitudes: None,
        df_start: None,
    })
}

/// What every branch summary holds: folds, bifurcations, lowest LCO speed, stops.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchFacts<'a> {
    /// Turning points in airspeed.
    pub folds: &'a [Fold],
    /// Every bifurcation found, folds included.
    pub bifurcations: &'a [Bifurcation],
    /// The lowest airspeed on the branch, m/s.
    pub lowest_lco_speed: Option<f64>,
    /// Why each direction stopped.
    pub stops: &'a [String],
}

impl<'a> BranchFacts<'a> {
    /// Of `branch`.
    pub fn of(branch: &'a Branch) -> BranchFacts<'a> {
        BranchFacts {
            folds: &branch.folds,
            bifurcations: &branch.bifurcations,
            lowest_lco_speed: branch.lowest_speed(),
            stops: &branch.stops,
        }
    }
}

/// The first branch's summary: its start and facts, and the failed switches when period
/// doublings were followed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstBranchSummary<'a> {
    /// Where it starts.
    pub start: &'a Start,
    /// The DOF of the switching output, whose amplitudes the report gives (`"dof"`, only
    /// when it is not pitch: a pitch model's report is as before).
    #[serde(skip_serializing_if = "is_pitch")]
    pub dof: NonlinearDof,
    /// Folds, bifurcations, lowest speed, stops.
    #[serde(flatten)]
    pub facts: BranchFacts<'a>,
    /// The switches onto doubled branches that failed (only when they were followed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period_doubling_switch_failures: Option<&'a [SwitchFailure]>,
    /// How a describing-function start with several nonlinearities reached its orbit
    /// (`"first_harmonic"` or `"time_response"`; only then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub df_start: Option<super::DfStartPath>,
}

/// Where a doubled branch was born: the period doubling on branch `branch`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DoublingOrigin {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// Period of the orbit that doubled, s.
    pub period: f64,
    /// The number of the branch it lies on.
    pub branch: u32,
}

/// A doubled branch's summary: where it was born and its facts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DoubledBranchSummary<'a> {
    /// The period doubling it was born at.
    pub period_doubling_of: DoublingOrigin,
    /// Folds, bifurcations, lowest speed, stops.
    #[serde(flatten)]
    pub facts: BranchFacts<'a>,
}

/// A doubled branch's summary with the branch's own number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NumberedSummary<'a> {
    /// The branch's number.
    pub branch: u32,
    /// Its summary.
    #[serde(flatten)]
    pub summary: DoubledBranchSummary<'a>,
}

/// One point of a branch as reported: the point (without its multipliers, which
/// [`OrbitSummary`](super::OrbitSummary) does not serialize) and the number of its branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointRow<'a> {
    /// The branch's number.
    pub branch: u32,
    /// The point.
    #[serde(flatten)]
    pub point: &'a BranchPoint,
    /// With several nonlinearities, the amplitude of each output (`"amplitudes"`, keyed
    /// by DOF; absent with one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitudes: Option<&'a super::Amplitudes>,
}

/// The report of a family (`freeplay continue --json`): the first branch's summary, every
/// point of every branch, the doubled branches' summaries and the first branch's file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyReport<'a> {
    /// The first branch's summary.
    #[serde(flatten)]
    pub summary: FirstBranchSummary<'a>,
    /// The points of the first branch, then of each doubled branch.
    pub points: Vec<PointRow<'a>>,
    /// The doubled branches' summaries.
    pub period_doubled: Vec<NumberedSummary<'a>>,
    /// The first branch's file, when written.
    pub output: Option<String>,
}

impl Family {
    /// The number of branch `i` (0 the first, `i` ≥ 1 the `i`-th doubled one) when the
    /// first is numbered `first`: the doubled branches follow it, `first + i`. The caller
    /// checks that the last one fits ([`Family::last_number`]).
    pub fn number(first: u32, i: usize) -> u32 {
        first + i as u32
    }

    /// The number of the family's last branch when the first is numbered `first`, `None`
    /// when it does not fit in a `u32` (`first + doubled branches` > 2³² − 1).
    pub fn last_number(&self, first: u32) -> Option<u32> {
        first.checked_add(u32::try_from(self.doubled.len()).ok()?)
    }

    /// The first branch's summary.
    pub fn summary(&self) -> FirstBranchSummary<'_> {
        FirstBranchSummary {
            start: &self.start,
            dof: self
                .branch
                .points
                .first()
                .map_or(NonlinearDof::Pitch, |p| p.summary.dof),
            facts: BranchFacts::of(&self.branch),
            period_doubling_switch_failures: self.switch_failures.as_deref(),
            df_start: self.df_start,
        }
    }

    /// The summary of doubled branch `i` (from 0) when the first branch is numbered `first`.
    pub fn doubled_summary(&self, i: usize, first: u32) -> DoubledBranchSummary<'_> {
        let d = &self.doubled[i];
        DoubledBranchSummary {
            period_doubling_of: DoublingOrigin {
                velocity: d.born,
                period: d.period,
                branch: first,
            },
            facts: BranchFacts::of(&d.branch),
        }
    }

    /// The report with the first branch numbered `first` and written to `output`, if it
    /// was.
    pub fn report(&self, first: u32, output: Option<String>) -> FamilyReport<'_> {
        let branches = std::iter::once(&self.branch).chain(self.doubled.iter().map(|d| &d.branch));
        FamilyReport {
            summary: self.summary(),
            points: branches
                .enumerate()
                .flat_map(|(i, b)| {
                    let number = Family::number(first, i);
                    let amplitudes = self.amplitudes.as_deref().filter(|_| i == 0);
                    b.points.iter().enumerate().map(move |(k, point)| PointRow {
                        branch: number,
                        point,
                        amplitudes: amplitudes.and_then(|a| a.get(k)),
                    })
                })
                .collect(),
            period_doubled: (0..self.doubled.len())
                .map(|i| NumberedSummary {
                    branch: Family::number(first, i + 1),
                    summary: self.doubled_summary(i, first),
                })
                .collect(),
            output,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::OrbitSummary;

    fn branch(velocity: f64, signature: &str) -> Branch {
        let summary = OrbitSummary {
            velocity,
            period: 0.01,
            frequency_hz: 100.0,
            pitch_amplitude_ratio: 2.0,
            max_alpha_ratio: 2.0,
            min_alpha_ratio: -2.0,
            signature: signature.into(),
            multipliers: vec![[1.0, 0.0], [-0.5, 0.0]],
            stable: true,
            max_multiplier_modulus: 0.5,
            state: vec![0.1, 0.2],
            dof: NonlinearDof::Pitch,
        };
        Branch {
            points: vec![BranchPoint {
                point: 0,
                summary,
                bifurcation: None,
            }],
            folds: Vec::new(),
            bifurcations: Vec::new(),
            stops: vec!["max_points".into()],
            period_doublings: Vec::new(),
        }
    }

    /// The doubled branches are numbered after the first, each summary names the first as
    /// its parent, the rows carry their branch's number and no multipliers, and the failed
    /// switches are reported only when doublings were followed.
    #[test]
    fn the_report_numbers_the_doubled_branches_after_the_first() {
        let mut family = Family {
            start: Start::Run {
                velocity: 150.0,
                a0_ratio: 1.0,
            },
            branch: branch(150.0, "U G"),
            doubled: vec![DoubledBranch {
                born: 160.5,
                period: 0.012,
                branch: branch(161.0, "U G U G"),
            }],
            switch_failures: None,
            amplitudes: None,
            df_start: None,
        };
        let v = serde_json::to_value(family.report(3, Some("out".into()))).unwrap();
        assert_eq!(v["start"]["from_run"]["a0_ratio"], 1.0);
        assert_eq!(v["lowest_lco_speed"], 150.0);
        assert!(v.get("period_doubling_switch_failures").is_none());
        let rows = v["points"].as_array().unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(
            (&rows[0]["branch"], &rows[1]["branch"]),
            (&3.into(), &4.into())
        );
        assert!(rows.iter().all(|r| r.get("multipliers").is_none()));
        assert_eq!(rows[1]["signature"], "U G U G");
        let doubled = &v["period_doubled"][0];
        assert_eq!(doubled["branch"], 4);
        assert_eq!(doubled["period_doubling_of"]["branch"], 3);
        assert_eq!(doubled["period_doubling_of"]["velocity"], 160.5);
        assert_eq!(v["output"], "out");
        family.switch_failures = Some(vec![SwitchFailure {
            velocity: 170.0,
            error: "no orbit".into(),
        }]);
        let v = serde_json::to_value(family.summary()).unwrap();
        assert_eq!(v["period_doubling_switch_failures"][0]["velocity"], 170.0);
        assert_eq!(Family::number(3, 2), 5);
    }
}

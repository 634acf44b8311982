//! One grid point: its shared parts (each model's airfoil and Roger fit, one state space
//! per model and velocity) and its response, classified, as a map row; a task's points in
//! order, following a bifurcation branch from one speed's final state to the next.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

use freeplay_classify::ResponseClass;
use freeplay_core::family::ModelFamily;
use freeplay_core::model::MachSpec;
use freeplay_core::response::{reference_angle, respond, respond_from, Response};
use freeplay_core::run::{displaced_start, dof_amplitudes};
use freeplay_core::simulate::SimulationError;
use freeplay_core::statespace::StateSpace;
use freeplay_core::Airfoil;
use freeplay_core::ModelError;
use nalgebra::DVector;

use super::Observer;
use crate::dataset::{BifurcationRow, MapRow, Status};
use crate::error::SweepError;
use crate::faults::{Faults, InjectionMode};
use crate::plan::{Branch, Point, Task};
use crate::spec::Sweep;

/// The shared work: each model's airfoil and Roger fit built once per distinct value of
/// what they depend on ([`ModelFamily`]), and one state-space system per model and
/// velocity, built on first use.
/// Why a model's shared parts at one airspeed could not be built (cached with them: the
/// same error for every point that needs them).
#[derive(Debug, Clone, thiserror::Error)]
pub(super) enum SetupError {
    /// The model's airfoil (structure, modes, aerodynamics).
    #[error("model: {0}")]
    Model(ModelError),
    /// The Roger fit at this airspeed's Mach number.
    #[error("aerodynamic fit at U = {velocity}: {source}")]
    Fit { velocity: f64, source: ModelError },
    /// The state space at this airspeed.
    #[error("state space at U = {velocity}: {source}")]
    StateSpace { velocity: f64, source: ModelError },
}

/// Why a point failed (its row's `error` column is this error's text).
#[derive(Debug, thiserror::Error)]
enum PointError {
    /// Its model or airspeed could not be set up.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The time response failed.
    #[error(transparent)]
    Response(#[from] SimulationError),
    /// The fault-isolation tests' injected error.
    #[error("injected error (test hook)")]
    Injected,
}

pub(super) struct Aero<'a> {
    sweep: &'a Sweep,
    pub(super) family: ModelFamily,
    /// Index `variant · velocities + velocity`.
    systems: Vec<OnceLock<Result<Arc<StateSpace>, SetupError>>>,
}

impl<'a> Aero<'a> {
    /// The shared parts of `sweep`'s models, built on first use. With `check_first`, the
    /// first model's fit at a fixed Mach number is built now: when it fails the run stops
    /// before anything is written (a resume with nothing to compute skips it).
    pub(super) fn new(sweep: &'a Sweep, check_first: bool) -> Result<Aero<'a>, SweepError> {
        let family = ModelFamily::new();
        let first = &sweep.variants[0].model;
        if let (true, MachSpec::Fixed(m)) = (check_first, first.aero.mach) {
            family
                .airfoil(first)
                .and_then(|a| family.rational_fit(&a, m))
                .map_err(SweepError::Fit)?;
        }
        Ok(Aero {
            sweep,
            family,
            systems: (0..sweep.variants.len() * sweep.velocities.len())
                .map(|_| OnceLock::new())
                .collect(),
        })
    }

    /// The airfoil of model `variant`.
    fn airfoil(&self, variant: usize) -> Result<Arc<Airfoil>, SetupError> {
        self.family
            .airfoil(&self.sweep.variants[variant].model)
            .map_err(SetupError::Model)
    }

    pub(super) fn system(&self, variant: usize, vi: usize) -> Result<Arc<StateSpace>, SetupError> {
        let sweep = self.sweep;
        self.systems[variant * sweep.velocities.len() + vi]
            .get_or_init(|| {
                let u = sweep.velocities[vi];
                let model = &sweep.variants[variant].model;
                let airfoil = self.airfoil(variant)?;
                let rfa = self
                    .family
                    .rational_fit(&airfoil, airfoil.mach_at(u))
                    .map_err(|source| SetupError::Fit {
                        velocity: u,
                        source,
                    })?;
                // Every nonlinearity of the variant's model: the classified one switched by
                // the structure, the others as secondary springs (as `freeplay simulate`;
                // with one, `Airfoil::system_with`'s system bit for bit).
                let secondary: Vec<_> = model
                    .secondary_nonlinearities()
                    .into_iter()
                    .map(|(dof, law)| (dof, law.law()))
                    .collect();
                StateSpace::with_laws(&airfoil, &rfa, u, &model.freeplay_law(), &secondary)
                    .map(Arc::new)
                    .map_err(|source| SetupError::StateSpace {
                        velocity: u,
                        source,
                    })
            })
            .clone()
    }
}

/// `airfoil` with the spec of `variant`: its own half-gaps, as the airfoil is shared by
/// the models that differ only in their laws (`nonlinearities.0.gap_deg`).
fn with_spec(airfoil: &Arc<Airfoil>, variant: &crate::spec::Variant) -> Arc<Airfoil> {
    if airfoil.spec == variant.model {
        return airfoil.clone();
    }
    Arc::new(Airfoil {
        spec: variant.model.clone(),
        ..(**airfoil).clone()
    })
}

/// One computed point.
struct PointResult {
    row: MapRow,
    poincare: Vec<f64>,
    final_state: Option<DVector<f64>>,
}

pub(super) struct Runner<'a> {
    pub(super) sweep: &'a Sweep,
    pub(super) aero: Aero<'a>,
    pub(super) bifurcation: bool,
    pub(super) faults: &'a Faults,
    /// [`Sweep::amplitude_dofs`]: whether rows carry per-DOF amplitudes.
    pub(super) amplitudes: bool,
}

impl Runner<'_> {
    /// The points of `task` in order: their map rows and, in a bifurcation sweep, their
    /// section points.
    pub(super) fn task(
        &self,
        task: &Task,
        observer: &dyn Observer,
    ) -> (Vec<MapRow>, Vec<BifurcationRow>) {
        let mut rows = Vec::with_capacity(task.points.len());
        let mut bif = Vec::new();
        let mut state: Option<DVector<f64>> = None;
        for &point in &task.points {
            let result = self.point(point, task.branch, state.take().as_ref());
            if task.branch != Branch::None
                && result.row.status == Status::Ok
                && result.row.class != Some(ResponseClass::Divergent)
            {
                // Follow the branch; after a failure or divergence the next speed starts
                // again from the seed's initial condition.
                state = result.final_state;
            }
            if self.bifurcation && result.row.status == Status::Ok {
                bif.extend(result.poincare.iter().map(|&alpha_ratio| BifurcationRow {
                    velocity: result.row.velocity,
                    a0_ratio: result.row.a0_ratio,
                    parameters: result.row.parameters.clone(),
                    branch: task.branch,
                    alpha_ratio,
                }));
            }
            observer.point_done(&result.row);
            rows.push(result.row);
        }
        (rows, bif)
    }

    fn point(&self, point: Point, branch: Branch, from: Option<&DVector<f64>>) -> PointResult {
        let sweep = self.sweep;
        let velocity = sweep.velocities[point.velocity];
        let a0_ratio = sweep.a0_ratios[point.a0];
        let injection = self.faults.at(velocity, a0_ratio);
        let start = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<Response, PointError> {
            match injection {
                Some(InjectionMode::Panic) => {
                    panic!("injected panic (test hook) at U = {velocity}, a0/s = {a0_ratio}")
                }
                Some(InjectionMode::Error) => {
                    return Err(PointError::Injected);
                }
                _ => {}
            }
            let ss = self.aero.system(point.variant, point.velocity)?;
            let airfoil = self.aero.airfoil(point.variant)?;
            let other_dof = sweep
                .spec
                .initial_dof
                .filter(|&d| d != airfoil.spec.nonlinear_dof());
            let mut response =
                match (from, other_dof) {
                    (Some(x0), _) => {
                        respond_from(&ss, x0, a0_ratio * reference_angle(&ss), &sweep.options)
                    }
                    // The axis displaces another DOF than the classified one: at rest with it
                    // displaced (as `simulate --initial DOF=RATIO`).
                    (None, Some(dof)) => {
                        let own = with_spec(&airfoil, &sweep.variants[point.variant]);
                        let (x0, largest) = displaced_start(&own, &ss, &[(dof, a0_ratio)])
                            .map_err(|e| SimulationError::Option {
                                field: "initial_dof",
                                problem: e.to_string(),
                            })?;
                        respond_from(&ss, &x0, largest, &sweep.options)
                    }
                    (None, None) => respond(airfoil.as_ref(), &ss, a0_ratio, &sweep.options),
                }?;
            if injection == Some(InjectionMode::Nan) {
                response.pitch_amplitude_ratio = f64::NAN;
            }
            Ok(response)
        }));
        let elapsed_s = start.elapsed().as_secs_f64();
        let mut row = MapRow {
            branch: self.bifurcation.then_some(branch),
            amplitude_ratios: if self.amplitudes {
                vec![None; sweep.amplitude_dofs().len()]
            } else {
                Vec::new()
            },
            elapsed_s,
            ..MapRow::failed(
                velocity,
                a0_ratio,
                sweep.variants[point.variant].values.clone(),
            )
        };
        let response = match outcome {
            Ok(Ok(r)) => r,
            Ok(Err(e)) => {
                row.error = Some(e.to_string());
                return PointResult {
                    row,
                    poincare: Vec::new(),
                    final_state: None,
                };
            }
            Err(payload) => {
                let message = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "non-string panic payload".into());
                row.error = Some(format!("panic: {message}"));
                return PointResult {
                    row,
                    poincare: Vec::new(),
                    final_state: None,
                };
            }
        };
        let finite = |v: f64, name: &str, bad: &mut Vec<String>| {
            if v.is_finite() {
                Some(v)
            } else {
                bad.push(format!("{name} = {v}"));
                None
            }
        };
        let mut bad = Vec::new();
        row.pitch_amplitude_ratio = finite(
            response.pitch_amplitude_ratio,
            "pitch_amplitude_ratio",
            &mut bad,
        );
        if self.amplitudes {
            // Each nonlinear DOF's max |x| over its own half-gap (the variant's gaps).
            let model = &sweep.variants[point.variant].model;
            let found = dof_amplitudes(model, &response.simulation, sweep.options.transient);
            for (slot, (dof, _)) in row
                .amplitude_ratios
                .iter_mut()
                .zip(model.nonlinearity_list())
            {
                *slot = found.iter().find(|(d, _)| *d == dof).and_then(|(_, a)| {
                    finite(
                        a.ratio,
                        &format!("amplitude_ratio_{}", dof.name()),
                        &mut bad,
                    )
                });
            }
        }
        row.frequency_hz = response
            .frequency_hz
            .and_then(|f| finite(f, "frequency_hz", &mut bad));
        row.largest_lyapunov = response
            .classification
            .as_ref()
            .and_then(|c| c.largest_lyapunov)
            .and_then(|l| finite(l, "largest_lyapunov", &mut bad));
        if response.poincare.iter().any(|p| !p.is_finite()) {
            bad.push("a section point is not finite".into());
        }
        let stats = &response.simulation.stats;
        row.steps = Some(stats.steps as i64);
        row.switches = Some(stats.switches as i64);
        row.period = response.period.map(|p| p as i32);
        row.note = Some(response.note.clone());
        match response.class {
            _ if !bad.is_empty() => {
                row.error = Some(format!("non-finite result: {}", bad.join(", ")))
            }
            None => row.error = Some(format!("unclassified: {}", response.note)),
            Some(c) => {
                row.class = Some(c);
                row.status = Status::Ok;
            }
        }
        PointResult {
            row,
            poincare: response.poincare,
            final_state: Some(response.simulation.final_state),
        }
    }
}

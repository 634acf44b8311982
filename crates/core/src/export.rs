//! The piecewise-affine state-space system of one airspeed in a plain form (`freeplay model
//! --export`), so that anyone can integrate the identical system with another tool.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::ModelError;
use crate::response::reference_angle;
use crate::statespace::Region;
use crate::Airfoil;

/// The layout of the state vector.
pub const STATE_LAYOUT: &str =
    "[modal velocities (modes), modal displacements (modes), lag states (modes per lag root)]";

/// The conventions of the exported system.
pub const CONVENTIONS: &str = "xdot = a x + b in each region; alpha = outputs.alpha . x; upper: alpha > freeplay.upper_edge_rad, gap: lower_edge_rad <= alpha <= upper_edge_rad, lower: alpha < freeplay.lower_edge_rad (edges = offset -/+ s; the preload, N m per metre span, positive nose up, is in every b); SI units, radians; h and w_le positive down";

/// The freeplay law of the export, radians and N·m per metre span.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportedFreeplay {
    /// Half-gap `s`, rad.
    pub half_gap_rad: f64,
    /// Centre of the gap, rad.
    pub offset_rad: f64,
    /// `offset − s`, rad.
    pub lower_edge_rad: f64,
    /// `offset + s`, rad.
    pub upper_edge_rad: f64,
    /// Preload moment, N·m per metre span, positive nose up.
    pub preload: f64,
    /// Stiffness inside the gap as a fraction of `K_α`.
    pub inner_stiffness_ratio: f64,
}

/// `ẋ = a·x + b` in one region (`a` by rows).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AffineRegion {
    /// `A_r`, rows.
    pub a: Vec<Vec<f64>>,
    /// `b_r`.
    pub b: Vec<f64>,
}

/// The three regions of the law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportedRegions {
    /// `α` above the upper edge.
    pub upper: AffineRegion,
    /// `α` within the gap.
    pub gap: AffineRegion,
    /// `α` below the lower edge.
    pub lower: AffineRegion,
}

/// The output rows `y = c·x`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportedOutputs {
    /// Pitch `α`, rad.
    pub alpha: Vec<f64>,
    /// Pitch rate, rad/s.
    pub alpha_dot: Vec<f64>,
    /// Plunge at the elastic axis, m, positive down.
    pub h: Vec<f64>,
    /// Plunge rate, m/s.
    pub h_dot: Vec<f64>,
    /// Leading-edge displacement, m, positive down.
    pub w_le: Vec<f64>,
}

/// The system of one airspeed and an initial state. Serialized with these field names
/// (and [`STATE_LAYOUT`], [`CONVENTIONS`] as `state_layout` and `conventions`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportedSystem {
    /// Airspeed, m/s.
    pub velocity: f64,
    /// Freeplay half-gap `s`, rad (0 for the linear model).
    pub gap_rad: f64,
    /// The freeplay law.
    pub freeplay: ExportedFreeplay,
    /// Initial pitch `α₀/s` of `initial_state` (degrees for a model without freeplay).
    pub a0_ratio: f64,
    /// Length of the state vector.
    pub state_size: usize,
    /// Structural modes.
    pub modes: usize,
    /// Lag roots of the Roger fit.
    pub lag_roots: Vec<f64>,
    /// [`STATE_LAYOUT`].
    pub state_layout: &'static str,
    /// The regions.
    pub regions: ExportedRegions,
    /// The output rows.
    pub outputs: ExportedOutputs,
    /// The initial state of the seed's eq. 21 at `α₀ = a0_ratio·s`.
    pub initial_state: Vec<f64>,
    /// [`CONVENTIONS`].
    pub conventions: &'static str,
}

fn rows(a: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..a.nrows())
        .map(|i| a.row(i).iter().copied().collect())
        .collect()
}

fn entries(v: &DVector<f64>) -> Vec<f64> {
    v.iter().copied().collect()
}

impl ExportedSystem {
    /// The state space of `airfoil` (its model's freeplay law) at `velocity` (m/s, ≥ 0) with
    /// the Roger fit at the Mach of that speed, and the initial state at `α₀/s = a0_ratio`.
    pub fn new(
        airfoil: &Airfoil,
        velocity: f64,
        a0_ratio: f64,
    ) -> Result<ExportedSystem, ModelError> {
        if airfoil.spec.nonlinear_dof() == crate::model::NonlinearDof::Plunge {
            return Err(ModelError::invalid(
                "nonlinearities",
                "a plunge nonlinearity (a gap in metres) cannot be exported yet: the file's law is an angle's (`half_gap_rad`, …)",
            ));
        }
        let ss = airfoil.system_at(velocity)?;
        let x0 = ss.initial_state(airfoil, a0_ratio * reference_angle(&ss))?;
        let region = |r: Region| {
            let (a, b) = ss.region(r);
            AffineRegion {
                a: rows(&a),
                b: entries(&b),
            }
        };
        Ok(ExportedSystem {
            velocity,
            gap_rad: ss.gap,
            freeplay: ExportedFreeplay {
                half_gap_rad: ss.law.half_gap,
                offset_rad: ss.law.offset,
                lower_edge_rad: ss.law.lower_edge(),
                upper_edge_rad: ss.law.upper_edge(),
                preload: ss.law.preload,
                inner_stiffness_ratio: ss.law.inner_stiffness_ratio,
            },
            a0_ratio,
            state_size: ss.size(),
            modes: ss.modes,
            lag_roots: ss.lag_roots.clone(),
            state_layout: STATE_LAYOUT,
            regions: ExportedRegions {
                upper: region(Region::Upper),
                gap: region(Region::Gap),
                lower: region(Region::Lower),
            },
            outputs: ExportedOutputs {
                alpha: entries(&ss.outputs.alpha),
                alpha_dot: entries(&ss.outputs.alpha_dot),
                h: entries(&ss.outputs.h),
                h_dot: entries(&ss.outputs.h_dot),
                w_le: entries(&ss.outputs.w_le),
            },
            initial_state: entries(&x0),
            conventions: CONVENTIONS,
        })
    }
}

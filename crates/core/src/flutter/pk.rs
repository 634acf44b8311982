//! The p-k method.
//!
//! At each airspeed `U` and for each mode, iterate on `k`: solve the eigenvalues `p` (1/s)
//! of `GM·p² + GC·p + GK_d − q·Q̄(k)` (first-order form `[[0, I], [−GM⁻¹(GK_d − qQ̄),
//! −GM⁻¹GC]]`), pick the root that continues the mode (eigenvector MAC plus closeness of
//! `p`), set `k = Im(p)·b/U`, until `k` converges (secant on `k − Im p(k)·b/U`).
//!
//! Structural damping, [`PkDamping`]:
//! - `Hysteretic` (default): `GK_d = (1 + ig_s)·GK`, `GC = 0`, exactly the V-g damping. At a
//!   neutral root `p = iω` the p-k equation is then the V-g equation with `g = g_s`, so
//!   both methods give the same flutter point (to the root-finding tolerances).
//! - `Viscous`: `GK_d = GK`, `GC` the modal damping of the linear modes (seed eq. 16,
//!   [`crate::structure::modal_damping`]); equal to the hysteretic one at each mode's own
//!   natural frequency only.
//!
//! The reported damping is `2·Re p/|p|` (≈ `−2ζ`; positive means growing motion).
//! Flutter where a mode's `Re p` rises through 0 at non-zero frequency, refined by Illinois
//! false position in `U`; a root that reaches `Re p = 0` with zero frequency is static
//! divergence and is not reported as flutter.

use freeplay_numerics::illinois::{illinois, End};
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

use super::eigen::{complex_eigen, mac};
use super::matched::{at_model_mach, flutter_critical_speed};
use super::point::{one_based, FlutterPoint};
use super::system::{complexify, invert, AeroTable, FlutterSystem};
use crate::error::ModelError;

/// Structural damping model of the p-k method. Serialized in lower case (`"hysteretic"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PkDamping {
    /// `(1 + ig_s)·GK`, as in the V-g method.
    #[default]
    Hysteretic,
    /// Modal viscous damping `GC` with ratio ζ in every linear mode.
    Viscous,
}

/// Options of the p-k sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct PkOptions {
    /// Airspeeds, m/s (each > 0); `None`: `speed_steps` equal steps up to
    /// `max_reduced_velocity·bω_α`.
    pub speeds: Option<Vec<f64>>,
    /// Top of the default speed range as `U/(bω_α)`.
    pub max_reduced_velocity: f64,
    /// Number of speeds of the default range.
    pub speed_steps: usize,
    /// Modes tracked (lowest first); `None`: the airfoil's fictitious-mass modes
    /// (`reduction.modes`, or the count chosen for `"converged"`; at most the number of
    /// coordinates).
    pub modes: Option<usize>,
    /// Structural damping model.
    pub damping: PkDamping,
    /// Relative tolerance of the `k` iteration and of the refined flutter speed.
    pub tolerance: f64,
    /// Maximum `k` iterations per mode and speed.
    pub max_iterations: usize,
    /// Sweep with `Q̄(k)` interpolated (cubic in `ln k`, 20 points per decade from
    /// `k = 0.01` up to the largest `k` of the sweep, linear to `Q̄(0)` below): a few dozen
    /// `Q(k)` evaluations instead of thousands for the DLM. The flutter crossings are
    /// always refined with exact `Q̄(k)`, so this only affects the plotted branches.
    pub interpolate: bool,
}

impl Default for PkOptions {
    fn default() -> Self {
        PkOptions {
            speeds: None,
            max_reduced_velocity: 8.0,
            speed_steps: 50,
            modes: None,
            damping: PkDamping::Hysteretic,
            tolerance: 1e-11,
            max_iterations: 100,
            interpolate: true,
        }
    }
}

/// One converged p-k root. Serialized without the root `p` and the frequency in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PkPoint {
    /// Airspeed, m/s.
    pub speed: f64,
    /// The root `p`, 1/s.
    #[serde(skip)]
    pub p: Complex64,
    /// Frequency `Im p`, rad/s.
    #[serde(skip)]
    pub frequency: f64,
    /// `Im p/2π`, Hz.
    pub frequency_hz: f64,
    /// `k = Im(p)·b/U`.
    pub reduced_frequency: f64,
    /// `2·Re p/|p|`.
    pub damping: f64,
    /// Whether the `k` iteration converged (it may not after divergence, where roots turn
    /// real and cross).
    pub converged: bool,
}

/// Absolute floor (in `k`) of the relative convergence test: real roots have `k` at
/// round-off.
const K_FLOOR: f64 = 1e-2;

/// One mode followed across speed. Serialized with `mode` 1-based.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PkBranch {
    /// Mode index (0-based, in-vacuo order).
    #[serde(serialize_with = "one_based")]
    pub mode: usize,
    /// The points, by increasing speed.
    pub points: Vec<PkPoint>,
}

/// Result of a p-k analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PkResult {
    /// Mach number.
    pub mach: f64,
    /// The damping model.
    pub damping_model: PkDamping,
    /// The modes.
    pub branches: Vec<PkBranch>,
    /// Refined flutter crossings by increasing speed.
    pub crossings: Vec<FlutterPoint>,
    /// The lowest flutter crossing.
    pub flutter: Option<FlutterPoint>,
    /// Speed range swept, m/s.
    pub speed_range: (f64, f64),
}

#[derive(Debug, Clone)]
struct Root {
    p: Complex64,
    x: Vec<Complex64>,
}

struct PkSolver<'s, 'a> {
    system: &'s FlutterSystem<'a>,
    table: &'s AeroTable,
    mach: f64,
    gm_inv: DMatrix<Complex64>,
    stiffness: DMatrix<Complex64>,
    damping: DMatrix<Complex64>,
    options: &'s PkOptions,
    /// Interpolation nodes `k` (ascending, first 0) and `Q̄` there.
    nodes: Vec<(f64, DMatrix<Complex64>)>,
}

/// Lowest non-zero interpolation node and nodes per decade.
const INTERPOLATION_K_MIN: f64 = 0.01;
const NODES_PER_DECADE: f64 = 20.0;

impl<'s, 'a> PkSolver<'s, 'a> {
    fn new(
        system: &'s FlutterSystem<'a>,
        table: &'s AeroTable,
        mach: f64,
        options: &'s PkOptions,
        k_max: f64,
    ) -> Result<Self, ModelError> {
        let gm_inv = complexify(&invert(&system.mass, "generalized mass")?);
        let (stiffness, damping) = match options.damping {
            PkDamping::Hysteretic => (
                match &system.dof_hysteretic {
                    None => {
                        complexify(&system.stiffness)
                            * Complex64::new(1.0, system.structural_damping)
                    }
                    Some(_) => system.complex_stiffness(),
                },
                DMatrix::zeros(system.dofs(), system.dofs()),
            ),
            PkDamping::Viscous => (
                complexify(&system.stiffness),
                match &system.dof_viscous {
                    None => complexify(&crate::structure::modal_damping(
                        &system.stiffness,
                        &system.mass,
                        0.5 * system.structural_damping,
                    )?),
                    Some(c) => complexify(c),
                },
            ),
        };
        let mut nodes = Vec::new();
        if options.interpolate && k_max > INTERPOLATION_K_MIN {
            let decades = (k_max / INTERPOLATION_K_MIN).log10();
            let count = (decades * NODES_PER_DECADE).ceil() as usize + 1;
            nodes.push((0.0, system.aero(table, mach, 0.0)?));
            for i in 0..count {
                let k = INTERPOLATION_K_MIN * 10f64.powf(decades * i as f64 / (count - 1) as f64);
                nodes.push((k, system.aero(table, mach, k)?));
            }
        }
        Ok(PkSolver {
            system,
            table,
            mach,
            gm_inv,
            stiffness,
            damping,
            options,
            nodes,
        })
    }

    /// `Q̄(k)`, exact or interpolated on the nodes (exact outside them).
    fn aero(&self, k: f64, exact: bool) -> Result<DMatrix<Complex64>, ModelError> {
        let n = self.nodes.len();
        if exact || n < 5 || k > self.nodes[n - 1].0 {
            return self.system.aero(self.table, self.mach, k);
        }
        if k <= self.nodes[1].0 {
            let t = k / self.nodes[1].0;
            return Ok(&self.nodes[0].1 * Complex64::new(1.0 - t, 0.0)
                + &self.nodes[1].1 * Complex64::new(t, 0.0));
        }
        // Log-spaced nodes 1..n: 4-point Lagrange in ln k on the stencil centred on the
        // interval [nodes[i], nodes[i + 1]] that contains k.
        let x = k.ln();
        let i = self.nodes[1..].partition_point(|(kn, _)| *kn <= k);
        let lo = (i as isize - 1).clamp(1, n as isize - 4) as usize;
        let xs: Vec<f64> = (lo..lo + 4).map(|j| self.nodes[j].0.ln()).collect();
        let (rows, cols) = self.nodes[0].1.shape();
        let mut out = DMatrix::<Complex64>::zeros(rows, cols);
        for a in 0..4 {
            let mut w = 1.0;
            for b in 0..4 {
                if a != b {
                    w *= (x - xs[b]) / (xs[a] - xs[b]);
                }
            }
            out += &self.nodes[lo + a].1 * Complex64::new(w, 0.0);
        }
        Ok(out)
    }

    /// The roots `p` at `(U, k)` by shift-invert about `shift`: the eigenvalues `μ` of
    /// `(A − σI)⁻¹` give `p = σ + 1/μ`, so roots near the shift come out with accuracy
    /// relative to their distance from it, not to `‖A‖` (which the full-order model's
    /// high bending modes make ~10⁸ times larger than the flutter roots).
    fn roots(
        &self,
        speed: f64,
        k: f64,
        exact: bool,
        shift: Complex64,
    ) -> Result<Vec<Root>, ModelError> {
        let n = self.system.dofs();
        let q = 0.5 * self.system.air_density() * speed * speed;
        let qk = self.aero(k, exact)?;
        let kd = &self.stiffness - qk * Complex64::new(q, 0.0);
        let lower_k = -(&self.gm_inv * kd);
        let lower_c = -(&self.gm_inv * &self.damping);
        let mut a = DMatrix::<Complex64>::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = Complex64::new(1.0, 0.0);
            for j in 0..n {
                a[(n + i, j)] = lower_k[(i, j)];
                a[(n + i, n + j)] = lower_c[(i, j)];
            }
        }
        let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max).max(1.0);
        let mut sigma = shift;
        let mut inverse = None;
        for attempt in 0..4 {
            let mut shifted = a.clone();
            for i in 0..2 * n {
                shifted[(i, i)] -= sigma;
            }
            if let Some(inv) = shifted.lu().try_inverse() {
                if inv.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
                    inverse = Some(inv);
                    break;
                }
            }
            // The shift is (numerically) a root: move it slightly.
            sigma += Complex64::new(1e-7, 1e-7) * scale.sqrt() * (attempt + 1) as f64;
        }
        let inverse = inverse.ok_or_else(|| ModelError::Numerical {
            what: "p-k eigenproblem",
            detail: "shifted matrix is singular".into(),
        })?;
        let e = complex_eigen(&inverse)?;
        Ok(e.values
            .iter()
            .enumerate()
            .filter(|(_, mu)| mu.norm() > 0.0)
            .map(|(i, &mu)| Root {
                p: sigma + 1.0 / mu,
                x: e.vectors.column(i).rows(0, n).iter().copied().collect(),
            })
            .collect())
    }

    /// The root continuing `guess` at speed `speed`, with `k` iterated to convergence;
    /// `false` with the last iterate when the iteration did not converge.
    fn solve_mode(
        &self,
        speed: f64,
        guess: &Root,
        exact: bool,
    ) -> Result<(Root, bool), ModelError> {
        let b = self.system.semichord();
        let scale = guess.p.norm().max(f64::MIN_POSITIVE);
        let pick = |roots: Vec<Root>, reference: &Root| -> Root {
            roots
                .into_iter()
                .filter(|r| r.p.im >= -1e-9 * scale)
                .max_by(|r, s| {
                    let sr = mac(&reference.x, &r.x) - (r.p - reference.p).norm() / scale;
                    let ss = mac(&reference.x, &s.x) - (s.p - reference.p).norm() / scale;
                    sr.total_cmp(&ss)
                })
                .unwrap_or_else(|| reference.clone())
        };
        let residual = |k: f64, reference: &Root| -> Result<(f64, Root), ModelError> {
            let r = pick(self.roots(speed, k, exact, reference.p)?, reference);
            Ok((r.p.im.max(0.0) * b / speed - k, r))
        };
        let mut k0 = guess.p.im.max(0.0) * b / speed;
        let (mut f0, mut r0) = residual(k0, guess)?;
        let mut k1 = k0 + f0;
        for _ in 0..self.options.max_iterations {
            let (f1, r1) = residual(k1, &r0)?;
            if f1.abs() <= self.options.tolerance * k1.abs().max(K_FLOOR) {
                return Ok((r1, true));
            }
            let slope = (f1 - f0) / (k1 - k0);
            // Secant step on k − Im p(k)·b/U, or substitution when the secant is unsafe.
            let next = if slope.is_finite() && slope.abs() > 1e-3 && (k1 - k0).abs() > 0.0 {
                k1 - f1 / slope
            } else {
                k1 + f1
            };
            let next = if next < 0.0 { 0.5 * k1 } else { next };
            k0 = k1;
            f0 = f1;
            r0 = r1;
            k1 = next;
            if (k1 - k0).abs() <= self.options.tolerance * k1.abs().max(K_FLOOR) {
                let (_, r) = residual(k1, &r0)?;
                return Ok((r, true));
            }
        }
        Ok((r0, false))
    }

    fn point(&self, speed: f64, root: &Root, converged: bool) -> PkPoint {
        let w = root.p.im.max(0.0);
        PkPoint {
            speed,
            converged,
            p: root.p,
            frequency: w,
            frequency_hz: w / std::f64::consts::TAU,
            reduced_frequency: w * self.system.semichord() / speed,
            damping: 2.0 * root.p.re / root.p.norm().max(f64::MIN_POSITIVE),
        }
    }
}

/// The p-k analysis at a fixed Mach number.
pub fn pk_at_mach(
    system: &FlutterSystem,
    table: &AeroTable,
    mach: f64,
    options: &PkOptions,
) -> Result<PkResult, ModelError> {
    let speeds = match &options.speeds {
        Some(s) => {
            let mut s = s.clone();
            if let Some(bad) = s.iter().find(|u| !(u.is_finite() && **u > 0.0)) {
                return Err(ModelError::invalid(
                    "speeds",
                    format!("each must be a finite number > 0, got {bad}"),
                ));
            }
            s.sort_by(f64::total_cmp);
            s.dedup();
            s
        }
        None => {
            if !(options.max_reduced_velocity > 0.0 && options.speed_steps >= 2) {
                return Err(ModelError::invalid(
                    "speeds",
                    "max_reduced_velocity must be > 0 and speed_steps >= 2",
                ));
            }
            let top = options.max_reduced_velocity * system.semichord() * system.pitch_frequency();
            (1..=options.speed_steps)
                .map(|i| top * i as f64 / options.speed_steps as f64)
                .collect()
        }
    };
    if speeds.len() < 2 {
        return Err(ModelError::invalid("speeds", "p-k needs at least 2 speeds"));
    }
    let modes = system.natural_modes()?;
    let tracked = options
        .modes
        .unwrap_or(system.airfoil.basis.len())
        .min(system.dofs())
        .max(1);
    // Largest k of the sweep: the highest tracked mode at the lowest speed, with margin.
    let k_max = 2.0 * modes.frequencies[tracked - 1] * system.semichord() / speeds[0];
    let solver = PkSolver::new(system, table, mach, options, k_max)?;
    let mut branches = Vec::with_capacity(tracked);
    let mut states: Vec<Vec<(Root, bool)>> = Vec::with_capacity(tracked);
    for mode in 0..tracked {
        let mut guess = Root {
            p: Complex64::new(0.0, modes.frequencies[mode]),
            x: modes
                .shapes
                .column(mode)
                .iter()
                .map(|&v| Complex64::new(v, 0.0))
                .collect(),
        };
        let mut roots = Vec::with_capacity(speeds.len());
        for &u in &speeds {
            let (r, ok) = solver.solve_mode(u, &guess, false)?;
            guess = r.clone();
            roots.push((r, ok));
        }
        branches.push(PkBranch {
            mode,
            points: speeds
                .iter()
                .zip(&roots)
                .map(|(&u, (r, ok))| solver.point(u, r, *ok))
                .collect(),
        });
        states.push(roots);
    }
    let omega_ref = modes.frequencies[0].max(f64::MIN_POSITIVE);
    let mut crossings = Vec::new();
    for (mode, roots) in states.iter().enumerate() {
        for j in 0..speeds.len() - 1 {
            let ((ra, oka), (rb, okb)) = (&roots[j], &roots[j + 1]);
            if *oka && *okb && ra.p.re < 0.0 && rb.p.re >= 0.0 {
                let Some((u, r)) = refine_speed(&solver, &speeds, roots, j)? else {
                    continue;
                };
                let point = solver.point(u, &r, true);
                let duplicate = crossings
                    .iter()
                    .any(|c: &FlutterPoint| c.mode == mode && (c.speed - u).abs() <= 1e-9 * u);
                if point.frequency > 1e-6 * omega_ref && !duplicate {
                    crossings.push(FlutterPoint {
                        speed: u,
                        frequency: point.frequency,
                        frequency_hz: point.frequency_hz,
                        reduced_frequency: point.reduced_frequency,
                        reduced_velocity: u / (system.semichord() * system.pitch_frequency()),
                        mode,
                        mach,
                    });
                }
            }
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(PkResult {
        mach,
        damping_model: options.damping,
        branches,
        flutter: crossings.first().copied(),
        crossings,
        speed_range: (speeds[0], *speeds.last().unwrap()),
    })
}

/// Illinois false position on `Re p(U)/|p|` for the sign change of the sweep between
/// `speeds[j]` (< 0) and `speeds[j + 1]` (≥ 0). The sweep may have used interpolated
/// `Q̄`: the ends are re-solved exactly and, when the exact signs do not bracket (a
/// crossing close to a grid speed), the bracket moves out by up to 3 grid speeds each
/// way; `None` when no exact sign change is found.
fn refine_speed(
    solver: &PkSolver,
    speeds: &[f64],
    roots: &[(Root, bool)],
    j: usize,
) -> Result<Option<(f64, Root)>, ModelError> {
    let f = |r: &Root| r.p.re / r.p.norm().max(f64::MIN_POSITIVE);
    let exact = |i: usize| -> Result<Root, ModelError> {
        Ok(solver.solve_mode(speeds[i], &roots[i].0, true)?.0)
    };
    let (mut ja, mut jb) = (j, j + 1);
    let (mut ra, mut rb) = (exact(ja)?, exact(jb)?);
    for _ in 0..6 {
        if f(&ra) >= 0.0 && ja > 0 && j - ja < 3 {
            ja -= 1;
            ra = exact(ja)?;
        } else if f(&rb) < 0.0 && jb + 1 < speeds.len() && jb - (j + 1) < 3 {
            jb += 1;
            rb = exact(jb)?;
        } else {
            break;
        }
    }
    let (fa, fb) = (f(&ra), f(&rb));
    if !(fa < 0.0 && fb >= 0.0) {
        return Ok(None);
    }
    let a = End {
        x: speeds[ja],
        f: fa,
        value: ra,
    };
    let b = End {
        x: speeds[jb],
        f: fb,
        value: rb,
    };
    illinois(a, b, solver.options.tolerance, |u, guess| {
        let (root, _) = solver.solve_mode(u, guess, true)?;
        Ok((f(&root), root))
    })
    .map(Some)
}

/// The p-k analysis at the model's Mach: fixed, or matched at the flutter speed
/// ([`super::matched::solve_matched`]; without a matched point the result has no flutter).
pub fn pk(
    system: &FlutterSystem,
    table: &AeroTable,
    options: &PkOptions,
) -> Result<PkResult, ModelError> {
    at_model_mach(system, |m| pk_at_mach(system, table, m, options))
}

flutter_critical_speed!(PkResult);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flutter::tests::{hodges, model};
    use crate::flutter::Order;
    use crate::model::LiftDeficiency;
    use crate::Airfoil;

    /// The sweep's interpolated Q̄(k) (cubic in ln k, 20 nodes per decade) against the exact
    /// one at midpoints between nodes, Theodorsen (exact C(k)) and the seed DLM: within
    /// 1e-4 of ‖Q̄‖ (measured 2.6e-5 and 3.4e-5; the cubic error is ~h⁴·|d⁴Q/d(ln k)⁴|
    /// with h = ln 10/20 = 0.115; k < 0.01, linear to Q̄(0), excluded).
    #[test]
    fn interpolated_aero_is_accurate() {
        let dlm = Airfoil::new(&model("rigid-ka2400")).unwrap();
        for airfoil in [hodges(LiftDeficiency::Exact), dlm] {
            let system = FlutterSystem::new(&airfoil, Order::Reduced);
            let table = AeroTable::new();
            let options = PkOptions::default();
            let solver = PkSolver::new(&system, &table, 0.0, &options, 2.0).unwrap();
            let mut worst: f64 = 0.0;
            for w in solver.nodes[1..].windows(2).step_by(3) {
                let k = (w[0].0 * w[1].0).sqrt();
                let exact = solver.aero(k, true).unwrap();
                let approx = solver.aero(k, false).unwrap();
                worst = worst.max((&approx - &exact).norm() / exact.norm());
            }
            eprintln!("worst interpolation error {worst:.2e}");
            assert!(worst < 1e-4, "{worst}");
        }
    }
}

//! The aeroelastic state-space system in the fictitious-mass modal coordinates with Roger
//! lag states (derived here; the seed's eqs. 11, 17–20 are garbled in the extraction).
//!
//! Equation of motion in the basis `φ_b` (`u = φ_b ū`), airspeed `U`, `q = ρU²/2`:
//!
//! `GM·ü + GC·u̇ + GK₀·ū + φ_αᵀ f(α) = F̄`, `α = φ_α·ū`,
//!
//! with the Roger aerodynamics in the time domain (`ik ↔ (b/U)·d/dt`):
//!
//! `F̄ = q[A₁ū + (b/U)A₂ū̇ + (b/U)²A₃ü + Σ_m A_{m+3}x_m]`, `ẋ_m = ū̇ − (U/b)β_m x_m`
//!
//! (`x_m ↔ ik/(ik + β_m)·ū` in the frequency domain). Hence
//! `M̄ü = −C̄ū̇ − K̄ū − φ_αᵀ f(α) + qΣA_{m+3}x_m` with `M̄ = GM − q(b/U)²A₃`,
//! `C̄ = GC − q(b/U)A₂`, `K̄ = GK₀ − qA₁`.
//!
//! State `x = [ū̇, ū, x₁, …, x_M]` (size `(2 + M)·n`). The freeplay force is affine in each
//! region, `f = k_r α + m_r` ([`FreeplayLaw::affine`]; the seed's: `K_α(α ∓ s)` above/below
//! the gap, 0 inside), and the preload `M₀` adds the generalized force `φ_αᵀM₀`, so
//! `ẋ = A_r x + b_r` with `A_r = A₀ − [M̄⁻¹k_r φ_αᵀφ_α in the ū̇–ū block]` (`A₀` without
//! the pitch spring) and `b_r = [M̄⁻¹φ_αᵀ(M₀ − m_r), 0, …]`. For the seed's law
//! `b_upper = −b_lower = [M̄⁻¹φ_αᵀK_α s, 0, …]` and `b_gap = 0`. The regions are
//! [`Region`]'s (`freeplay-ode`'s, α measured nose up): `A_r` and `b_r` are
//! [`StateSpace::a`] and [`StateSpace::b`] at [`Region::index`], as the integrator's
//! [`freeplay_ode::DeadBand`] takes them.
//!
//! `GC` is modal damping with ratio `ζ` in the modes of the reduced linear model (pitch
//! spring in place), seed eq. (16). At `U = 0` there are no aerodynamic forces and no lag
//! states (the in-vacuo structure, the seed's Fig. 8).

use nalgebra::{DMatrix, DVector};

use crate::aero::RationalApproximation;
use crate::error::ModelError;
use crate::freeplay::FreeplayLaw;
use crate::model::NonlinearDof;
#[cfg(test)]
use crate::structure::modal_damping;
use crate::structure::structural_damping;
use crate::Airfoil;

/// The freeplay regions: below, inside and above the gap `α_c ∓ s`.
pub use freeplay_ode::Region;

/// Piecewise-linear state-space system `ẋ = A_r x + b_r` of the airfoil at one airspeed.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// Airspeed U, m/s.
    pub velocity: f64,
    /// Freeplay half-gap s, rad (0 for the linear model).
    pub gap: f64,
    /// The freeplay law (half-gap `gap`, offset, preload, inner stiffness).
    pub law: FreeplayLaw,
    /// Number of modal coordinates n.
    pub modes: usize,
    /// Lag roots used (empty at U = 0).
    pub lag_roots: Vec<f64>,
    /// `A_r` of each region `r`, at [`Region::index`] (`[Lower, Gap, Upper]`): the pitch
    /// spring engaged below and above the gap (the same matrix), slack or `M_f·K_α` in it.
    pub a: [DMatrix<f64>; 3],
    /// `b_r` of each region, at [`Region::index`] (for the seed's law
    /// `b_lower = −b_upper` and `b_gap = 0`).
    pub b: [DVector<f64>; 3],
    /// Output rows: α, α̇, h, ḣ and the leading-edge displacement `w_le` (positive down).
    pub outputs: Outputs,
    /// The model's other nonlinearities (empty with one or none; built by
    /// [`StateSpace::with_laws`] only): each switches on its own output, so that the system
    /// is affine in each of the `3^(1+k)` product regions ([`StateSpace::product_field`]).
    pub secondary: Vec<SecondarySpring>,
}

/// A nonlinearity besides the one the structure switches: a spring of stiffness `k`
/// (N·m/rad, or N/m on plunge) on the DOF with modal row `φ_j` that is linear in the nominal stiffness `K₀`
/// (so in `A_r` of every region) and whose law replaces `k·x_j` by `f_j(x_j) = k_r x_j +
/// m_r` ([`FreeplayLaw::affine`]): in region `r_j` of its output the system gains
/// `ΔA = −M̄⁻¹(k_r − k)φ_jφ_jᵀ` in the `ū̇`–`ū` block (zero outside its gap, where
/// `k_r = k`) and `b = [M̄⁻¹φ_j(M₀ − m_r), 0, …]`.
#[derive(Debug, Clone)]
pub struct SecondarySpring {
    /// Its DOF.
    pub dof: NonlinearDof,
    /// Its law (rad, or m on plunge).
    pub law: FreeplayLaw,
    /// Its output `x_j = c_j·x` (rad, or m on plunge).
    pub band: DVector<f64>,
    /// Its rate `ẋ_j`.
    pub band_rate: DVector<f64>,
    /// `ΔA` of each region of its output, at [`Region::index`].
    pub a: [DMatrix<f64>; 3],
    /// `b` of each region of its output, at [`Region::index`].
    pub b: [DVector<f64>; 3],
    /// Its divergence bound over the switched output's: 1 between two angles (or two
    /// lengths), the semichord `b` (m/rad) for a plunge output beside a switched angle,
    /// `1/b` for an angle beside a switched plunge (an angle and a length compared as the
    /// arc at one semichord).
    pub bound_scale: f64,
}

/// Output rows `y = row·x` (SI units, radians).
#[derive(Debug, Clone)]
pub struct Outputs {
    /// Pitch α.
    pub alpha: DVector<f64>,
    /// Pitch rate α̇.
    pub alpha_dot: DVector<f64>,
    /// Plunge h at the EA, positive down.
    pub h: DVector<f64>,
    /// Plunge rate ḣ.
    pub h_dot: DVector<f64>,
    /// Leading-edge displacement z(0), positive down.
    pub w_le: DVector<f64>,
    /// The switching output: the DOF of the freeplay law (`alpha`, the flap's `beta` with
    /// the nonlinearity on a flap hinge, or `h` on plunge), the band's `c·x`.
    pub band: DVector<f64>,
    /// The switching output's rate (`α̇`, the flap's `β̇`, or `ḣ`): its extrema are the
    /// Poincaré section of every integrator.
    pub band_rate: DVector<f64>,
    /// The DOF of the switching output: the response is classified on it.
    pub band_dof: NonlinearDof,
    /// Flap rotation β (trailing edge down), with a flap.
    pub beta: Option<DVector<f64>>,
    /// Flap rate β̇, with a flap.
    pub beta_dot: Option<DVector<f64>>,
}

/// A static equilibrium `A_r x + b_r = 0` lying in its own region.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// The region it lies in.
    pub region: Region,
    /// Pitch α, rad.
    pub alpha: f64,
    /// The state (velocities and lag states 0).
    pub state: DVector<f64>,
}

impl StateSpace {
    /// Assemble at airspeed `velocity` with the Roger fit `rfa` (ignored at `U = 0`) and
    /// the seed's symmetric gap of half-width `gap` (rad; 0 = linear model).
    pub fn new(
        airfoil: &Airfoil,
        rfa: &RationalApproximation,
        velocity: f64,
        gap: f64,
    ) -> Result<StateSpace, ModelError> {
        StateSpace::with_law(airfoil, rfa, velocity, &FreeplayLaw::symmetric(gap))
    }

    /// [`StateSpace::new`] with the general freeplay law `law` (e.g. the model's,
    /// [`crate::ModelSpec::freeplay_law`]). A model with several nonlinearities is refused
    /// (`nonlinearities`): its system is [`StateSpace::with_laws`]'.
    pub fn with_law(
        airfoil: &Airfoil,
        rfa: &RationalApproximation,
        velocity: f64,
        law: &FreeplayLaw,
    ) -> Result<StateSpace, ModelError> {
        airfoil
            .spec
            .require_one_nonlinearity("an analysis other than the time response")?;
        StateSpace::with_laws(airfoil, rfa, velocity, law, &[])
    }

    /// [`StateSpace::with_law`] with the secondary nonlinearities `secondary` (their DOF and
    /// law; e.g. the model's, [`crate::ModelSpec::secondary_nonlinearities`]) switching in
    /// the state space ([`SecondarySpring`]). With none it is `with_law`'s system, bit for
    /// bit. A DOF the structure has no spring for (a flap without a flap), the switched DOF
    /// again, or plunge are refused.
    pub fn with_laws(
        airfoil: &Airfoil,
        rfa: &RationalApproximation,
        velocity: f64,
        law: &FreeplayLaw,
        secondary: &[(NonlinearDof, FreeplayLaw)],
    ) -> Result<StateSpace, ModelError> {
        let gap = law.half_gap;
        if !(velocity.is_finite() && velocity >= 0.0) {
            return Err(ModelError::invalid(
                "velocity",
                format!("must be a finite number >= 0, got {velocity}"),
            ));
        }
        let s = &airfoil.structure;
        let basis = &airfoil.basis;
        let n = basis.len();
        let gm = basis.generalized_mass(s);
        let gk0 = basis.generalized_nominal_stiffness(s);
        let gk_linear = basis.generalized_linear_stiffness(s);
        let gc = structural_damping(s, Some(&basis.shapes), &gk_linear, &gm)?;
        let phi_alpha = &basis.pitch_row;
        // The switched spring's row: φ_α, or φ_β with the nonlinearity on a flap hinge.
        let phi_s = &basis.switched_row;
        let k_s = s.switched.stiffness;
        let b = airfoil.aero.semichord();
        let lags: Vec<f64> = if velocity > 0.0 {
            rfa.lag_roots.clone()
        } else {
            Vec::new()
        };
        let nl = lags.len();
        let size = (2 + nl) * n;
        let (m_bar, c_bar, k_bar) = if velocity > 0.0 {
            let q = 0.5 * airfoil.spec.aero.air_density * velocity * velocity;
            let tb = b / velocity;
            (
                &gm - &rfa.coefficients[2] * (q * tb * tb),
                &gc - &rfa.coefficients[1] * (q * tb),
                &gk0 - &rfa.coefficients[0] * q,
            )
        } else {
            (gm.clone(), gc.clone(), gk0.clone())
        };
        let m_inv = m_bar.clone().try_inverse().ok_or(ModelError::Numerical {
            what: "aeroelastic mass matrix M̄ = GM − q(b/U)²A₃",
            detail: format!("singular at U = {velocity}"),
        })?;
        let mut a_gap = DMatrix::zeros(size, size);
        a_gap
            .view_mut((0, 0), (n, n))
            .copy_from(&(-&m_inv * &c_bar));
        a_gap
            .view_mut((0, n), (n, n))
            .copy_from(&(-&m_inv * &k_bar));
        for i in 0..n {
            a_gap[(n + i, i)] = 1.0;
        }
        if nl > 0 {
            let q = 0.5 * airfoil.spec.aero.air_density * velocity * velocity;
            for (m, beta) in lags.iter().enumerate() {
                let o = (2 + m) * n;
                a_gap
                    .view_mut((0, o), (n, n))
                    .copy_from(&(&m_inv * &rfa.coefficients[3 + m] * q));
                for i in 0..n {
                    a_gap[(o + i, i)] = 1.0;
                    a_gap[(o + i, o + i)] = -(velocity / b) * beta;
                }
            }
        }
        let spring = &m_inv * (phi_s * phi_s.transpose()) * k_s;
        let mut a_engaged = a_gap.clone();
        {
            let mut block = a_engaged.view_mut((0, n), (n, n));
            block -= &spring;
        }
        let mf = law.inner_stiffness_ratio;
        if mf != 0.0 {
            let mut block = a_gap.view_mut((0, n), (n, n));
            block -= &spring * mf;
        }
        // b_r = [M̄⁻¹φ_αᵀ(M₀ − m_r), 0, …]; exactly 0 when the forcing is.
        let forcing = |region: Region| {
            let (_, m) = law.affine(k_s, region);
            let moment = law.preload - m;
            let mut b = DVector::zeros(size);
            if moment != 0.0 {
                b.rows_mut(0, n).copy_from(&(&m_inv * phi_s * moment));
            }
            b
        };
        let row = |offset: usize, v: &DVector<f64>| {
            let mut r = DVector::zeros(size);
            r.rows_mut(offset, n).copy_from(v);
            r
        };
        let (n_le, _) = s.interpolation(0.0);
        let w_le_modal = basis.shapes.transpose() * DVector::from_vec(n_le);
        let flap_row = s.flap.map(|flap| basis.shapes.row(flap.dof).transpose());
        let outputs = Outputs {
            alpha: row(n, phi_alpha),
            alpha_dot: row(0, phi_alpha),
            h: row(n, &basis.plunge_row),
            h_dot: row(0, &basis.plunge_row),
            w_le: row(n, &w_le_modal),
            band: row(n, phi_s),
            band_rate: row(0, phi_s),
            band_dof: if s.flap.is_some_and(|f| f.dof == s.switched.dof) {
                NonlinearDof::Flap
            } else if s.switched.dof == s.plunge_dof {
                NonlinearDof::Plunge
            } else {
                NonlinearDof::Pitch
            },
            beta: flap_row.as_ref().map(|r| row(n, r)),
            beta_dot: flap_row.as_ref().map(|r| row(0, r)),
        };
        let secondary = secondary
            .iter()
            .enumerate()
            .map(|(i, (dof, law))| {
                let (index, k) = secondary_spring(airfoil, *dof, outputs.band_dof, i)?;
                let phi = basis.shapes.row(index).transpose();
                let spring = &m_inv * (&phi * phi.transpose());
                let region = |r: Region| {
                    let (k_r, m_r) = law.affine(k, r);
                    let mut a = DMatrix::zeros(size, size);
                    if k_r != k {
                        a.view_mut((0, n), (n, n)).copy_from(&(&spring * (k - k_r)));
                    }
                    let moment = law.preload - m_r;
                    let mut b = DVector::zeros(size);
                    if moment != 0.0 {
                        b.rows_mut(0, n).copy_from(&(&m_inv * &phi * moment));
                    }
                    (a, b)
                };
                let length = |d: NonlinearDof| d == NonlinearDof::Plunge;
                let bound_scale = match (length(*dof), length(outputs.band_dof)) {
                    (true, false) => b,
                    (false, true) => 1.0 / b,
                    _ => 1.0,
                };
                Ok(SecondarySpring {
                    bound_scale,
                    dof: *dof,
                    law: *law,
                    band: row(n, &phi),
                    band_rate: row(0, &phi),
                    a: Region::ALL.map(|r| region(r).0),
                    b: Region::ALL.map(|r| region(r).1),
                })
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        Ok(StateSpace {
            secondary,
            velocity,
            gap,
            law: *law,
            modes: n,
            lag_roots: lags,
            a: Region::ALL.map(|region| match region {
                Region::Gap => a_gap.clone(),
                Region::Lower | Region::Upper => a_engaged.clone(),
            }),
            b: Region::ALL.map(forcing),
            outputs,
        })
    }

    /// `(A_r, b_r)` of the product region `regions` (the switched spring's region first,
    /// then each [`SecondarySpring`]'s, `regions.len() = 1 + secondary.len()`): `A` and
    /// `b` of the first plus each secondary's `ΔA`, `b` of its region.
    pub fn product_field(&self, regions: &[Region]) -> (DMatrix<f64>, DVector<f64>) {
        let (mut a, mut b) = self.region(regions[0]);
        for (spring, r) in self.secondary.iter().zip(&regions[1..]) {
            a += &spring.a[r.index()];
            b += &spring.b[r.index()];
        }
        (a, b)
    }

    /// State size `(2 + M)·n`.
    pub fn size(&self) -> usize {
        self.a[Region::Gap.index()].nrows()
    }

    /// `(A_r, b_r)` of a region.
    pub fn region(&self, region: Region) -> (DMatrix<f64>, DVector<f64>) {
        let i = region.index();
        (self.a[i].clone(), self.b[i].clone())
    }

    /// The static equilibria: in each region `r` whose `A_r` is regular (smallest singular
    /// value above `1e-12` of the largest), the solution of `A_r x + b_r = 0` when its
    /// pitch lies in `r` (velocities and lag states are then 0: `ẋ_m = ū̇ − (U/b)β_m x_m`).
    /// A slack gap (`M_f = 0`) has no isolated equilibrium in vacuo (the rigid pitch mode is
    /// free): none is reported there. Whether an equilibrium is stable is the eigenvalues
    /// of `A_r`, not checked here.
    pub fn equilibria(&self) -> Vec<Equilibrium> {
        Region::ALL
            .into_iter()
            .filter_map(|region| {
                let (a, b) = self.region(region);
                let sv = a.clone().svd(false, false).singular_values;
                if sv.min() <= 1e-12 * sv.max() || !sv.min().is_finite() {
                    return None;
                }
                let state = a.lu().solve(&(-b))?;
                let alpha = self.outputs.alpha.dot(&state);
                let band = self.outputs.band.dot(&state);
                (self.law.region_of(band) == region).then_some(Equilibrium {
                    region,
                    alpha,
                    state,
                })
            })
            .collect()
    }

    /// The flutter speed of the linear state-space system: the lowest speed in
    /// `(0, max_speed]` where an eigenvalue of `A` (pitch spring engaged) crosses into the
    /// right half plane, located by a scan of `steps` speeds and bisection to `1e-6` m/s.
    /// `None` if the system is stable up to `max_speed`.
    pub fn flutter_speed(
        airfoil: &Airfoil,
        rfa: &RationalApproximation,
        max_speed: f64,
        steps: usize,
    ) -> Result<Option<f64>, ModelError> {
        let growth = |u: f64| -> Result<f64, ModelError> {
            let ss = StateSpace::new(airfoil, rfa, u, 0.0)?;
            Ok(ss
                .linear_eigenvalues()
                .iter()
                .map(|l| l.re)
                .fold(f64::NEG_INFINITY, f64::max))
        };
        let mut previous = max_speed / steps as f64;
        if growth(previous)? > 0.0 {
            return Ok(Some(previous));
        }
        for i in 2..=steps {
            let u = max_speed * i as f64 / steps as f64;
            if growth(u)? > 0.0 {
                let (mut lo, mut hi) = (previous, u);
                while hi - lo > 1e-6 {
                    let mid = 0.5 * (lo + hi);
                    if growth(mid)? > 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Ok(Some(0.5 * (lo + hi)));
            }
            previous = u;
        }
        Ok(None)
    }

    /// Eigenvalues (1/s) of the linear system (pitch spring engaged, no gap).
    pub fn linear_eigenvalues(&self) -> Vec<num_complex::Complex64> {
        self.a[Region::Upper.index()]
            .clone()
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect()
    }

    /// Initial state of seed eq. (21): `α₀ = s + α_e1`, a rigid rotation by `s` about the EA
    /// plus the full-order linear model's first mode, each projected on the basis by
    /// mass-weighted least squares, the mode scaled so that the modal model's pitch is
    /// exactly `α₀`; velocities and lag states 0. `alpha0` in rad. With an offset gap the
    /// rigid rotation is to its upper edge `α_c + s` (`α₀` stays the absolute pitch). With
    /// the switched spring on a flexible strip's hinge the rigid rotation is the flap's
    /// about the hinge ([`crate::structure::StructuralModel::flap_rotation`]).
    pub fn initial_state(
        &self,
        airfoil: &Airfoil,
        alpha0: f64,
    ) -> Result<DVector<f64>, ModelError> {
        let s = &airfoil.structure;
        let nd = s.dofs();
        let mut rotation = DVector::zeros(nd);
        match &s.mesh {
            // A strip's hinge switches: the rigid rotation is the flap's, about the hinge.
            Some(_) if s.flap.is_some_and(|f| f.dof == s.switched.dof) => {
                rotation = s.flap_rotation().expect("a strip's flap");
            }
            Some(mesh) => {
                for i in 0..=mesh.elements {
                    rotation[2 * i] = mesh.node_position(i) - s.elastic_axis_x;
                    rotation[2 * i + 1] = 1.0;
                }
            }
            None => rotation[s.switched.dof] = 1.0,
        }
        let modes = s.linear_modes()?;
        let first = modes.shapes.column(0).into_owned();
        let rotation_modal = project(airfoil, rotation)?;
        let first_modal = project(airfoil, first)?;
        // The switched DOF's row: pitch, or the flap with its hinge nonlinear.
        let phi_alpha = &airfoil.basis.switched_row;
        let first_pitch = phi_alpha.dot(&first_modal);
        if first_pitch.abs() < 1e-12 * first_modal.amax() {
            return Err(ModelError::Numerical {
                what: "initial condition",
                detail: "the first linear mode has no pitch".into(),
            });
        }
        // Scale the projected mode so that the modal model's pitch is exactly α₀.
        let rotation_pitch = phi_alpha.dot(&rotation_modal);
        let edge = self.law.upper_edge();
        let modal = &rotation_modal * edge
            + &first_modal * ((alpha0 - edge * rotation_pitch) / first_pitch);
        let mut x = DVector::zeros(self.size());
        x.rows_mut(self.modes, self.modes).copy_from(&modal);
        Ok(x)
    }
}

impl StateSpace {
    /// The state at rest with the physical displacements `displacements` (each DOF's, rad
    /// or m, summed): pitch a rigid rotation of the section about the EA, plunge a
    /// translation of it (positive down), the flap a rotation about its hinge; projected on
    /// the basis by mass-weighted least squares (exact with a complete basis), velocities
    /// and lag states 0. A flap on a structure without one is refused (`--initial`).
    pub fn initial_displacement(
        &self,
        airfoil: &Airfoil,
        displacements: &[(NonlinearDof, f64)],
    ) -> Result<DVector<f64>, ModelError> {
        let s = &airfoil.structure;
        let mut u = DVector::zeros(s.dofs());
        for &(dof, value) in displacements {
            match (dof, &s.mesh, s.flap) {
                (NonlinearDof::Pitch, Some(mesh), _) => {
                    for i in 0..=mesh.elements {
                        u[2 * i] += value * (mesh.node_position(i) - s.elastic_axis_x);
                        u[2 * i + 1] += value;
                    }
                }
                (NonlinearDof::Plunge, Some(mesh), _) => {
                    for i in 0..=mesh.elements {
                        u[2 * i] += value;
                    }
                }
                (NonlinearDof::Pitch, None, _) => u[s.pitch_dof] += value,
                (NonlinearDof::Plunge, None, _) => u[s.plunge_dof] += value,
                (NonlinearDof::Flap, Some(_), Some(_)) => {
                    u += s.flap_rotation().expect("a strip's flap") * value;
                }
                (NonlinearDof::Flap, _, Some(flap)) => u[flap.dof] += value,
                (NonlinearDof::Flap, _, None) => {
                    return Err(ModelError::invalid(
                        "--initial",
                        "flap: the structure has no flap (kind \"typical_section_flap\" and a strip with structure.flap have)",
                    ))
                }
            }
        }
        let modal = project(airfoil, u)?;
        let mut x = DVector::zeros(self.size());
        x.rows_mut(self.modes, self.modes).copy_from(&modal);
        Ok(x)
    }
}

/// The modal coordinates of the physical displacement `u` by mass-weighted least squares:
/// `GM ū = φ_bᵀ M u`.
fn project(airfoil: &Airfoil, u: DVector<f64>) -> Result<DVector<f64>, ModelError> {
    let s = &airfoil.structure;
    let phi = &airfoil.basis.shapes;
    let gm = airfoil.basis.generalized_mass(s);
    let rhs = phi.transpose() * &s.mass * u;
    gm.lu().solve(&rhs).ok_or(ModelError::Numerical {
        what: "initial condition",
        detail: "singular generalized mass".into(),
    })
}

/// The structural DOF and linear stiffness (in `K₀`) of secondary nonlinearity `i` on
/// `dof`; refused (`nonlinearities`) where the structure has no such spring outside the
/// switched one.
fn secondary_spring(
    airfoil: &Airfoil,
    dof: NonlinearDof,
    switched: NonlinearDof,
    i: usize,
) -> Result<(usize, f64), ModelError> {
    let s = &airfoil.structure;
    let refuse = |problem: &str| {
        Err(ModelError::invalid(
            "nonlinearities",
            format!("secondary entry {i} on \"{}\": {problem}", dof.name()),
        ))
    };
    if dof == switched {
        return refuse("that DOF's spring is the switched one");
    }
    match (dof, s.flap) {
        (NonlinearDof::Pitch, _) => Ok((s.pitch_dof, s.pitch_stiffness)),
        (NonlinearDof::Flap, Some(flap)) => Ok((flap.dof, flap.stiffness)),
        (NonlinearDof::Flap, None) => refuse("the structure has no flap"),
        (NonlinearDof::Plunge, _) if s.mesh.is_some() => {
            refuse("plunge nonlinearities are not yet supported on the flexible strip")
        }
        (NonlinearDof::Plunge, _) => Ok((s.plunge_dof, s.plunge_stiffness)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    use crate::test_support::seed;

    /// At U = 0 the eigenvalues are those of the modally damped reduced structure:
    /// λ = −ζω ± iω√(1 − ζ²) for each reduced-model frequency ω.
    #[test]
    fn in_vacuo_eigenvalues_are_damped_modes() {
        let airfoil = seed("flexible", 2400);
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let ss = StateSpace::new(&airfoil, &rfa, 0.0, 0.0).unwrap();
        assert_eq!(ss.size(), 2 * airfoil.basis.len());
        let zeta = airfoil.structure.damping_ratio;
        let mut eig = ss.linear_eigenvalues();
        eig.retain(|l| l.im > 0.0);
        eig.sort_by(|a, b| a.im.total_cmp(&b.im));
        let freqs = airfoil
            .basis
            .linear_frequencies(&airfoil.structure)
            .unwrap();
        for (l, w) in eig.iter().zip(&freqs) {
            let expected = Complex64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
            // Non-symmetric eigensolver on GM ≈ I (round-off 1e-12): 1e-8 relative.
            assert!((l - expected).norm() < 1e-8 * w, "{l} vs {expected}");
        }
    }

    /// The derivation, checked algebraically: every eigenvalue p of the state matrix makes
    /// the Laplace-domain flutter matrix singular,
    /// det(p²GM + pGC + GK − q·Q̃(p b/U)) = 0, with Q̃ the Roger form continued to
    /// ik → p b/U. Smallest singular value below 1e-8 of the matrix norm.
    #[test]
    fn state_matrix_eigenvalues_solve_the_rfa_flutter_determinant() {
        for (kind, ka) in [("rigid", 800), ("flexible", 2400)] {
            let airfoil = seed(kind, ka);
            let rfa = airfoil.fit_rfa(0.0).unwrap();
            let u = 150.0;
            let ss = StateSpace::new(&airfoil, &rfa, u, 0.0).unwrap();
            let s = &airfoil.structure;
            let gm = airfoil.basis.generalized_mass(s);
            let gk = airfoil.basis.generalized_linear_stiffness(s);
            let gc = modal_damping(&gk, &gm, s.damping_ratio).unwrap();
            let b = airfoil.aero.semichord();
            let q = 0.5 * airfoil.spec.aero.air_density * u * u;
            let c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
            for p in ss.linear_eigenvalues() {
                let sb = p * b / u;
                let mut qt = c(&rfa.coefficients[0])
                    + c(&rfa.coefficients[1]) * sb
                    + c(&rfa.coefficients[2]) * sb * sb;
                for (m, beta) in rfa.lag_roots.iter().enumerate() {
                    qt += c(&rfa.coefficients[3 + m]) * (sb / (sb + beta));
                }
                let f = c(&gm) * (p * p) + c(&gc) * p + c(&gk) - qt * Complex64::new(q, 0.0);
                let sv = f.clone().svd(false, false).singular_values;
                assert!(
                    sv.min() < 1e-8 * sv.max(),
                    "{kind}: p = {p}, σ_min/σ_max = {}",
                    sv.min() / sv.max()
                );
            }
        }
    }

    /// The initial condition has pitch α₀ exactly (by construction, to round-off) and
    /// scales with (s, α₀) together; the rigid rotation by s alone gives α = s exactly (the
    /// rigid pitch mode is in the fictitious-mass basis).
    #[test]
    fn initial_state_has_the_requested_pitch() {
        for kind in ["rigid", "flexible"] {
            let airfoil = seed(kind, 2400);
            let rfa = airfoil.fit_rfa(0.0).unwrap();
            let s = 0.5f64.to_radians();
            let ss = StateSpace::new(&airfoil, &rfa, 180.0, s).unwrap();
            let x0 = ss.initial_state(&airfoil, 3.0 * s).unwrap();
            let alpha = ss.outputs.alpha.dot(&x0);
            assert!((alpha - 3.0 * s).abs() < 1e-12 * s, "{kind}: {alpha}");
            let at_gap = ss.initial_state(&airfoil, s).unwrap();
            assert!((ss.outputs.alpha.dot(&at_gap) - s).abs() < 1e-12 * s);
            assert_eq!(ss.outputs.alpha_dot.dot(&x0), 0.0);
            let ss2 = StateSpace::new(&airfoil, &rfa, 180.0, 2.0 * s).unwrap();
            let x2 = ss2.initial_state(&airfoil, 6.0 * s).unwrap();
            assert!((&x2 - &x0 * 2.0).norm() < 1e-12 * x2.norm());
        }
    }

    /// The consistency check every user runs: the linear state-space system (Roger RFA,
    /// modal viscous damping) goes unstable at the p-k flutter speed computed with the
    /// same viscous damping directly on Q(k). They differ only through the RFA's fit error
    /// (ε = max 0.13 % rigid, 0.24 % flexible per element): bound ε on the speed. Measured:
    /// rigid K_α = 2400 213.084 vs 213.215 m/s, rigid 800 165.785 vs 165.922, flexible 2400
    /// 164.778 vs 164.798, flexible 800 165.163 vs 165.251 (≤ 0.08 %).
    #[test]
    fn state_space_flutter_speed_matches_pk() {
        use crate::flutter::pk::{pk, PkDamping, PkOptions};
        use crate::flutter::system::{AeroTable, FlutterSystem, Order};
        for (kind, ka) in [
            ("rigid", 2400),
            ("rigid", 800),
            ("flexible", 2400),
            ("flexible", 800),
        ] {
            let airfoil = seed(kind, ka);
            let rfa = airfoil.fit_rfa(0.0).unwrap();
            let system = FlutterSystem::new(&airfoil, Order::Reduced);
            let table = AeroTable::new();
            let options = PkOptions {
                damping: PkDamping::Viscous,
                ..PkOptions::default()
            };
            let pk_speed = pk(&system, &table, &options)
                .unwrap()
                .flutter
                .unwrap()
                .speed;
            let ss_speed = StateSpace::flutter_speed(&airfoil, &rfa, 2.0 * pk_speed, 100)
                .unwrap()
                .unwrap();
            // The state space differs from p-k only by the RFA: a relative fit error ε moves
            // the flutter speed by about ε/2 (U ∝ q^½); measured |ΔU|/U = 0.48ε, 0.64ε,
            // 0.05ε, 0.22ε (ε = 1.3e-3 rigid, 2.4e-3 flexible), so the bound is ε itself.
            let eps = rfa.max_relative_error;
            let diff = (ss_speed - pk_speed).abs() / pk_speed;
            eprintln!(
                "{kind} K_α = {ka}: p-k {pk_speed:.3} m/s, state space {ss_speed:.3} m/s \
                 ({diff:.2e} = {:.2}ε, ε = {eps:.2e})",
                diff / eps
            );
            assert!(diff < eps, "{kind} {ka}: {ss_speed} vs {pk_speed}, ε {eps}");
        }
    }
}

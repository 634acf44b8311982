//! [`ExactFlow`]: everything the exact propagator precomputes for one system.

use nalgebra::{DMatrix, SMatrix, SVector};

use super::poly::Poly;
use super::run::Field;
use super::transition::Transition;
use crate::deadband::DeadBand;
use crate::error::OdeError;
use crate::region::Region;

/// Degree of the Taylor polynomials (scalar and vector) used inside one cell. With
/// `ρ·τ ≤ 1/2` the first neglected term is below `2^{-19}/19! ≈ 1.6e-23` of the state.
pub const TAYLOR_DEGREE: usize = 18;

/// The most cells one propagation interval is split into (`ρ·h/(1/2)`): a longer output
/// interval is propagated in `p` equal intervals between samples, so that the precomputed
/// sub-grid rows stay small. More than [`MAX_CELLS`] cells per output interval in all is
/// refused with [`OdeError::TooManyCells`].
pub const CELLS_PER_INTERVAL: usize = 64;

/// The most cells per output interval (`CELLS_PER_INTERVAL` times the intervals per
/// sample).
pub const MAX_CELLS: usize = 1 << 32;

/// Bound of `ρ·h_c` for the cell length `h_c`.
const CELL_RHO: f64 = 0.5;

/// The rows that give one scalar output `α = c·x` under one region's field: its value
/// and first two rates on the cell grid, and its Taylor polynomial about any state.
#[derive(Debug, Clone)]
pub(crate) struct OutputRows<const N: usize> {
    /// `α, α̇, α̈` at the interior sub-grid points `j·h_c` (`j = 1 … m−1`, index `j − 1`) as
    /// affine functionals `row·x₀ + constant` of the interval's start state.
    pub grid_rows: Vec<[SVector<f64, N>; 3]>,
    /// The constants of `grid_rows`.
    pub grid_constants: Vec<[f64; 3]>,
    /// `c A^k`, `k = 0 … K`.
    pub taylor_rows: Vec<SVector<f64, N>>,
    /// `c A^{k−1} b` (`k ≥ 1`; 0 for `k = 0`).
    pub taylor_constants: Vec<f64>,
}

impl<const N: usize> OutputRows<N> {
    /// The rows of `c·x` under `ẋ = a x + b`, on the grid of `cells` cells of transition
    /// `cell`.
    pub(crate) fn new(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
        c: &SVector<f64, N>,
        cell: &Transition<N>,
        cells: usize,
    ) -> OutputRows<N> {
        let mut taylor_rows = Vec::with_capacity(TAYLOR_DEGREE + 1);
        let mut taylor_constants = Vec::with_capacity(TAYLOR_DEGREE + 1);
        let mut row = *c;
        taylor_rows.push(row);
        taylor_constants.push(0.0);
        for _ in 1..=TAYLOR_DEGREE {
            taylor_constants.push(row.dot(b));
            row = a.transpose() * row;
            taylor_rows.push(row);
        }
        // Functionals ℓ(x) = r·x + κ of the state at j·h_c, composed cell by cell:
        // ℓ⁽ʲ⁾ = ℓ⁽ʲ⁻¹⁾ ∘ T_cell, i.e. r ← Φᵀr, κ ← r·Γ + κ.
        let mut rows = [taylor_rows[0], taylor_rows[1], taylor_rows[2]];
        let mut constants = [0.0, taylor_constants[1], taylor_constants[2]];
        let mut grid_rows = Vec::with_capacity(cells.saturating_sub(1));
        let mut grid_constants = Vec::with_capacity(cells.saturating_sub(1));
        for _ in 1..cells {
            for i in 0..3 {
                constants[i] += rows[i].dot(&cell.gamma);
                rows[i] = cell.phi.transpose() * rows[i];
            }
            grid_rows.push(rows);
            grid_constants.push(constants);
        }
        OutputRows {
            grid_rows,
            grid_constants,
            taylor_rows,
            taylor_constants,
        }
    }

    /// `[α, α̇, α̈]` at `x`.
    #[inline(always)]
    pub(crate) fn values(&self, x: &SVector<f64, N>) -> [f64; 3] {
        [
            self.taylor_rows[0].dot(x),
            self.taylor_rows[1].dot(x) + self.taylor_constants[1],
            self.taylor_rows[2].dot(x) + self.taylor_constants[2],
        ]
    }

    /// `[α, α̇, α̈]` at the interior grid point `j` (1 … m−1) of an interval that starts at
    /// `x0`.
    #[inline(always)]
    pub(crate) fn grid_values(&self, j: usize, x0: &SVector<f64, N>) -> [f64; 3] {
        let rows = &self.grid_rows[j - 1];
        let k = &self.grid_constants[j - 1];
        [
            rows[0].dot(x0) + k[0],
            rows[1].dot(x0) + k[1],
            rows[2].dot(x0) + k[2],
        ]
    }

    /// The Taylor polynomial of `α(τ)` about `x`.
    #[inline]
    pub(crate) fn poly(&self, x: &SVector<f64, N>) -> Poly {
        let mut a = [0.0; TAYLOR_DEGREE + 1];
        let mut factorial = 1.0;
        for (k, (coefficient, (row, constant))) in a
            .iter_mut()
            .zip(self.taylor_rows.iter().zip(&self.taylor_constants))
            .enumerate()
        {
            if k > 0 {
                factorial *= k as f64;
            }
            *coefficient = (row.dot(x) + constant) / factorial;
        }
        Poly { a }
    }
}

/// One region's precomputed operators.
#[derive(Debug, Clone)]
pub(crate) struct RegionFlow<const N: usize> {
    /// `A_r`.
    pub a: Box<SMatrix<f64, N, N>>,
    /// `b_r`.
    pub b: SVector<f64, N>,
    /// Transition over the output interval.
    pub interval: Transition<N>,
    /// Transition over one cell.
    pub cell: Transition<N>,
    /// The rows of the switching output.
    pub rows: OutputRows<N>,
    /// `tr A_r`.
    pub trace: f64,
}

impl<const N: usize> RegionFlow<N> {
    /// The region's field and cell transition.
    #[inline(always)]
    pub(crate) fn field(&self) -> Field<'_, N> {
        Field {
            a: self.a.as_ref(),
            b: &self.b,
            cell: &self.cell,
        }
    }

    fn new(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
        c: &SVector<f64, N>,
        h: f64,
        cells: usize,
    ) -> RegionFlow<N> {
        let (interval, cell) = transitions(a, b, h, cells);
        let rows = OutputRows::new(a, b, c, &cell, cells);
        RegionFlow {
            a: Box::new(*a),
            b: *b,
            interval,
            cell,
            rows,
            trace: a.trace(),
        }
    }
}

/// The transitions of `ẋ = a x + b` over the propagation interval `h` and over one of its
/// `cells` cells.
pub(crate) fn transitions<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    h: f64,
    cells: usize,
) -> (Transition<N>, Transition<N>) {
    let h_cell = h / cells as f64;
    (Transition::new(a, b, h), Transition::new(a, b, h_cell))
}

/// The exact propagator of a dead-band piecewise-affine system for one output interval:
/// see the [module docs](super).
#[derive(Debug, Clone)]
pub struct ExactFlow<const N: usize> {
    pub(crate) regions: [RegionFlow<N>; 3],
    pub(crate) lower: f64,
    pub(crate) upper: f64,
    pub(crate) grid: Grid,
    pub(crate) continuous: bool,
}

/// Refuse a band whose half-width is not finite and ≥ 0, or whose centre or edges are not
/// finite (in that order).
pub(crate) fn check_bands(
    mut half_widths: impl Iterator<Item = f64>,
    mut centres_and_edges: impl Iterator<Item = f64>,
) -> Result<(), OdeError> {
    if half_widths.any(|s| !(s.is_finite() && s >= 0.0)) {
        return Err(OdeError::InvalidOptions(
            "dead-band half-width must be finite and >= 0",
        ));
    }
    if !centres_and_edges.all(f64::is_finite) {
        return Err(OdeError::InvalidOptions(
            "dead-band centre and edges must be finite",
        ));
    }
    Ok(())
}

/// Refuse non-finite matrices or vectors (forcings and output rows).
pub(crate) fn check_finite<'m, const N: usize>(
    mut matrices: impl Iterator<Item = &'m SMatrix<f64, N, N>>,
    mut vectors: impl Iterator<Item = &'m SVector<f64, N>>,
) -> Result<(), OdeError> {
    let finite = matrices.all(|m| m.iter().all(|v| v.is_finite()))
        && vectors.all(|v| v.iter().all(|x| x.is_finite()));
    if !finite {
        return Err(OdeError::NonFinite { t: 0.0 });
    }
    Ok(())
}

/// How an output interval is split: `per_sample` propagation intervals of `h`, each of
/// `cells` cells of `h_cell = h/cells` with `ρ·h_cell ≤ 1/2` (`rho` the spectral-radius
/// bound `ρ` of the system's matrices, 1/s). Every exact propagator keeps one.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub per_sample: usize,
    pub h: f64,
    pub cells: usize,
    pub h_cell: f64,
    pub rho: f64,
}

impl Grid {
    /// Refuse an output interval that is not a finite number > 0.
    pub(crate) fn check(output_interval: f64) -> Result<(), OdeError> {
        if output_interval.is_finite() && output_interval > 0.0 {
            Ok(())
        } else {
            Err(OdeError::InvalidOptions(
                "output interval must be a finite number > 0",
            ))
        }
    }

    /// The split of `output_interval` for the largest spectral-radius bound `ρ` of
    /// `matrices` (1/s).
    pub(crate) fn for_matrices<'m, const N: usize>(
        output_interval: f64,
        matrices: impl Iterator<Item = &'m SMatrix<f64, N, N>>,
    ) -> Result<Grid, OdeError> {
        let rho = matrices.map(spectral_radius_bound).fold(0.0, f64::max);
        Grid::new(output_interval, rho)
    }

    /// The output interval, s.
    pub(crate) fn output_interval(&self) -> f64 {
        self.h * self.per_sample as f64
    }

    /// The split of `output_interval` (s) for the spectral-radius bound `rho` (1/s).
    pub(crate) fn new(output_interval: f64, rho: f64) -> Result<Grid, OdeError> {
        Grid::check(output_interval)?;
        let needed = (output_interval * rho / CELL_RHO).ceil().max(1.0);
        if needed > MAX_CELLS as f64 {
            return Err(OdeError::TooManyCells {
                output_interval,
                spectral_radius: rho,
                cells: needed,
                max: MAX_CELLS,
            });
        }
        let per_sample = (needed / CELLS_PER_INTERVAL as f64).ceil().max(1.0) as usize;
        let h = output_interval / per_sample as f64;
        let cells = (h * rho / CELL_RHO).ceil().max(1.0) as usize;
        Ok(Grid {
            per_sample,
            h,
            cells,
            h_cell: h / cells as f64,
            rho,
        })
    }
}

/// Taylor degree that makes `(ρτ)^K/K!` negligible (`< 1e-20`), at most
/// [`TAYLOR_DEGREE`].
pub(crate) fn degree_for(rho: f64, tau: f64) -> usize {
    let z = rho * tau.abs();
    let mut term = 1.0;
    for k in 1..=TAYLOR_DEGREE {
        term *= z / k as f64;
        if term < 1e-20 && k >= 2 {
            return k;
        }
    }
    TAYLOR_DEGREE
}

/// `‖A^16‖₁^{1/16}`, an upper bound of the spectral radius (Gelfand), by four squarings of
/// `A/‖A‖₁`.
pub(crate) fn spectral_radius_bound<const N: usize>(a: &SMatrix<f64, N, N>) -> f64 {
    let norm1 = |m: &DMatrix<f64>| {
        m.column_iter()
            .map(|col| col.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let mut m = DMatrix::from_iterator(N, N, a.iter().copied());
    let scale = norm1(&m);
    if scale == 0.0 {
        return 0.0;
    }
    m /= scale;
    for _ in 0..4 {
        m = &m * &m;
    }
    scale * norm1(&m).powf(1.0 / 16.0)
}

/// Whether the fields of `from` and `to` agree on the surface `c·x = edge`:
/// `A_to − A_from = d cᵀ` and `b_to − b_from = −d·edge` (to `1e-10` relative).
pub(crate) fn continuous_across<const N: usize>(
    a_from: &SMatrix<f64, N, N>,
    b_from: &SVector<f64, N>,
    a_to: &SMatrix<f64, N, N>,
    b_to: &SVector<f64, N>,
    c: &SVector<f64, N>,
    edge: f64,
) -> bool {
    let da = a_to - a_from;
    let db = b_to - b_from;
    let cc = c.dot(c);
    if cc == 0.0 {
        return da.amax() == 0.0 && db.amax() == 0.0;
    }
    let d = da * c / cc;
    let residual_a = (da - d * c.transpose()).amax();
    let residual_b = (db + d * edge).amax();
    let scale = a_from.amax().max(a_to.amax()).max(f64::MIN_POSITIVE);
    residual_a <= 1e-10 * scale
        && residual_b <= 1e-10 * (db.amax() + (d * edge).amax()).max(f64::MIN_POSITIVE)
}

impl<const N: usize> ExactFlow<N> {
    /// Precompute the propagator of `system` for samples every `output_interval` seconds.
    pub fn new(system: &DeadBand<N>, output_interval: f64) -> Result<ExactFlow<N>, OdeError> {
        Grid::check(output_interval)?;
        check_bands(
            [system.s].into_iter(),
            [system.centre, system.lower(), system.upper()].into_iter(),
        )?;
        check_finite(system.a.iter(), system.b.iter().chain([&system.c]))?;
        let grid = Grid::for_matrices(output_interval, system.a.iter())?;
        let region = |r: Region| {
            let i = r.index();
            RegionFlow::new(&system.a[i], &system.b[i], &system.c, grid.h, grid.cells)
        };
        let (lower, upper) = (system.lower(), system.upper());
        // Continuous across both edges of the gap: its field against each neighbour's.
        let gap = Region::Gap.index();
        let continuous = Region::Gap.exits(lower, upper).all(|exit| {
            let to = exit.to.index();
            continuous_across(
                &system.a[gap],
                &system.b[gap],
                &system.a[to],
                &system.b[to],
                &system.c,
                exit.edge,
            )
        });
        Ok(ExactFlow {
            regions: Region::ALL.map(region),
            lower,
            upper,
            grid,
            continuous,
        })
    }

    /// The output interval, s.
    pub fn output_interval(&self) -> f64 {
        self.grid.output_interval()
    }

    /// Propagation intervals per output interval.
    pub fn intervals_per_sample(&self) -> usize {
        self.grid.per_sample
    }

    /// Cells per propagation interval.
    pub fn cells(&self) -> usize {
        self.grid.cells
    }

    /// The spectral-radius bound `ρ` (1/s) that set the cell length.
    pub fn spectral_radius_bound(&self) -> f64 {
        self.grid.rho
    }

    /// Whether the regions' fields agree on the band edges (the tangent map then needs no
    /// saltation: see the [module docs](super)).
    pub fn is_continuous(&self) -> bool {
        self.continuous
    }

    /// The region of `α` (edges belong to the gap).
    pub fn region_of(&self, alpha: f64) -> Region {
        Region::of(alpha, self.lower, self.upper)
    }

    /// The switching output `α = c·x`.
    pub fn alpha(&self, x: &SVector<f64, N>) -> f64 {
        self.regions[1].rows.taylor_rows[0].dot(x)
    }

    #[inline(always)]
    pub(crate) fn region(&self, band: Region) -> &RegionFlow<N> {
        &self.regions[band.index()]
    }

    /// `band`'s field and cell transition.
    #[inline(always)]
    pub(crate) fn field(&self, band: Region) -> Field<'_, N> {
        self.region(band).field()
    }

    /// `[α, α̇, α̈]` at `x` under `band`'s field.
    #[inline(always)]
    pub(crate) fn values(&self, band: Region, x: &SVector<f64, N>) -> [f64; 3] {
        self.region(band).rows.values(x)
    }

    /// `[α, α̇, α̈]` at the interior grid point `j` (1 … m−1) of an interval that starts at
    /// `x0` in `band`.
    #[inline(always)]
    pub(crate) fn grid_values(&self, band: Region, j: usize, x0: &SVector<f64, N>) -> [f64; 3] {
        self.region(band).rows.grid_values(j, x0)
    }

    /// The Taylor polynomial of `α(τ)` about `x` under `band`'s field.
    #[inline]
    pub(crate) fn poly(&self, band: Region, x: &SVector<f64, N>) -> Poly {
        self.region(band).rows.poly(x)
    }
}

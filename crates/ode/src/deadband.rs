//! A ready-made switched system: affine in each [`Region`] of a scalar output `α = c·x`
//! separated by `α = centre ± s` (a freeplay / dead zone): `ẋ = A_r x + b_r`.

use nalgebra::{SMatrix, SVector};

use crate::region::Region;
use crate::system::SwitchedSystem;

/// Piecewise-affine system with a dead band of half-width `s` about `centre` on `α = c·x`:
/// `ẋ = a[r] x + b[r]` in region `r` (indexed by [`Region::index`], `[Lower, Gap, Upper]`),
/// with edges `α_lo = centre − s` and `α_hi = centre + s`.
///
/// Guard `k` of a region is its [`Region::exit`] `k`: in `Gap`, `α_hi − α ≥ 0` (guard 0,
/// → `Upper`) and `α − α_lo ≥ 0` (guard 1, → `Lower`); in `Upper`, `α − α_hi ≥ 0`
/// (→ `Gap`); in `Lower`, `α_lo − α ≥ 0` (→ `Gap`). Guard rates are exact (`±c·ẋ`).
#[derive(Debug, Clone, PartialEq)]
pub struct DeadBand<const N: usize> {
    /// System matrices `[Lower, Gap, Upper]`.
    pub a: [SMatrix<f64, N, N>; 3],
    /// Constant forcing `[Lower, Gap, Upper]`.
    pub b: [SVector<f64, N>; 3],
    /// Output row: `α = c·x`.
    pub c: SVector<f64, N>,
    /// Half-width of the band (≥ 0).
    pub s: f64,
    /// Centre of the band (0: the band `|α| ≤ s`).
    pub centre: f64,
}

impl<const N: usize> DeadBand<N> {
    /// Output `α = c·x`.
    pub fn alpha(&self, x: &SVector<f64, N>) -> f64 {
        self.c.dot(x)
    }
    /// Lower edge `α_lo = centre − s`.
    pub fn lower(&self) -> f64 {
        self.centre - self.s
    }
    /// Upper edge `α_hi = centre + s`.
    pub fn upper(&self) -> f64 {
        self.centre + self.s
    }
    /// Region of state `x`.
    pub fn region_of(&self, x: &SVector<f64, N>) -> Region {
        Region::of(self.alpha(x), self.lower(), self.upper())
    }
}

impl<const N: usize> SwitchedSystem<N> for DeadBand<N> {
    type Region = Region;

    fn rhs(&self, region: Region, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let i = region.index();
        self.a[i] * x + self.b[i]
    }

    fn guard_count(&self, region: Region) -> usize {
        region.exit_count()
    }

    fn guard(&self, region: Region, k: usize, _t: f64, x: &SVector<f64, N>) -> f64 {
        let a = self.alpha(x);
        region.exit(k, self.lower(), self.upper()).guard(a)
    }

    fn guard_rate(
        &self,
        region: Region,
        k: usize,
        _t: f64,
        _x: &SVector<f64, N>,
        xdot: &SVector<f64, N>,
    ) -> Option<f64> {
        Some(region.exit(k, self.lower(), self.upper()).sign() * self.c.dot(xdot))
    }

    fn next_region(&self, region: Region, k: usize, _t: f64, _x: &SVector<f64, N>) -> Region {
        region.exit(k, self.lower(), self.upper()).to
    }
}

//! A ready-made switched system: linear in each of three bands of a scalar output
//! `α = c·x` separated by `α = ±s` (a freeplay / dead zone): `ẋ = A_band x + b_band`.

use nalgebra::{SMatrix, SVector};

use crate::system::SwitchedSystem;

/// Band of the output `α = c·x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Band {
    /// `α < −s`.
    Lower,
    /// `|α| ≤ s`.
    Gap,
    /// `α > s`.
    Upper,
}

impl Band {
    /// The band containing `alpha` (boundary points belong to the gap).
    pub fn of(alpha: f64, s: f64) -> Band {
        if alpha > s {
            Band::Upper
        } else if alpha < -s {
            Band::Lower
        } else {
            Band::Gap
        }
    }
    fn idx(self) -> usize {
        match self {
            Band::Lower => 0,
            Band::Gap => 1,
            Band::Upper => 2,
        }
    }
}

/// Piecewise-linear system with a dead band of half-width `s` on `α = c·x`:
/// `ẋ = a[band] x + b[band]`, bands indexed `[Lower, Gap, Upper]`.
///
/// Guards: in `Gap`, `s − α ≥ 0` (guard 0, → `Upper`) and `α + s ≥ 0` (guard 1, → `Lower`);
/// in `Upper`, `α − s ≥ 0` (→ `Gap`); in `Lower`, `−s − α ≥ 0` (→ `Gap`). Guard rates are
/// exact (`±c·ẋ`).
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
}

impl<const N: usize> DeadBand<N> {
    /// Output `α = c·x`.
    pub fn alpha(&self, x: &SVector<f64, N>) -> f64 {
        self.c.dot(x)
    }
    /// Band of state `x`.
    pub fn band_of(&self, x: &SVector<f64, N>) -> Band {
        Band::of(self.alpha(x), self.s)
    }
    fn sign(region: Band, k: usize) -> f64 {
        match (region, k) {
            (Band::Gap, 0) | (Band::Lower, _) => -1.0,
            _ => 1.0,
        }
    }
}

impl<const N: usize> SwitchedSystem<N> for DeadBand<N> {
    type Region = Band;

    fn rhs(&self, region: Band, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let i = region.idx();
        self.a[i] * x + self.b[i]
    }

    fn guard_count(&self, region: Band) -> usize {
        if region == Band::Gap {
            2
        } else {
            1
        }
    }

    fn guard(&self, region: Band, k: usize, _t: f64, x: &SVector<f64, N>) -> f64 {
        let a = self.alpha(x);
        match (region, k) {
            (Band::Gap, 0) => self.s - a,
            (Band::Gap, _) => a + self.s,
            (Band::Upper, _) => a - self.s,
            (Band::Lower, _) => -self.s - a,
        }
    }

    fn guard_rate(
        &self,
        region: Band,
        k: usize,
        _t: f64,
        _x: &SVector<f64, N>,
        xdot: &SVector<f64, N>,
    ) -> Option<f64> {
        Some(Self::sign(region, k) * self.c.dot(xdot))
    }

    fn next_region(&self, region: Band, k: usize, _t: f64, _x: &SVector<f64, N>) -> Band {
        match (region, k) {
            (Band::Gap, 0) => Band::Upper,
            (Band::Gap, _) => Band::Lower,
            _ => Band::Gap,
        }
    }
}

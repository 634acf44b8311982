//! The run-time estimate of `--dry-run`: a few points of the grid timed here, scaled to the
//! points a shard computes.

use std::time::Instant;

use freeplay_core::response::respond;
use freeplay_core::ModelError;

use crate::spec::Sweep;

/// Points timed at most (on the grid's diagonal).
const CALIBRATION_POINTS: usize = 5;

/// What a few timed points say about a sweep's cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Mean wall time of one point, s (the time response and its classification's input;
    /// a failing point's time counts too).
    pub per_point: f64,
    /// Wall time of the aerodynamic set-up (one Roger fit), s.
    pub setup: f64,
    /// Points timed.
    pub points: usize,
    /// Aerodynamic fits the sweep builds: 1 when only the freeplay law varies (the fits
    /// are shared), else one per model.
    pub fits: usize,
}

impl Estimate {
    /// Wall time of `points` points on `threads` threads, s: the fits spread over the
    /// threads (at least one fit's time), then the points.
    pub fn total(&self, points: usize, threads: usize) -> f64 {
        self.setup * (self.fits as f64 / threads as f64).max(1.0)
            + self.per_point * points as f64 / threads as f64
    }
}

/// Time up to 5 points on the grid's diagonal, from the first
/// velocity and α₀/s to the last, with the first velocity's fit (itself timed as the
/// set-up).
pub fn estimate(sweep: &Sweep) -> Result<Estimate, ModelError> {
    let (nv, na) = (sweep.velocities.len(), sweep.a0_ratios.len());
    let last = CALIBRATION_POINTS - 1;
    let mut picks: Vec<(usize, usize)> = (0..CALIBRATION_POINTS)
        .map(|i| (i * (nv - 1) / last, i * (na - 1) / last))
        .collect();
    picks.dedup();
    let setup_start = Instant::now();
    let rfa = sweep.airfoil.rfa_at(sweep.velocities[0])?;
    let setup = setup_start.elapsed().as_secs_f64();
    let start = Instant::now();
    for &(vi, ai) in &picks {
        let u = sweep.velocities[vi];
        // Every nonlinearity of the model, as the points run it (the airfoil is the
        // model's: with one nonlinearity `system_with`'s system).
        let ss = sweep.airfoil.response_system_with(&rfa, u)?;
        // A failing point costs its time too; the estimate does not need its result.
        let _ = respond(&sweep.airfoil, &ss, sweep.a0_ratios[ai], &sweep.options);
    }
    let per_point = start.elapsed().as_secs_f64() / picks.len() as f64;
    let fits = if sweep.axes.iter().all(|a| a.path.starts_with("freeplay.")) {
        1
    } else {
        sweep.variants.len()
    };
    Ok(Estimate {
        per_point,
        setup,
        points: picks.len(),
        fits,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fits are spread over the threads, never below one fit's time; the points too.
    #[test]
    fn total_spreads_fits_and_points_over_threads() {
        let e = Estimate {
            per_point: 0.5,
            setup: 2.0,
            points: 5,
            fits: 4,
        };
        // 4 fits on 2 threads: 2 fits' time; 10 points on 2 threads: 5 points' time.
        assert_eq!(e.total(10, 2), 2.0 * 2.0 + 0.5 * 5.0);
        // 4 fits on 8 threads: still one fit's time.
        assert_eq!(e.total(8, 8), 2.0 + 0.5);
    }
}

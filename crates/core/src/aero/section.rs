//! Section coefficients of rigid motion.

use nalgebra::Matrix2;
use num_complex::Complex64;

/// Section lift and moment coefficients of harmonic rigid motion (docs/physics.md conventions):
/// `c_l = L/(q c)`, `c_m = M/(q c²)` (moment about the EA, nose up), per unit pitch
/// amplitude (rad) or per unit heave amplitude in semichords (`h/b`, positive down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionCoefficients {
    /// Reduced frequency `k = ωb/U`.
    pub reduced_frequency: f64,
    /// `∂c_l/∂α`.
    pub cl_alpha: Complex64,
    /// `∂c_l/∂(h/b)`.
    pub cl_h: Complex64,
    /// `∂c_m/∂α`.
    pub cm_alpha: Complex64,
    /// `∂c_m/∂(h/b)`.
    pub cm_h: Complex64,
}

impl SectionCoefficients {
    /// From the 2×2 section matrix in `[h (m), α]` (forces `[−L, M] = q·Q·[h, α]`), for a
    /// section of semichord `b`.
    pub fn from_section_matrix(q: &Matrix2<Complex64>, semichord: f64) -> SectionCoefficients {
        let c = 2.0 * semichord;
        SectionCoefficients {
            reduced_frequency: f64::NAN,
            cl_alpha: -q[(0, 1)] / c,
            cl_h: -q[(0, 0)] * semichord / c,
            cm_alpha: q[(1, 1)] / (c * c),
            cm_h: q[(1, 0)] * semichord / (c * c),
        }
    }

    /// The same with the reduced frequency recorded.
    pub fn at(mut self, k: f64) -> SectionCoefficients {
        self.reduced_frequency = k;
        self
    }
}

//! Response classification: damped, LCO, periodic, chaotic, divergent (no airfoil knowledge).
//!
//! The crate computes features of a sampled response after its transient — Poincaré
//! section at ẏ = 0 ([`poincare`]), spectrum ([`spectrum`]), envelope growth
//! ([`envelope`]), the 0–1 test for chaos ([`zero_one`]) and, for callers who can advance
//! a companion trajectory, the largest Lyapunov exponent ([`lyapunov`]) — and combines them
//! into a [`ResponseClass`] with an auditable [`Classification`] ([`classify()`]).

pub mod classify;
pub mod envelope;
pub mod error;
pub mod lyapunov;
pub mod poincare;
mod rng;
pub mod spectrum;
#[cfg(test)]
#[allow(dead_code)]
mod testutil;
pub mod zero_one;

pub use classify::{classify, Classification, ClassifyOptions, ResponseClass, ResponseInput};
pub use envelope::{envelope, Envelope};
pub use error::ClassifyError;
pub use lyapunov::{
    largest_lyapunov_flow, largest_lyapunov_map, Flow, FlowLyapunovOptions, LyapunovEstimate, Map,
};
pub use poincare::{detect_period, PeriodEstimate, Section, SectionPoint};
pub use spectrum::{spectral_features, SpectralFeatures, SpectralPeak, Spectrum, SpectrumOptions};
pub use zero_one::{zero_one_test, zero_one_test_noisy, ZeroOneOptions, ZeroOneResult};

//! One home for the FFT plans: a per-thread [`FftPlanner`], which keeps every plan it has
//! made, so that the many transforms of one length a sweep thread asks for (the spectrum of
//! every response record, the 0–1 test's hundred frequencies) are planned once. Planning a
//! non-power-of-two length (a Bluestein transform: twiddles by `sin_cos`) costs more than
//! the transform itself. The Hann window of the last length asked is kept per thread
//! too: a sweep's records all have one length, and its cosines cost about as much as the
//! transform.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use rustfft::{Fft, FftPlanner};

thread_local! {
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
    static HANN: RefCell<Option<Rc<[f64]>>> = const { RefCell::new(None) };
}

/// The Hann window of length `n`: `w_i = 0.5 − 0.5 cos(2πi/(n − 1))`, `i = 0 … n−1`
/// (computed once per length and thread; the same numbers as computing it each time).
pub(crate) fn hann(n: usize) -> Rc<[f64]> {
    HANN.with(|cache| {
        let mut cache = cache.borrow_mut();
        match cache.as_ref() {
            Some(w) if w.len() == n => w.clone(),
            _ => {
                let w: Rc<[f64]> = (0..n)
                    .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos())
                    .collect();
                *cache = Some(w.clone());
                w
            }
        }
    })
}

/// The forward transform of length `len` (unnormalised, `e^{-2πi jk/n}`).
pub(crate) fn forward(len: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(len))
}

/// The inverse transform of length `len` (unnormalised: `inverse(forward(x)) = n·x`).
pub(crate) fn inverse(len: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(len))
}

/// The smallest length `≥ n` of the form `2^a·3^b`: transforms of these lengths are
/// rustfft's fastest, and the length is at most `4/3·n` (the widest gap is 9 to 12), where
/// the next power of two can be nearly `2n`.
pub(crate) fn fast_length(n: usize) -> usize {
    let n = n.max(1);
    let mut best = n.next_power_of_two();
    let mut three = 1usize;
    while three < best {
        let mut m = three;
        while m < n {
            m *= 2;
        }
        best = best.min(m);
        three *= 3;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::{fast_length, hann};

    /// The kept window is the formula's, bit for bit, for a length asked again and after
    /// another length replaced it.
    #[test]
    fn hann_window_is_the_formula() {
        for n in [8, 10001, 8, 8, 257] {
            let w = hann(n);
            assert_eq!(w.len(), n);
            for (i, v) in w.iter().enumerate() {
                let direct = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos();
                assert_eq!(v.to_bits(), direct.to_bits(), "n = {n}, i = {i}");
            }
        }
    }

    #[test]
    fn fast_length_is_the_smallest_smooth_length() {
        // Against the definition, by brute force over every length up to 5000.
        let smooth = |mut m: usize| {
            for p in [2, 3] {
                while m % p == 0 {
                    m /= p;
                }
            }
            m == 1
        };
        for n in 1..5000 {
            let expected = (n..).find(|&m| smooth(m)).unwrap();
            assert_eq!(fast_length(n), expected, "n = {n}");
        }
    }
}

//! [`RowPack`]: several dot products with one vector at once, each bit for bit the
//! number nalgebra's `dot` gives.
//!
//! The exact propagator evaluates a handful of fixed rows (`α, α̇, α̈` on the cell grid,
//! the recorded outputs, the Taylor coefficients of the switching output) against every
//! state it passes. One `row.dot(&x)` at a time is a chain of scalar additions; here the
//! rows sit side by side in lanes, `columns[k][r]` = entry `k` of row `r`, and every
//! arithmetic step of nalgebra's dot (0.33: the special cases of 2, 3 and 4 entries, else
//! eight accumulators over blocks of eight entries, summed pairwise into the result, then
//! the remaining entries one by one) is done for all rows in one vector operation. The
//! operations and their order per row are nalgebra's, so the results are the same bits
//! (`dots_are_nalgebras_dot_bit_for_bit` checks it); only the speed changes.

use nalgebra::SVector;

/// `R` rows of length `N`, stored by column for evaluating them together.
#[derive(Debug, Clone, PartialEq)]
pub struct RowPack<const N: usize, const R: usize> {
    /// `columns[k][r]`: entry `k` of row `r`.
    columns: [[f64; R]; N],
}

#[inline(always)]
fn add<const R: usize>(a: [f64; R], b: [f64; R]) -> [f64; R] {
    let mut out = a;
    for (o, b) in out.iter_mut().zip(b) {
        *o += b;
    }
    out
}

impl<const N: usize, const R: usize> RowPack<N, R> {
    /// The pack of `rows` (row `r` in lane `r`).
    pub fn new(rows: &[SVector<f64, N>; R]) -> RowPack<N, R> {
        let mut columns = [[0.0; R]; N];
        for (r, row) in rows.iter().enumerate() {
            for (k, v) in row.iter().enumerate() {
                columns[k][r] = *v;
            }
        }
        RowPack { columns }
    }

    /// Lane `r`'s products `row_r[k]·x[k]`.
    #[inline(always)]
    fn products(&self, k: usize, x: f64) -> [f64; R] {
        let mut p = self.columns[k];
        for v in &mut p {
            *v *= x;
        }
        p
    }

    /// `[row_0·x, …, row_{R−1}·x]`, each equal bit for bit to nalgebra's
    /// `row_r.dot(&x)` (the same operations in the same order).
    #[inline(always)]
    pub fn dots(&self, x: &SVector<f64, N>) -> [f64; R] {
        let x = x.as_slice();
        let p = |k: usize| self.products(k, x[k]);
        match N {
            2 => add(p(0), p(1)),
            3 => add(add(p(0), p(1)), p(2)),
            4 => {
                let a = add(p(0), p(2));
                let b = add(p(1), p(3));
                add(a, b)
            }
            _ => {
                let mut acc = [[0.0; R]; 8];
                let mut i = 0;
                while N - i >= 8 {
                    for (q, a) in acc.iter_mut().enumerate() {
                        *a = add(*a, p(i + q));
                    }
                    i += 8;
                }
                let mut res = [0.0; R];
                for q in 0..4 {
                    res = add(res, add(acc[q], acc[q + 4]));
                }
                for k in i..N {
                    res = add(res, p(k));
                }
                res
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic spread of values: large and small magnitudes, both signs, zeros
    /// of both signs (a product −0.0 meets nalgebra's `0.0 +` accumulator start).
    fn value(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (*seed >> 11) as f64 / (1u64 << 53) as f64;
        match *seed >> 60 {
            0 => 0.0,
            1 => -0.0,
            2 => (u - 0.5) * 1e12,
            3 => (u - 0.5) * 1e-9,
            _ => (u - 0.5) * 7.0,
        }
    }

    fn check<const N: usize, const R: usize>(seed: &mut u64) {
        for _ in 0..200 {
            let rows: [SVector<f64, N>; R] =
                core::array::from_fn(|_| SVector::from_fn(|_, _| value(seed)));
            let x = SVector::<f64, N>::from_fn(|_, _| value(seed));
            let pack = RowPack::new(&rows);
            let got = pack.dots(&x);
            for (r, row) in rows.iter().enumerate() {
                let want = row.dot(&x);
                assert_eq!(
                    got[r].to_bits(),
                    want.to_bits(),
                    "N = {N}, R = {R}, row {r}: {} against nalgebra's {want}",
                    got[r]
                );
            }
        }
    }

    /// Every length nalgebra treats differently (2, 3, 4, below 8, one block of eight,
    /// a block and a rest, two blocks and a rest) and lane counts 1 … 20: the same bits
    /// as nalgebra's `dot`, row by row (exact: the operations are the same).
    #[test]
    fn dots_are_nalgebras_dot_bit_for_bit() {
        let mut seed = 7;
        check::<1, 3>(&mut seed);
        check::<2, 4>(&mut seed);
        check::<3, 4>(&mut seed);
        check::<4, 5>(&mut seed);
        check::<5, 4>(&mut seed);
        check::<7, 1>(&mut seed);
        check::<8, 4>(&mut seed);
        check::<9, 8>(&mut seed);
        check::<12, 4>(&mut seed);
        check::<12, 5>(&mut seed);
        check::<12, 20>(&mut seed);
        check::<16, 4>(&mut seed);
        check::<19, 4>(&mut seed);
        check::<24, 3>(&mut seed);
        check::<40, 8>(&mut seed);
    }
}

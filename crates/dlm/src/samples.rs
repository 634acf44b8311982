//! The distinct kernel-numerator samples of one influence-matrix assembly.
//!
//! Every box pair evaluates the incremental numerator `P(x0, r)` (Landahl's K1 with its
//! phase, less K10) at 3 or 5 points across the sending doublet line, and on a regular
//! lattice most of the `(x0, r)` arguments repeat bit for bit: the 10 × 10 half-wing of
//! the seed (symmetric, quartic) asks for 100 000 samples of which 9 073 are distinct.
//! The plan below lists each distinct argument once (deduplicated by its exact bits, once
//! per lattice); an assembly evaluates the distinct arguments (in parallel) and reads each
//! use from them, so the matrix has the same bits as evaluating every sample where it is
//! used — a memo, not an approximation.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Arc, Mutex};

use num_complex::Complex64;
use rayon::prelude::*;

use crate::geometry::Panel;

/// The sample abscissae ξ = η/e across a doublet line, in the order the polynomial fit
/// reads them (the parabola uses the first three).
pub(crate) const XI: [f64; 5] = [0.0, -1.0, 1.0, -0.5, 0.5];

/// Largest number of sample uses (entries × images × points) memoized; beyond it the
/// table of distinct arguments could outgrow the influence matrix itself, and the
/// assembly evaluates every sample where it is used.
pub(crate) const MAX_MEMO_USES: usize = 1 << 22;

/// Where each numerator sample of an assembly comes from: the distinct arguments `(x0, r)`
/// (first-seen order) and, per use, the index of its argument. It depends on the lattice,
/// the symmetry and the kernel's sample count only — not on `M` or `k` — so it is built
/// once per lattice (see [`plan_for`]).
pub(crate) struct SamplePlan {
    /// Distinct arguments `(x0, r)`.
    pub(crate) distinct: Vec<(f64, f64)>,
    /// Per use (in the assembly's order), the index into `distinct`.
    pub(crate) index: Vec<u32>,
    /// Per entry and doublet line (the sending box's own line, then its image), the
    /// line-integral moments `∫ξⁿ/(ȳ − ξ)² dξ` (n = 0..4): geometry only, like the plan.
    pub(crate) moments: Vec<[f64; 5]>,
    /// Per Mach number (its bits), the steady horseshoe part of every entry
    /// (`Δx/2 · w0`, column-major), most recent last: it depends on the geometry and `M`
    /// only, not on `k`.
    steady: Mutex<Vec<(u64, Arc<Vec<f64>>)>>,
}

/// Mach numbers whose steady parts a plan keeps (a matched-Mach search visits a few).
const STEADY_KEPT: usize = 8;

impl SamplePlan {
    /// Deduplicate `arguments` by their exact bits.
    pub(crate) fn new<I>(arguments: I, moments: Vec<[f64; 5]>) -> SamplePlan
    where
        I: Iterator<Item = (f64, f64)>,
    {
        let mut seen: HashMap<(u64, u64), u32, BuildHasherDefault<BitsHasher>> = HashMap::default();
        let mut distinct = Vec::new();
        let index = arguments
            .map(|(x0, r)| {
                *seen.entry((x0.to_bits(), r.to_bits())).or_insert_with(|| {
                    distinct.push((x0, r));
                    (distinct.len() - 1) as u32
                })
            })
            .collect();
        SamplePlan {
            distinct,
            index,
            moments,
            steady: Mutex::new(Vec::new()),
        }
    }

    /// The steady parts at the Mach number with bits `mach` (built by `build` on first
    /// use, then shared: a hit returns the very values `build` would make).
    pub(crate) fn steady<B>(&self, mach: u64, build: B) -> Arc<Vec<f64>>
    where
        B: FnOnce() -> Vec<f64>,
    {
        kept_or_build(&self.steady, mach, STEADY_KEPT, build)
    }

    /// `p` at every distinct argument, in parallel (each value a pure function of its
    /// argument: the thread count cannot change a bit).
    pub(crate) fn evaluate<P>(&self, p: P) -> Vec<Complex64>
    where
        P: Fn(f64, f64) -> Complex64 + Sync,
    {
        self.distinct.par_iter().map(|&(x0, r)| p(x0, r)).collect()
    }
}

/// The exact description of what a plan depends on: every panel's bits, the symmetry and
/// the sample count.
fn fingerprint(panels: &[Panel], symmetry: bool, points: usize) -> Vec<u64> {
    let mut f = Vec::with_capacity(4 * panels.len() + 2);
    f.push(symmetry as u64);
    f.push(points as u64);
    for p in panels {
        f.extend([p.x_leading, p.chord, p.y1, p.y2].map(f64::to_bits));
    }
    f
}

/// Plans kept (most recent last): a sweep or a study uses one lattice, a comparison a few.
const PLANS_KEPT: usize = 4;

static PLANS: Mutex<Vec<(Vec<u64>, Arc<SamplePlan>)>> = Mutex::new(Vec::new());

/// The plan of `panels` (built by `build` on first use, then shared: a cache keyed by the
/// exact bits of the geometry, so a hit returns the very plan `build` would make).
pub(crate) fn plan_for<B>(
    panels: &[Panel],
    symmetry: bool,
    points: usize,
    build: B,
) -> Arc<SamplePlan>
where
    B: FnOnce() -> SamplePlan,
{
    let key = fingerprint(panels, symmetry, points);
    kept_or_build(&PLANS, key, PLANS_KEPT, build)
}

/// The value kept under `key` in `cache` (most recent last, at most `kept`), or `build`'s
/// kept there: a hit returns the very value `build` would make.
fn kept_or_build<K: PartialEq, V, B>(
    cache: &Mutex<Vec<(K, Arc<V>)>>,
    key: K,
    kept: usize,
    build: B,
) -> Arc<V>
where
    B: FnOnce() -> V,
{
    if let Some((_, v)) = cache
        .lock()
        .expect("DLM cache")
        .iter()
        .find(|(k, _)| *k == key)
    {
        return v.clone();
    }
    let value = Arc::new(build());
    let mut values = cache.lock().expect("DLM cache");
    if values.len() >= kept {
        values.remove(0);
    }
    values.push((key, value.clone()));
    value
}

/// A hasher for pairs of float bit patterns: FxHash's rotate–xor–multiply per word and
/// MurmurHash3's 64-bit finalizer, so the low bits the table indexes by depend on every
/// input bit.
#[derive(Default)]
pub(crate) struct BitsHasher {
    state: u64,
}

impl Hasher for BitsHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, word: u64) {
        self.state = (self.state.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        let mut h = self.state;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        h ^ (h >> 33)
    }
}

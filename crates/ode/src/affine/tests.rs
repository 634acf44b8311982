//! Tests of the exact propagator against closed forms and the Verner path.

use std::f64::consts::PI;

use nalgebra::{Matrix2, Matrix4, SMatrix, SVector, Vector2, Vector4};

use super::transition::{taylor, Transition};
use super::*;
use crate::solver_tests::{deadzone, exact_crossings, harmonic_bands};
use crate::{integrate, DeadBand, Options, Region, Sampler, StopReason};

#[derive(Default)]
struct Log {
    samples: Vec<(f64, Vector2<f64>)>,
    extrema: Vec<(f64, f64, bool)>,
    switches: Vec<(f64, Region, Region)>,
}

impl ExactObserver<2> for Log {
    fn sample(&mut self, t: f64, x: &Vector2<f64>) {
        self.samples.push((t, *x));
    }
    fn extremum(&mut self, t: f64, alpha: f64, maximum: bool) {
        self.extrema.push((t, alpha, maximum));
    }
    fn switch(&mut self, t: f64, from: Region, to: Region) {
        self.switches.push((t, from, to));
    }
}

fn run(sys: &DeadBand<2>, h: f64, x0: Vector2<f64>, duration: f64) -> (ExactOutcome<2>, Log) {
    let flow = ExactFlow::new(sys, h).unwrap();
    let mut log = Log::default();
    let out = propagate(
        &flow,
        &x0,
        &ExactOptions {
            duration,
            bound: None,
        },
        &mut log,
        &mut TangentSet::none(),
    )
    .unwrap();
    (out, log)
}

/// The augmented exponential against closed forms: a harmonic oscillator with a constant
/// force (x = F/ω²(1 − cos ωt)) and the defective free-flight matrix (x = v t + F t²/2),
/// to 1e-15 (Padé 13 is accurate to a few ulps); the Taylor series of degree 18 over
/// ρτ = 1/2 equals the exponential to 1e-15.
#[test]
fn transition_matches_closed_forms() {
    let (w, f, t) = (3.0, 2.0, 0.7);
    let a = Matrix2::new(0.0, 1.0, -w * w, 0.0);
    let b = Vector2::new(0.0, f);
    let tr = Transition::new(&a, &b, t);
    let x = tr.apply(&Vector2::zeros());
    assert!((x[0] - f / (w * w) * (1.0 - (w * t).cos())).abs() < 1e-15);
    assert!((x[1] - f / w * (w * t).sin()).abs() < 1e-15);
    let free = Matrix2::new(0.0, 1.0, 0.0, 0.0);
    let x = Transition::new(&free, &b, t).apply(&Vector2::new(0.0, 1.5));
    assert!((x[0] - (1.5 * t + 0.5 * f * t * t)).abs() < 1e-15);
    assert!((x[1] - (1.5 + f * t)).abs() < 1e-15);
    let tau = 0.5 / w;
    let x0 = Vector2::new(0.3, -0.2);
    let exact = Transition::new(&a, &b, tau).apply(&x0);
    let series = taylor(&a, &b, &x0, tau, 18);
    assert!(
        (exact - series).amax() < 1e-15,
        "{}",
        (exact - series).amax()
    );
}

/// Crossing times of the asymmetric, lightly damped dead-zone oscillator against the closed
/// form, 240 crossings over 189 s (period ≈ 3.04 s). The exact flow's only error is f64
/// round-off in the transitions (about one ulp per product, which makes the amplitude drift
/// linearly in the number of output intervals and the crossing times quadratically, as the
/// listing shows), so the error depends on how many intervals the run takes, not on a
/// tolerance. Required: within 1e-12 s relative to the period (3e-12 s) for all 240 crossings
/// with samples every 0.1 s (1 890 intervals; measured 1.7e-12 s) and for the first 60 with
/// samples every 0.01 s (18 900 intervals; measured 5.2e-13 s; all 240: 7.7e-12 s, against
/// 1.7e-9 s for the Verner path at rtol 1e-12).
#[test]
fn crossing_times_match_closed_form() {
    let (k_u, k_l, c, s, v0) = (4.0, 9.0, 0.005, 0.1, 1.0);
    let sys = deadzone(k_u, k_l, c, s);
    let exact = exact_crossings(k_u, k_l, c, s, v0, 240);
    let period = PI / k_u.sqrt() + PI / k_l.sqrt() + 4.0 * s / v0;
    for (h, checked) in [(0.1, 240), (0.01, 60)] {
        let (out, log) = run(&sys, h, Vector2::new(0.0, v0), exact[239] + 0.1);
        assert_eq!(out.reason, StopReason::End);
        assert_eq!(log.switches.len(), 240);
        assert_eq!(out.stats.switches, 240);
        let errs: Vec<f64> = [0usize, 9, 59, 119, 239]
            .iter()
            .map(|&i| log.switches[i].0 - exact[i])
            .collect();
        let worst = log.switches[..checked]
            .iter()
            .zip(&exact)
            .map(|(sw, te)| (sw.0 - te).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "exact flow, h = {h}: first {checked} crossings max |t − t_exact| = {worst:e} s \
             (at #1,10,60,120,240: {errs:?}); {:?}",
            out.stats
        );
        assert!(worst < 1e-12 * period, "h = {h}: {worst:e}");
        for (i, sw) in log.switches.iter().enumerate() {
            let expect = match i % 4 {
                0 => Region::Upper,
                2 => Region::Lower,
                _ => Region::Gap,
            };
            assert_eq!(sw.2, expect);
        }
    }
}

/// Grazing: the harmonic oscillator x = sin t with the band edge 1e-9 below its peak
/// (s = 1/(1 + 1e-9)): the excursion above s lasts 2·acos(s) ≈ 8.9e-5 s, inside one output
/// interval of 0.1 s and one cell, and no sample lies above s. Both crossings are found at
/// asin(s) and π − asin(s): α̇ = √(1 − s²) ≈ 4.5e-5 there, so the samples' round-off error
/// in α (measured 1.1e-15 against sin t) moves the root by that over α̇ (2.5e-11 s): the
/// tolerance is twice that ratio, computed. With the edge 1e-9 above the peak: no switch.
#[test]
fn grazing_excursion_inside_one_interval_is_two_crossings() {
    let s = 1.0 / (1.0 + 1e-9);
    let (out, log) = run(&harmonic_bands(s), 0.1, Vector2::new(0.0, 1.0), 2.0);
    assert!(log.samples.iter().all(|(_, x)| x[0] <= s));
    assert_eq!(out.stats.switches, 2, "{:?}", log.switches);
    let (t1, t2) = (s.asin(), PI - s.asin());
    let (e1, e2) = (
        (log.switches[0].0 - t1).abs(),
        (log.switches[1].0 - t2).abs(),
    );
    let alpha_error = log
        .samples
        .iter()
        .map(|(t, x)| (x[0] - t.sin()).abs())
        .fold(0.0, f64::max);
    eprintln!("grazing: max sample error of α {alpha_error:e}");
    eprintln!(
        "grazing 1e-9: crossing errors {e1:e}, {e2:e} s (excursion {:e} s)",
        t2 - t1
    );
    let tolerance = 2.0 * alpha_error.max(f64::EPSILON) / (1.0 - s * s).sqrt();
    assert!(e1 < tolerance && e2 < tolerance, "tolerance {tolerance:e}");
    assert_eq!(log.switches[0].2, Region::Upper);
    assert_eq!(log.switches[1].2, Region::Gap);
    let (_, below) = run(
        &harmonic_bands(1.0 / (1.0 - 1e-9)),
        0.1,
        Vector2::new(0.0, 1.0),
        2.0,
    );
    assert!(below.switches.is_empty(), "{:?}", below.switches);
}

/// Energy of the undamped dead-zone oscillator (k = 4, s = 0.1, v₀ = 1; period π + 4s)
/// over 10⁴ cycles (40 000 switches): conserved to 1e-10 relative, measured at every sample
/// (every 0.25 s, 141 600 intervals). The only error is round-off, about one ulp per
/// product (measured 1.2e-10 with samples every 0.05 s: 5× the intervals, 5× the drift).
#[test]
fn energy_is_conserved_over_ten_thousand_cycles() {
    let (k, s) = (4.0, 0.1);
    let period = PI + 4.0 * s;
    let (out, log) = run(
        &deadzone(k, k, 0.0, s),
        0.25,
        Vector2::new(0.0, 1.0),
        1e4 * period,
    );
    let energy = |x: &Vector2<f64>| {
        let d = (x[0].abs() - s).max(0.0);
        0.5 * x[1] * x[1] + 0.5 * k * d * d
    };
    let drift = log
        .samples
        .iter()
        .map(|(_, x)| (energy(x) - 0.5).abs() / 0.5)
        .fold(0.0, f64::max);
    eprintln!(
        "energy over 1e4 cycles: {} switches, max drift {drift:e}",
        out.stats.switches
    );
    assert!((39_999..=40_001).contains(&out.stats.switches));
    assert!(drift < 1e-10, "{drift:e}");
}

/// The exact flow against the Verner path at rtol 1e-12 on the damped asymmetric dead-zone
/// oscillator: every sample within 1e-10 of the amplitude (Verner's own error at that
/// tolerance is ~1e-11), the same switches and extrema.
#[test]
fn exact_flow_matches_verner() {
    let sys = deadzone(4.0, 9.0, 0.02, 0.1);
    let x0 = Vector2::new(0.0, 1.0);
    let (out, log) = run(&sys, 0.01, x0, 30.0);
    struct Samples(Vec<Vector2<f64>>);
    impl crate::Observer<2, Region> for Samples {
        fn wants_dense(&self) -> bool {
            true
        }
        fn observe(&mut self, step: &crate::DenseStep<'_, 2, Region>) -> usize {
            let h = 0.01;
            let mut k = (step.t_start() / h).ceil() as usize;
            while (k as f64) * h <= step.t_end() && self.0.len() <= 3000 {
                if k == self.0.len() {
                    self.0.push(step.state(k as f64 * h));
                }
                k += 1;
            }
            0
        }
    }
    let mut verner = Samples(Vec::new());
    let v = integrate(
        &sys,
        Region::Gap,
        0.0,
        x0,
        30.0,
        &Options::new(1e-12, 1e-14).unwrap(),
        &mut verner,
    )
    .unwrap();
    assert_eq!(v.stats.switches, out.stats.switches);
    let worst = log
        .samples
        .iter()
        .zip(&verner.0)
        .map(|((_, a), b)| (a - b).amax())
        .fold(0.0, f64::max);
    eprintln!(
        "exact vs Verner rtol 1e-12: max sample difference {worst:e}, {} switches, {} extrema",
        out.stats.switches,
        log.extrema.len()
    );
    assert_eq!(log.samples.len(), 3001);
    assert!(worst < 1e-10, "{worst:e}");
}

/// Starting on the band edge at rest (the seed's α₀/s = 1): the region is chosen by where
/// the flow goes. With a constant outward force in the gap, x = s, ẋ = 0 enters the upper
/// band at once (one switch at t = 0); with an inward force it stays in the gap.
#[test]
fn start_on_the_edge_follows_the_flow() {
    let (k, s, f) = (4.0, 0.1, 1.0);
    let mut sys = deadzone(k, k, 0.0, s);
    // A constant force f everywhere keeps the fields continuous at the edges.
    for b in &mut sys.b {
        b[1] += f;
    }
    let (_, log) = run(&sys, 0.01, Vector2::new(s, 0.0), 0.5);
    assert_eq!(
        log.switches.first(),
        Some(&(0.0, Region::Gap, Region::Upper))
    );
    for b in &mut sys.b {
        b[1] -= 2.0 * f;
    }
    let (_, log) = run(&sys, 0.01, Vector2::new(s, 0.0), 0.2);
    assert!(
        log.switches.is_empty() || log.switches[0].0 > 0.0,
        "{:?}",
        log.switches
    );
}

/// The bound stop is located: ẍ = x (|x| ≤ 10, no edges reached) from x = 1, ẋ = 1 grows
/// as eᵗ and reaches 100 at ln 100 (to 1e-13 s).
#[test]
fn bound_stop_is_located() {
    let a = Matrix2::new(0.0, 1.0, 1.0, 0.0);
    let sys = DeadBand {
        a: [a, a, a],
        b: [Vector2::zeros(); 3],
        c: Vector2::new(1.0, 0.0),
        s: 1e3,
        centre: 0.0,
    };
    let flow = ExactFlow::new(&sys, 0.1).unwrap();
    let out = propagate(
        &flow,
        &Vector2::new(1.0, 1.0),
        &ExactOptions {
            duration: 10.0,
            bound: Some(100.0),
        },
        &mut (),
        &mut TangentSet::none(),
    )
    .unwrap();
    assert_eq!(out.reason, StopReason::Bound);
    assert!(
        (out.t - 100f64.ln()).abs() < 1e-13,
        "{}",
        out.t - 100f64.ln()
    );
    assert!((out.x[0] - 100.0).abs() < 1e-11);
}

/// A non-normal linear system (no switching: the edges are far away) with eigenvalues
/// −0.1 ± 2i and −0.5 ± 5i: the Lyapunov spectrum from the tangent flow equals Re λ. The
/// QR estimate converges like C/T (the initial frame's alignment; C ≈ 0.18 measured: error
/// 1.8e-6 at T = 10⁵ s); over T = 4·10⁵ s it is within 1e-6 (measured 6.1e-7). The sum of
/// the exponents equals tr A (Liouville) to round-off (1e-12 relative).
#[test]
fn spectrum_of_a_linear_region_is_re_eig() {
    let block = |sigma: f64, w: f64| Matrix2::new(sigma, w, -w, sigma);
    let mut d = Matrix4::zeros();
    d.fixed_view_mut::<2, 2>(0, 0).copy_from(&block(-0.1, 2.0));
    d.fixed_view_mut::<2, 2>(2, 2).copy_from(&block(-0.5, 5.0));
    let v = Matrix4::new(
        1.0, 0.5, 0.2, 0.0, 0.0, 1.0, 0.3, 0.1, 0.4, 0.0, 1.0, 0.2, 0.0, 0.3, 0.0, 1.0,
    );
    let a: SMatrix<f64, 4, 4> = v * d * v.try_inverse().unwrap();
    let sys = DeadBand {
        a: [a, a, a],
        b: [Vector4::zeros(); 3],
        c: Vector4::new(1.0, 0.0, 0.0, 0.0),
        s: 1e300,
        centre: 0.0,
    };
    let flow = ExactFlow::new(&sys, 0.5).unwrap();
    let mut tangents = TangentSet::spectrum(4, 0.0);
    let x0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
    let out = propagate(
        &flow,
        &x0,
        &ExactOptions {
            duration: 4e5,
            bound: None,
        },
        &mut (),
        &mut tangents,
    )
    .unwrap();
    let l = tangents.exponents();
    let expected = [-0.1, -0.1, -0.5, -0.5];
    let worst = l
        .iter()
        .zip(expected)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let sum: f64 = l.iter().sum();
    eprintln!(
        "linear spectrum {l:?}: max error {worst:e}, sum {sum} vs tr A {}",
        a.trace()
    );
    assert!(worst < 1e-6, "{l:?}");
    assert!((sum - out.mean_trace(&flow)).abs() < 1e-12 * sum.abs());
}

/// The largest exponent of a piecewise system along its orbit: the undamped dead-zone
/// oscillator is conservative and its orbits are periodic, so λ₁ = 0 (the phase direction
/// grows linearly, not exponentially, so the finite-time estimate decays like ln(t)/t):
/// over T = 2000 |λ₁| < 4e-4 (measured 4.2e-5, well below ln(T)/T = 3.8e-3); the sum of
/// the two exponents is the mean trace (0), and with damping c it is −c, to 3e-13
/// (round-off of the QR accumulation: measured 1.9e-15 and 2.7e-14).
#[test]
fn exponents_of_the_dead_zone_oscillator() {
    for c in [0.0, 0.05] {
        let sys = deadzone(4.0, 4.0, c, 0.1);
        let flow = ExactFlow::new(&sys, 0.05).unwrap();
        assert!(flow.is_continuous());
        let mut tangents = TangentSet::spectrum(2, 10.0);
        let out = propagate(
            &flow,
            &Vector2::new(0.0, 1.0),
            &ExactOptions {
                duration: 2000.0,
                bound: None,
            },
            &mut (),
            &mut tangents,
        )
        .unwrap();
        let l = tangents.exponents();
        eprintln!(
            "dead-zone c = {c}: exponents {l:?}, mean trace {}",
            out.mean_trace(&flow)
        );
        assert!((l[0] + l[1] - out.mean_trace(&flow)).abs() < 3e-13);
        assert!((l[0] + l[1] + c).abs() < 3e-13);
        if c == 0.0 {
            assert!(l[0].abs() < 4e-4, "{l:?}");
        }
    }
}

/// Fields that jump at an edge are detected (a tangent flow would need saltation).
#[test]
fn discontinuous_fields_are_refused_for_tangents() {
    let mut sys = deadzone(4.0, 4.0, 0.0, 0.1);
    sys.b[2][1] += 1.0;
    let flow = ExactFlow::new(&sys, 0.05).unwrap();
    assert!(!flow.is_continuous());
    let e = propagate(
        &flow,
        &Vector2::new(0.0, 1.0),
        &ExactOptions {
            duration: 1.0,
            bound: None,
        },
        &mut (),
        &mut TangentSet::<2>::largest(2, 0.0),
    );
    assert!(matches!(e, Err(crate::OdeError::Discontinuous)));
    let _: SVector<f64, 2> = Vector2::zeros();
}

/// Everything [`propagate`] reports, for a bit-for-bit comparison of two builds.
#[derive(Default, PartialEq, Debug)]
struct Trace<const N: usize> {
    samples: Vec<(u64, [u64; N])>,
    events: Vec<(u64, u64, bool)>,
    switches: Vec<(u64, Region, Region)>,
}

impl<const N: usize> ExactObserver<N> for Trace<N> {
    fn sample(&mut self, t: f64, x: &SVector<f64, N>) {
        self.samples
            .push((t.to_bits(), std::array::from_fn(|i| x[i].to_bits())));
    }
    fn extremum(&mut self, t: f64, alpha: f64, maximum: bool) {
        self.events.push((t.to_bits(), alpha.to_bits(), maximum));
    }
    fn switch(&mut self, t: f64, from: Region, to: Region) {
        self.switches.push((t.to_bits(), from, to));
    }
}

/// The AVX2/FMA build of the loop and the portable one give the same bits: samples,
/// extrema, switch times, the final state and the tangent exponents, on a 12-state
/// dead-band system (a dead-zone oscillator coupled to five damped oscillators, many
/// switches as it decays). On a CPU without AVX2 only the portable build exists and the
/// comparison has nothing to compare (it says so).
#[test]
fn propagate_is_the_same_with_and_without_avx2() {
    const N: usize = 12;
    let (k, damping, s, coupling) = (40.0, 0.05, 0.1, 0.3);
    let mut gap = SMatrix::<f64, N, N>::zeros();
    gap[(0, 1)] = 1.0;
    gap[(1, 1)] = -damping;
    for i in 0..5 {
        let (y, v) = (2 + 2 * i, 3 + 2 * i);
        let w = 3.0 + 2.1 * i as f64;
        gap[(y, v)] = 1.0;
        gap[(v, y)] = -w * w;
        gap[(v, v)] = -0.02 * w;
        gap[(1, y)] = coupling;
        gap[(v, 0)] = coupling;
    }
    let mut spring = gap;
    spring[(1, 0)] -= k;
    let mut edge = SVector::<f64, N>::zeros();
    edge[1] = k * s;
    let system = DeadBand {
        a: [spring, gap, spring],
        b: [-edge, SVector::zeros(), edge],
        c: SVector::<f64, N>::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 }),
        s,
        centre: 0.0,
    };
    let flow = ExactFlow::new(&system, 0.01).unwrap();
    let mut x0 = SVector::<f64, N>::zeros();
    x0[0] = 8.0 * s;
    x0[3] = 0.2;
    let options = ExactOptions {
        duration: 40.0,
        bound: Some(100.0 * s),
    };
    let run = |wide: bool| {
        let mut trace = Trace::<N>::default();
        let mut tangents = TangentSet::spectrum(N, 1.0);
        let job = propagate::Job {
            flow: &flow,
            x0: &x0,
            options: &options,
            observer: &mut trace,
            tangents: &mut tangents,
        };
        let outcome = if wide {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: called only when AVX2 and FMA are detected (below).
            unsafe {
                propagate::propagate_avx2(job)
            }
            #[cfg(not(target_arch = "x86_64"))]
            unreachable!()
        } else {
            propagate::propagate_portable(job)
        }
        .unwrap();
        let exponents: Vec<u64> = tangents.exponents().iter().map(|e| e.to_bits()).collect();
        (trace, outcome, exponents)
    };
    let portable = run(false);
    assert!(portable.1.stats.switches > 50, "{:?}", portable.1.stats);
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        let wide = run(true);
        assert_eq!(wide.1, portable.1);
        assert_eq!(wide.2, portable.2);
        assert!(wide.0 == portable.0, "the traces differ");
        eprintln!(
            "AVX2 and portable builds agree bit for bit: {} samples, {} switches",
            wide.0.samples.len(),
            wide.1.stats.switches
        );
        return;
    }
    eprintln!("no AVX2/FMA on this CPU: only the portable build exists");
}

/// A band centred off zero is the centred band shifted: the dead-zone oscillator with its
/// band about `c` (edges c ∓ s, forcing k(c ± s)) started at x₀ + c follows x(t) + c of the
/// centred one along the whole trajectory (every sample, 0.05 s apart, and every switch
/// time), by the exact flow and by Verner (rtol 1e-12, sampled from its dense output), with
/// the same switches. Tolerances (x₀ = 1, so absolute = relative to the amplitude):
/// exact 1e-13 on the samples and switch times (measured 4.3e-14, 2.1e-14: round-off in the
/// shifted guards), Verner 5e-12 (measured 4.8e-13: its own error at rtol 1e-12, which
/// differs between the two runs only through the shifted guards' rounding).
#[test]
fn offset_band_is_the_centred_band_shifted() {
    let (k, s, centre) = (4.0, 0.1, 0.37);
    let centred = deadzone(k, k, 0.05, s);
    // Gap: ẍ = −0.05ẋ; outside: ẍ = −k(x − (c ± s)) − 0.05ẋ.
    let mut shifted = centred.clone();
    shifted.centre = centre;
    shifted.b[0][1] = k * (centre - s);
    shifted.b[2][1] = k * (centre + s);
    let x0 = Vector2::new(1.0, 0.0);
    let shift = Vector2::new(centre, 0.0);
    let (a, log_a) = run(&centred, 0.05, x0, 20.0);
    let (b, log_b) = run(&shifted, 0.05, x0 + shift, 20.0);
    assert_eq!(a.stats.switches, b.stats.switches);
    assert!(a.stats.switches > 10);
    assert_eq!(log_a.samples.len(), log_b.samples.len());
    assert!(log_a.samples.len() > 390);
    let worst_exact = log_a
        .samples
        .iter()
        .zip(&log_b.samples)
        .map(|((ta, xa), (tb, xb))| {
            assert_eq!(ta, tb);
            (xb - xa - shift).amax()
        })
        .fold((b.x - a.x - shift).amax(), f64::max);
    let switch_times = |log: &Log| {
        log.switches
            .iter()
            .map(|w| (w.0, w.1, w.2))
            .collect::<Vec<_>>()
    };
    let (sa, sb) = (switch_times(&log_a), switch_times(&log_b));
    assert_eq!(sa.len(), sb.len());
    let worst_switch = sa
        .iter()
        .zip(&sb)
        .map(|(p, q)| {
            assert_eq!((p.1, p.2), (q.1, q.2));
            (p.0 - q.0).abs()
        })
        .fold(0.0, f64::max);
    let options = Options::new(1e-12, 1e-14).unwrap();
    let verner = |sys: &DeadBand<2>, start: Vector2<f64>| {
        let mut samples = Vec::new();
        let out = integrate(
            sys,
            Region::Upper,
            0.0,
            start,
            20.0,
            &options,
            Sampler::new(0.0, 0.05, |_t: f64, x: &Vector2<f64>| samples.push(*x)),
        )
        .unwrap();
        (out, samples)
    };
    let (va, sva) = verner(&centred, x0);
    let (vb, svb) = verner(&shifted, x0 + shift);
    assert_eq!(sva.len(), svb.len());
    assert!(sva.len() > 390);
    let worst_verner = sva
        .iter()
        .zip(&svb)
        .map(|(xa, xb)| (xb - xa - shift).amax())
        .fold((vb.x - va.x - shift).amax(), f64::max);
    eprintln!(
        "offset band: exact max |Δx| {worst_exact:.1e} over {} samples, switch times {worst_switch:.1e}; \
         Verner {worst_verner:.1e} over {} samples; {} switches",
        log_a.samples.len(),
        sva.len(),
        a.stats.switches
    );
    assert!(worst_exact < 1e-13, "{worst_exact:e}");
    assert!(worst_switch < 1e-13, "{worst_switch:e}");
    assert_eq!(va.stats.switches, vb.stats.switches);
    assert_eq!(va.stats.switches, a.stats.switches);
    assert!(worst_verner < 5e-12, "{worst_verner:e}");
    assert_eq!(
        shifted.region_of(&Vector2::new(centre + 0.5 * s, 0.0)),
        Region::Gap
    );
    assert_eq!(
        shifted.region_of(&Vector2::new(centre - 1.5 * s, 0.0)),
        Region::Lower
    );
}

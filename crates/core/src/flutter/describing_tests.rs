//! The describing-function LCO with a bias against the symmetric one and the time domain.

use super::*;
use crate::freeplay::FreeplayLaw;
use crate::response::{respond, ResponseOptions};
use crate::statespace::StateSpace;
use crate::test_support::model_text;
use crate::ModelSpec;

/// The rigid K_α = 2400 seed model with `fields` added to its `freeplay` object.
fn rigid_with(fields: &str) -> Airfoil {
    let text = model_text("rigid-ka2400")
        .replace("\"gap_deg\": 0.5", &format!("\"gap_deg\": 0.5, {fields}"));
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

fn lpw(offset: bool) -> Airfoil {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../sweeps/models/lee-price-wong.json"
    );
    let mut text = std::fs::read_to_string(path).unwrap();
    if !offset {
        text = text.replace(", \"offset_deg\": 0.5", "");
    }
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

/// The general (biased) solve on the symmetric law is today's single-input LCO: the mean
/// equation's root nearest α_b = 0 is 0 exactly (F₀(0, A) = 0 by symmetry, no preload), so
/// the solve stops at its first iterate with the gain N₁(0, A), which is the single-input
/// N(A) to round-off (1e-14, `dual_input_describing_function_matches_quadrature`); the
/// speed and frequency, smooth functions of it through the same V-g solve, agree to 4e-14
/// relative (measured 3.7e-15 and below: round-off between the two gain formulas).
#[test]
fn biased_describing_function_reduces_to_the_symmetric_one() {
    let airfoil = rigid_with("\"offset_deg\": 0.0");
    let law = airfoil.spec.freeplay_law();
    assert!(law.is_symmetric());
    let table = AeroTable::new();
    let options = LcoOptions::default();
    let (mut worst, mut worst_f): (f64, f64) = (0.0, 0.0);
    for ratio in [1.5, 2.0, 3.0, 10.0] {
        let symmetric = lco_at(&airfoil, &table, ratio, &options).unwrap();
        let biased = biased_lco_at(&airfoil, &table, &law, ratio, &options).unwrap();
        assert_eq!(symmetric.bias_ratio, Some(0.0));
        assert_eq!(biased.bias_ratio, Some(0.0), "A/s {ratio}");
        assert!((biased.stiffness_ratio - symmetric.stiffness_ratio).abs() < 1e-14);
        let (u, v) = (symmetric.flutter.unwrap(), biased.flutter.unwrap());
        let rel = (u.speed - v.speed).abs() / u.speed;
        let rel_f = (u.frequency_hz - v.frequency_hz).abs() / u.frequency_hz;
        worst = worst.max(rel);
        worst_f = worst_f.max(rel_f);
        eprintln!("A/s {ratio}: speed {rel:.1e}, frequency {rel_f:.1e} relative");
        assert!(rel < 4e-14, "A/s {ratio}: {} vs {}", u.speed, v.speed);
        assert!(rel_f < 4e-14, "A/s {ratio}: {rel_f:e}");
    }
    eprintln!(
        "symmetric law through the biased solve: worst relative speed difference {worst:.1e}, \
         frequency {worst_f:.1e}"
    );
}

/// With the elastic axis at the quarter chord (Lee–Price–Wong, a_h = −0.5) a constant
/// pitch carries no steady moment about the axis (k_s = 0 to round-off at every speed), so
/// the offset gap is the symmetric gap shifted: the biased LCO has α_b = α_c and the
/// symmetric gap's gain, speed and frequency, to round-off (α_b/s to 1e-12: k_s/K_α is
/// ~1e-16 and F₀'s slope ~0.5; speeds to 1e-9 relative as above).
#[test]
fn biased_describing_function_at_the_quarter_chord_is_the_shifted_symmetric_gap() {
    let (offset, symmetric) = (lpw(true), lpw(false));
    let law = offset.spec.freeplay_law();
    let centre = law.offset / law.half_gap;
    let table = AeroTable::new();
    let options = LcoOptions::default();
    let ks = static_pitch_stiffness(&offset, &table, options.order, 0.0, 5.0).unwrap();
    assert!(
        ks.abs() < 1e-12 * offset.structure.pitch_stiffness,
        "k_s = {ks}"
    );
    let ratios = [1.5, 2.0, 3.0, 5.0];
    let a = describing_function_lco(&offset, &table, &ratios, &options).unwrap();
    let b = describing_function_lco(&symmetric, &table, &ratios, &options).unwrap();
    for (p, q) in a.points.iter().zip(&b.points) {
        let bias = p.bias_ratio.unwrap();
        assert!(
            (bias - centre).abs() < 1e-12,
            "A/s {}: {bias}",
            p.amplitude_ratio
        );
        assert!((p.stiffness_ratio - q.stiffness_ratio).abs() < 1e-12);
        let (u, v) = (p.flutter.unwrap(), q.flutter.unwrap());
        assert!(
            (u.speed - v.speed).abs() < 1e-9 * v.speed,
            "{} vs {}",
            u.speed,
            v.speed
        );
        assert_eq!(p.stable, q.stable);
    }
}

/// The mean of α over the whole periods (first to last maximum) of a record after its
/// transient, and its half peak-to-peak, rad.
fn mean_and_amplitude(
    airfoil: &Airfoil,
    law: &FreeplayLaw,
    speed: f64,
    a0_ratio: f64,
) -> (f64, f64) {
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let ss = StateSpace::with_law(airfoil, &rfa, speed, law).unwrap();
    let options = ResponseOptions::default();
    let r = respond(airfoil, &ss, a0_ratio, &options).unwrap();
    let tail: Vec<f64> = r
        .simulation
        .samples
        .iter()
        .filter(|p| p.t >= options.transient)
        .map(|p| p.alpha)
        .collect();
    let peaks: Vec<usize> = (1..tail.len() - 1)
        .filter(|&i| tail[i] > tail[i - 1] && tail[i] >= tail[i + 1])
        .collect();
    let (first, last) = (peaks[0], peaks[peaks.len() - 1]);
    let mean = tail[first..last].iter().sum::<f64>() / (last - first) as f64;
    let max = tail.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = tail.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!(
        "  time domain at {speed} m/s: {:?}, period {:?}",
        r.class, r.period
    );
    (mean, (max - min) / 2.0)
}

/// A preloaded (M₀ = 5 N·m/m) and an offset (0.25°) rigid seed section at 175 m/s, on the
/// stable DF branch (between the minimum LCO speed, 148.4 m/s, and linear flutter,
/// 213.8 m/s): the DF's LCO (α_b, A) at that speed, by linear interpolation of the DF curve
/// on a 0.2 grid in A/s, against the time domain (exact flow, 2 s, the last 1 s) started at
/// α₀ = α_b + A: its record mean and half peak-to-peak. Measured: preload α_b/s 0.3268 vs
/// 0.3208, A/s 5.007 vs 5.101 (1.8 %); offset α_b/s 0.5968 vs 0.5949, A/s 5.018 vs 5.111
/// (1.8 %), the symmetric DF's first-harmonic error (1.9 % at 180 m/s,
/// `describing_function_predicts_the_time_domain_lco`). Tolerances: A within 4 % (twice
/// that, the upper end of the symmetric DF's 1.7–3.8 %); α_b within 0.015·s (2.5 times
/// the measured 0.006·s, 2 % of the preloaded bias; the mean is taken over whole periods, first to last maximum, so
/// the window adds no bias of its own beyond the 1e-4-s sampling).
#[test]
fn biased_describing_function_matches_the_time_domain() {
    let table = AeroTable::new();
    let options = LcoOptions::default();
    let speed = 175.0;
    for fields in ["\"preload\": 5.0", "\"offset_deg\": 0.25"] {
        let airfoil = rigid_with(fields);
        let law = airfoil.spec.freeplay_law();
        let s = law.half_gap;
        let ratios: Vec<f64> = (0..=20).map(|i| 3.0 + 0.2 * i as f64).collect();
        let r = describing_function_lco(&airfoil, &table, &ratios, &options).unwrap();
        let curve: Vec<(f64, f64, f64)> = r
            .points
            .iter()
            .filter_map(|p| Some((p.flutter?.speed, p.amplitude_ratio, p.bias_ratio?)))
            .collect();
        let j = curve
            .windows(2)
            .position(|w| (w[0].0 - speed) * (w[1].0 - speed) <= 0.0)
            .expect("the speed is on the DF curve");
        let (lo, hi) = (curve[j], curve[j + 1]);
        let t = (speed - lo.0) / (hi.0 - lo.0);
        let amplitude = lo.1 + t * (hi.1 - lo.1);
        let bias = lo.2 + t * (hi.2 - lo.2);
        let (mean, half) = mean_and_amplitude(&airfoil, &law, speed, amplitude + bias);
        assert!(
            (half / s - amplitude).abs() < 0.04 * amplitude,
            "{fields}: A/s {amplitude} vs {}",
            half / s
        );
        assert!(
            (mean / s - bias).abs() < 0.015,
            "{fields}: α_b/s {bias} vs {}",
            mean / s
        );
        eprintln!(
            "{fields}: DF α_b/s = {bias:.4}, A/s = {amplitude:.4}; time domain mean/s = {:.4}, \
             (max − min)/2s = {:.4}",
            mean / s,
            half / s
        );
    }
}

/// The mean equation is the static problem of the state space: as A → 0 the mean moment
/// F₀(α_b, A) tends to f(α_b)/K_α, so its root is the static equilibrium. For the law of
/// `preload_equilibrium_matches_closed_form_in_each_region` (M_f = 0.25, offset 0.2°) with
/// preloads putting it in each region, at 100 m/s, the root of `k_s α + K_α F₀(α, 1e-9 s) =
/// M₀` against `StateSpace::equilibria` (the RFA's steady term against the table's Q(0);
/// both the same DLM matrix at k = 0): 1e-12 relative (measured 5.4e-16: round-off; F₀
/// is affine in α_b away from the edges once A is below the distance to them).
#[test]
fn biased_describing_function_mean_equation_is_the_static_equilibrium() {
    let table = AeroTable::new();
    let base = rigid_with("\"offset_deg\": 0.2, \"inner_stiffness_ratio\": 0.25");
    let ka = base.structure.pitch_stiffness;
    let rfa = base.fit_rfa(0.0).unwrap();
    let speed = 100.0;
    let ks = static_pitch_stiffness(&base, &table, Order::Reduced, 0.0, speed).unwrap();
    let still = static_pitch_stiffness(&base, &table, Order::Reduced, 0.0, 0.0).unwrap();
    // In vacuo the rigid section's only static pitch stiffness is the spring.
    assert!(still.abs() < 1e-9 * ka, "k_s(0) = {still}");
    let mut worst: f64 = 0.0;
    for factor in [0.5, 3.0, -3.0] {
        let mut law = base.spec.freeplay_law();
        law.preload = factor * 0.25 * ka * law.half_gap;
        let ss = StateSpace::with_law(&base, &rfa, speed, &law).unwrap();
        let eq = ss.equilibria();
        assert_eq!(eq.len(), 1, "{factor}");
        let alpha = mean_pitch(
            &law,
            1e-9 * law.half_gap,
            ks / ka,
            law.preload / ka,
            law.offset,
        )
        .unwrap();
        let rel = (alpha - eq[0].alpha).abs() / eq[0].alpha.abs();
        worst = worst.max(rel);
        assert!(rel < 1e-12, "{factor}: {alpha} vs {}", eq[0].alpha);
    }
    eprintln!("mean equation vs static equilibria: worst relative difference {worst:.1e}");
}

/// Determinism of the parallel paths: the DF LCO over several amplitudes (amplitudes in
/// parallel, the V-g grid's Q(k) prefetched in parallel), a pitch-stiffness study
/// (values in parallel), the Roger fit (its grid's Q(k) prefetched) and the continuation's
/// describing-function start (its three amplitudes in parallel) give the same bits on one
/// thread as on two, each with a fresh table, and the same number of distinct Q(k)
/// evaluations.
#[test]
fn parallel_lco_and_study_are_thread_count_independent() {
    let airfoil = crate::test_support::seed("rigid", 2400);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let table = AeroTable::new();
                let lco = describing_function_lco(
                    &airfoil,
                    &table,
                    &[1.5, 2.0, 5.0],
                    &LcoOptions::default(),
                )
                .unwrap();
                let study = crate::flutter::parameter_study(
                    &airfoil.spec,
                    crate::flutter::StudyParameter::PitchStiffness,
                    &[800.0, 1600.0, 2400.0],
                    &table,
                    crate::flutter::Order::Reduced,
                    &crate::flutter::VgOptions::default(),
                )
                .unwrap();
                // The RFA grid's Q(k), prefetched in parallel by the fit.
                let fit = airfoil.fit_rfa_with(0.0, &table).unwrap();
                // The continuation's DF start: its three V-g analyses in parallel.
                let start = crate::continuation::df_lco(&airfoil, 1.5).unwrap();
                (
                    format!("{lco:?} {study:?} {fit:?} {start:?}"),
                    table.evaluations(),
                )
            })
    };
    assert_eq!(on(1), on(2));
}

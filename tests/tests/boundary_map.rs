//! The fold curve over K_α on the brute-force K_α × U map (`sweeps/pitch-stiffness-map.json`).

mod common;

use std::collections::BTreeMap;

use common::{f64_of, root, rows, str_of};

/// The fold curve over `structure.pitch_stiffness` of the rigid K_α = 2400 section (from
/// the 160 m/s LCO, `max_points` 60: 72 points, K_α 1446 … 3275; the spec's own
/// `boundaries`, `DIR/boundaries/`) lies on the
/// boundary of the shipped K_α × U map `sweeps/pitch-stiffness-map.json` (its freeplay
/// half, `inner_stiffness_ratio` 0: 20 K_α × 30 speeds 100 … 290 m/s at α₀/s = 3). On every
/// K_α row of the map within the curve's K_α range (12 rows, K_α 1550 … 3200, fold
/// 147.769 … 149.240 m/s),
/// with U_fold(K_α) interpolated linearly along the curve:
/// - below the curve by more than one grid step (190/29 m/s) no point oscillates (no `lco`,
///   `periodic` or `chaotic`): the time domain's lowest LCO speed is not below the onset
///   (the map's α₀/s = 3 is the only start it has; the curve is exact for every start);
/// - above it the map has LCOs (class `lco`) at some speed, where the stable branch exists
///   (the lowest 152.4 … 178.6 m/s).
///
/// The map's own lowest oscillating speed on a row may lie several steps above the curve
/// (α₀/s = 3 misses the LCO's basin near the fold): that is the brute force's
/// start-dependence the curve is free of, and is not asserted.
#[test]
fn the_fold_curve_over_pitch_stiffness_bounds_the_map() {
    let out = std::env::temp_dir().join(format!("freeplay-e2e-bmap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let spec = root().join("sweeps/pitch-stiffness-map.json");
    common::sweep_quietly(&spec, &out.join("map"));
    // The spec's own `boundaries`: the fold curve over K_α from the 160 m/s LCO (the
    // start of `common::FOLD_OVER_PITCH_STIFFNESS`), K_α 500:3350, 100:250 m/s, 60 points.
    let curve = rows(&out.join("map"), "boundaries");
    let mut fold: Vec<(f64, f64)> = curve
        .iter()
        .map(|p| (f64_of(p, "parameter"), f64_of(p, "velocity")))
        .collect();
    fold.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(
        fold.windows(2).all(|w| w[0].0 < w[1].0),
        "one fold speed per K_α"
    );
    let (k_lo, k_hi) = (fold[0].0, fold[fold.len() - 1].0);
    eprintln!("curve: {} points, K_α {k_lo:.1} … {k_hi:.1}", fold.len());
    let u_fold = |k: f64| {
        let i = fold.partition_point(|p| p.0 <= k).clamp(1, fold.len() - 1);
        let (a, b) = (fold[i - 1], fold[i]);
        a.1 + (b.1 - a.1) * (k - a.0) / (b.0 - a.0)
    };
    // K_α → [(U, class)] of the freeplay half of the map.
    let mut map: BTreeMap<u64, Vec<(f64, String)>> = BTreeMap::new();
    for row in rows(&out.join("map"), "map") {
        if f64_of(&row, "freeplay.inner_stiffness_ratio") != 0.0 {
            continue;
        }
        let k = f64_of(&row, "structure.pitch_stiffness");
        map.entry(k.to_bits())
            .or_default()
            .push((f64_of(&row, "velocity"), str_of(&row, "class")));
    }
    let step = 190.0 / 29.0;
    let mut checked = 0;
    for (bits, points) in &map {
        let k = f64::from_bits(*bits);
        if !(k_lo..=k_hi).contains(&k) {
            continue;
        }
        let onset = u_fold(k);
        let oscillating = |c: &str| matches!(c, "lco" | "periodic" | "chaotic");
        let below: Vec<_> = points
            .iter()
            .filter(|(u, c)| *u < onset - step && oscillating(c))
            .collect();
        assert!(below.is_empty(), "K_α {k}: {below:?} below {onset}");
        let lowest_lco = points
            .iter()
            .filter(|(u, c)| *u > onset && c == "lco")
            .map(|p| p.0)
            .reduce(f64::min);
        eprintln!("K_α {k:7.1}: fold {onset:.3} m/s, lowest map LCO {lowest_lco:?}");
        assert!(lowest_lco.is_some(), "K_α {k}: no LCO above {onset}");
        checked += 1;
    }
    assert!(checked >= 10, "{checked} rows");
    let _ = std::fs::remove_dir_all(&out);
}

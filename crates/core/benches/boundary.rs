//! A fold curve of about 100 points over `structure.pitch_stiffness`: the rigid K_α = 2400
//! section from its 160 m/s LCO (the time response from α₀/s = 5), the branch to its fold,
//! then up to 75 points each way in K_α 500 … 8000 (the upward side leaves the range after 24) (the start, the branch and the curve timed
//! together, as `freeplay boundary` runs them).
//! `cargo bench -p freeplay-core --bench boundary`; goal: under 10 s on one core.

use criterion::{criterion_group, criterion_main, Criterion};
use freeplay_core::continuation::boundary::{
    boundary, BifurcationKind, BoundaryOptions, Parameter,
};
use freeplay_core::continuation::{ContinuationOptions, Start};
use freeplay_core::ModelSpec;

fn bench(c: &mut Criterion) {
    let text = std::fs::read_to_string(format!(
        "{}/../../sweeps/models/rigid-ka2400.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let spec = ModelSpec::from_json(&text).unwrap();
    let start = Start::Run {
        velocity: 160.0,
        a0_ratio: 5.0,
    };
    let parameter = Parameter {
        path: "structure.pitch_stiffness".into(),
        range: (500.0, 8000.0),
    };
    let options = BoundaryOptions {
        branch: ContinuationOptions {
            speed_range: (100.0, 250.0),
            ..ContinuationOptions::default()
        },
        max_points: 75,
        ..BoundaryOptions::default()
    };
    let run = || boundary(&spec, start, BifurcationKind::Fold, &parameter, &options).unwrap();
    let curve = run();
    eprintln!(
        "fold curve: {} points, K_α {:.1} … {:.1}, stops {:?}",
        curve.points.len(),
        curve.points.first().map_or(f64::NAN, |p| p.parameter),
        curve.points.last().map_or(f64::NAN, |p| p.parameter),
        curve.stops
    );
    let mut g = c.benchmark_group("boundary");
    g.sample_size(10);
    g.bench_function("rigid_ka2400_fold_curve_over_pitch_stiffness", |b| {
        b.iter(run)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! One seed run: rigid K_α = 2400, 180 m/s, α₀/s = 2 (an LCO), 2 s of response, and the
//! Q(k) evaluation of the seed's DLM grid. `cargo bench -p freeplay-core --bench simulate`.

use criterion::{criterion_group, criterion_main, Criterion};
use freeplay_core::simulate::{simulate, SimulationOptions};
use freeplay_core::statespace::StateSpace;
use freeplay_core::{Airfoil, ModelSpec};

fn seed(kind: &str) -> Airfoil {
    let text = std::fs::read_to_string(format!(
        "{}/../../sweeps/models/{kind}-ka2400.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    let airfoil = seed("rigid");
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let s = airfoil.spec.gap_rad();
    let ss = StateSpace::new(&airfoil, &rfa, 180.0, s).unwrap();
    let x0 = ss.initial_state(&airfoil, 2.0 * s).unwrap();
    let options = SimulationOptions::new(2.0, 100.0 * s).unwrap();
    let run = simulate(&ss, &x0, &options).unwrap();
    eprintln!(
        "rigid K_α = 2400, 180 m/s, α₀/s = 2, 2 s: {} steps, {} rejections, {} RHS evaluations, {} switches",
        run.stats.steps, run.stats.rejections, run.stats.rhs_evaluations, run.stats.switches
    );
    c.bench_function("simulate rigid ka2400 180 m/s 2 s", |b| {
        b.iter(|| simulate(&ss, &x0, &options).unwrap().stats.steps)
    });
    let flexible = seed("flexible");
    c.bench_function("modal DLM Q(k) flexible seed grid", |b| {
        b.iter(|| flexible.modal_aero(0.0, 0.3).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);

//! Per-point cost of the time domain on `sweeps/ci.json` (rigid K_α = 2400, 12 × 6 points,
//! 2-s responses), exact propagator against Verner 6(5), one thread, and the floor: one
//! matrix–vector product of the state size times the samples of a run.
//!
//! `cargo bench -p freeplay-core --bench points` (part of `make bench`). The ci grid pass is
//! timed by hand (each point once per integrator, the same state spaces, classification
//! included, as a sweep point runs); criterion times one LCO point and the product. A
//! breakdown pass splits a point's time into classification, recording, the exact flow's
//! set-up, the output intervals with the extrema of α, and the switches.

use std::time::Instant;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use freeplay_classify::ResponseClass;
use freeplay_core::response::{respond, ResponseOptions};
use freeplay_core::simulate::Integrator;
use freeplay_core::statespace::StateSpace;
use freeplay_core::{Airfoil, ModelSpec};
use nalgebra::{SMatrix, SVector};

fn ci_grid() -> (Airfoil, Vec<f64>, Vec<f64>) {
    let dir = format!("{}/../../sweeps", env!("CARGO_MANIFEST_DIR"));
    let spec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/ci.json")).unwrap()).unwrap();
    let values = |axis: &str| -> Vec<f64> {
        spec[axis]["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let model =
        std::fs::read_to_string(format!("{dir}/{}", spec["model"].as_str().unwrap())).unwrap();
    let airfoil = Airfoil::new(&ModelSpec::from_json(&model).unwrap()).unwrap();
    (airfoil, values("velocity"), values("a0_ratio"))
}

/// Mean seconds per non-divergent point of the ci grid, and the classes.
fn ci_pass(
    airfoil: &Airfoil,
    systems: &[StateSpace],
    a0: &[f64],
    integrator: Integrator,
) -> (f64, usize, Vec<Option<ResponseClass>>) {
    let options = ResponseOptions {
        integrator,
        ..ResponseOptions::default()
    };
    let (mut total, mut count, mut classes) = (0.0, 0, Vec::new());
    for ss in systems {
        for &r in a0 {
            let start = Instant::now();
            let response = respond(airfoil, ss, r, &options).unwrap();
            let secs = start.elapsed().as_secs_f64();
            if response.class != Some(ResponseClass::Divergent) {
                total += secs;
                count += 1;
            }
            classes.push(response.class);
        }
    }
    (total / count as f64, count, classes)
}

/// Mean seconds per non-divergent point of the ci grid as a sweep's row measures it
/// (`elapsed_s` of `freeplay-sweep`'s point runner): the state space of each velocity is
/// built inside its first point's time (the runner builds it on first use), then
/// `respond` with the default options (the sweep spec's defaults: classification and the
/// tangent run for the largest Lyapunov exponent included).
fn sweep_pass(
    airfoil: &Airfoil,
    rfa: &freeplay_core::aero::RationalApproximation,
    velocities: &[f64],
    a0: &[f64],
) -> (f64, f64) {
    let options = ResponseOptions::default();
    let law = airfoil.spec.freeplay_law();
    let (mut total, mut setup, mut count) = (0.0, 0.0, 0);
    for &u in velocities {
        let mut system: Option<StateSpace> = None;
        for &r in a0 {
            let start = Instant::now();
            let ss = system.get_or_insert_with(|| {
                let built = airfoil.system_with(rfa, u, &law).unwrap();
                setup += start.elapsed().as_secs_f64();
                built
            });
            let response = respond(airfoil, ss, r, &options).unwrap();
            let secs = start.elapsed().as_secs_f64();
            if response.class != Some(ResponseClass::Divergent) {
                total += secs;
                count += 1;
            }
        }
    }
    (total / count as f64, setup / velocities.len() as f64)
}

fn bench(c: &mut Criterion) {
    let (airfoil, velocities, a0) = ci_grid();
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let s = airfoil.spec.gap_rad();
    let systems: Vec<StateSpace> = velocities
        .iter()
        .map(|&u| StateSpace::new(&airfoil, &rfa, u, s).unwrap())
        .collect();
    let n = systems[0].size();
    let (exact, count, exact_classes) = ci_pass(&airfoil, &systems, &a0, Integrator::Exact);
    let (verner, _, verner_classes) = ci_pass(&airfoil, &systems, &a0, Integrator::Verner);
    let (sweep_path, state_space) = sweep_pass(&airfoil, &rfa, &velocities, &a0);
    println!(
        "bench points: ci.json as a sweep point runs (state space built in the first point \
         of each velocity: {:.3} ms each), one thread: {:.3} ms per non-divergent point",
        state_space * 1e3,
        sweep_path * 1e3
    );
    let differ = exact_classes
        .iter()
        .zip(&verner_classes)
        .filter(|(a, b)| a != b)
        .count();
    // The floor: one product with the 12 × 12 transition per sample (20 000 samples).
    let m = SMatrix::<f64, 12, 12>::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.01);
    let x = SVector::<f64, 12>::from_fn(|i, _| i as f64);
    let reps = 2_000_000;
    let start = Instant::now();
    let mut y = x;
    for _ in 0..reps {
        y = black_box(&m) * black_box(y) * 0.1;
    }
    black_box(y);
    let matvec = start.elapsed().as_secs_f64() / reps as f64;
    let floor = matvec * 20_000.0;
    println!(
        "bench points: ci.json, {count} non-divergent of {} points, state size {n}, one thread: \
         exact {:.3} ms per point, Verner {:.1} ms per point, ratio {:.1}x; classes differ at {differ} points; \
         floor (one {n}x{n} product {:.1} ns x 20000 samples) {:.3} ms",
        exact_classes.len(),
        exact * 1e3,
        verner * 1e3,
        verner / exact,
        matvec * 1e9,
        floor * 1e3
    );
    breakdown(&airfoil, &systems, &a0);
    full_order();
    let ss = StateSpace::new(&airfoil, &rfa, 180.0, s).unwrap();
    for integrator in [Integrator::Exact, Integrator::Verner] {
        let options = ResponseOptions {
            integrator,
            ..ResponseOptions::default()
        };
        c.bench_function(
            &format!("respond {} rigid ka2400 180 m/s a0/s 2", integrator.name()),
            |b| {
                b.iter(|| {
                    respond(&airfoil, &ss, 2.0, &options)
                        .unwrap()
                        .pitch_amplitude_ratio
                })
            },
        );
    }
    {
        use freeplay_core::simulate::{simulate, SimulationOptions};
        let x0 = ss.initial_state(&airfoil, 2.0 * s).unwrap();
        let options = SimulationOptions::new(2.0, 100.0 * s).unwrap();
        c.bench_function("simulate exact rigid ka2400 180 m/s a0/s 2", |b| {
            b.iter(|| simulate(&ss, &x0, &options).unwrap().stats.switches)
        });
    }
    c.bench_function("matvec 12x12", |b| b.iter(|| black_box(&m) * black_box(x)));
}

/// Where a ci point's time goes, per non-divergent point (best of 5 passes over the grid,
/// one thread): the whole `respond` (the sweep's work), its `simulate` (the exact flow with
/// the recorded samples, the flow's set-up included), the exact flow's set-up
/// (`ExactFlow::new`), the propagation alone (no observer), and the same propagation with
/// the band moved out of reach (no switches: the output intervals and the extrema of α
/// only). Their differences: classification, recording, the switches (per switch).
fn breakdown(airfoil: &Airfoil, systems: &[StateSpace], a0: &[f64]) {
    use freeplay_core::response::reference_angle;
    use freeplay_core::simulate::{dead_band, simulate};
    use freeplay_ode::{propagate, DeadBand, ExactFlow, ExactOptions, TangentSet};
    const N: usize = 12;
    let options = ResponseOptions::default();
    let mut points = Vec::new();
    for ss in systems.iter().filter(|ss| ss.size() == N) {
        for &r in a0 {
            let response = respond(airfoil, ss, r, &options).unwrap();
            if response.class == Some(ResponseClass::Divergent) {
                continue;
            }
            let alpha0 = r * reference_angle(ss);
            let system: DeadBand<N> = dead_band(ss);
            let far = DeadBand {
                centre: 1e6,
                ..system.clone()
            };
            points.push((ss, r, alpha0, system, far));
        }
    }
    let best = |f: &dyn Fn() -> usize| -> (f64, usize) {
        let mut best = f64::INFINITY;
        let mut count = 0;
        for _ in 0..5 {
            let start = Instant::now();
            count = f();
            best = best.min(start.elapsed().as_secs_f64());
        }
        (best / points.len() as f64, count)
    };
    let (respond_s, _) = best(&|| {
        points
            .iter()
            .map(|(ss, r, ..)| respond(airfoil, ss, *r, &options).unwrap().poincare.len())
            .sum()
    });
    let (simulate_s, _) = best(&|| {
        points
            .iter()
            .map(|(ss, _, alpha0, ..)| {
                let x0 = ss.initial_state(airfoil, *alpha0).unwrap();
                let o = options.simulation_options(ss, *alpha0).unwrap();
                simulate(ss, &x0, &o).unwrap().stats.switches
            })
            .sum()
    });
    let (setup_s, _) = best(&|| {
        points
            .iter()
            .map(|(_, _, _, system, _)| {
                ExactFlow::new(system, options.output_interval)
                    .unwrap()
                    .cells()
            })
            .sum()
    });
    let run = |far: bool| {
        let flows: Vec<_> = points
            .iter()
            .map(|(ss, _, alpha0, system, away)| {
                let flow = ExactFlow::new(if far { away } else { system }, options.output_interval)
                    .unwrap();
                let x0 = SVector::<f64, N>::from_column_slice(
                    ss.initial_state(airfoil, *alpha0).unwrap().as_slice(),
                );
                let bound = options
                    .simulation_options(ss, *alpha0)
                    .unwrap()
                    .divergence_bound;
                (flow, x0, bound)
            })
            .collect();
        let (seconds, _) = best(&|| {
            flows
                .iter()
                .map(|(flow, x0, bound)| {
                    let o = ExactOptions {
                        duration: options.duration,
                        bound: Some(*bound),
                    };
                    let out = propagate(flow, x0, &o, &mut (), &mut TangentSet::none()).unwrap();
                    out.stats.switches
                })
                .sum()
        });
        let (switches, extrema) = flows.iter().fold((0, 0), |(s, e), (flow, x0, bound)| {
            let o = ExactOptions {
                duration: options.duration,
                bound: Some(*bound),
            };
            let out = propagate(flow, x0, &o, &mut (), &mut TangentSet::none()).unwrap();
            (s + out.stats.switches, e + out.stats.events)
        });
        let n = flows.len() as f64;
        (seconds, switches as f64 / n, extrema as f64 / n)
    };
    let (flow_s, switches, extrema) = run(false);
    let (far_s, _, far_extrema) = run(true);
    println!(
        "bench points: breakdown of {} non-divergent ci points, one thread, per point: respond \
         {:.3} ms = simulate {:.3} ms (exact-flow set-up {:.3} ms, propagation without \
         observer {:.3} ms, recording and the rest {:.3} ms) + classification and the rest \
         {:.3} ms; the propagation: {switches:.0} switches and {extrema:.0} extrema per \
         point, without switches (band out of reach: {far_extrema:.0} extrema) {:.3} ms, so \
         {:.2} us per switch",
        points.len(),
        respond_s * 1e3,
        simulate_s * 1e3,
        setup_s * 1e3,
        flow_s * 1e3,
        (simulate_s - setup_s - flow_s) * 1e3,
        (respond_s - simulate_s) * 1e3,
        far_s * 1e3,
        (flow_s - far_s) / switches * 1e6,
    );
}

/// The full 18-DOF model (108 states), flexible K_α = 2400, 160 m/s, α₀/s = 2: the exact
/// flow over the whole 2-s record against Verner over its first 0.01 s, scaled by 200 (the
/// stiff Verner path's step size is stability-limited, so its cost is linear in time;
/// its step count over 0.01 s is printed beside).
fn full_order() {
    use freeplay_core::simulate::{simulate, SimulationOptions};
    let dir = format!("{}/../../sweeps/models", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(format!("{dir}/flexible-ka2400.json")).unwrap();
    let airfoil = Airfoil::new(&ModelSpec::from_json(&text).unwrap())
        .unwrap()
        .full_order()
        .unwrap();
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let s = airfoil.spec.gap_rad();
    let ss = StateSpace::new(&airfoil, &rfa, 160.0, s).unwrap();
    let x0 = ss.initial_state(&airfoil, 2.0 * s).unwrap();
    let timed = |duration: f64, integrator: Integrator| {
        let mut options = SimulationOptions::new(duration, 100.0 * s).unwrap();
        options.integrator = integrator;
        let start = Instant::now();
        let run = simulate(&ss, &x0, &options).unwrap();
        (start.elapsed().as_secs_f64(), run.stats.steps)
    };
    let (exact, exact_steps) = timed(2.0, Integrator::Exact);
    let (verner, verner_steps) = timed(0.01, Integrator::Verner);
    println!(
        "bench points: full order (108 states), 2 s: exact {exact:.3} s ({exact_steps} intervals); \
         Verner {verner:.3} s for 0.01 s ({verner_steps} steps) = {:.1} s for 2 s; ratio {:.0}x",
        verner * 200.0,
        verner * 200.0 / exact
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);

//! Integrate a 24-state linear chain with a dead-zone spring for 2 s of simulated time.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use freeplay_ode::{integrate, DeadBand, Options, Region};
use nalgebra::{SMatrix, SVector};

const M: usize = 12;
const N: usize = 2 * M;

/// Chain of 12 unit masses (springs k = 400 between neighbours and to the wall at the far
/// end, damping 0.5 % of critical-ish), mass 1 held by a dead-zone spring kg = 900, s = 0.01.
fn system() -> DeadBand<N> {
    let (k, kg, c, s) = (400.0, 900.0, 0.2, 0.01);
    let mut a_gap = SMatrix::<f64, N, N>::zeros();
    for i in 0..M {
        a_gap[(i, M + i)] = 1.0;
        let left = if i > 0 { k } else { 0.0 };
        a_gap[(M + i, i)] = -(left + k);
        if i > 0 {
            a_gap[(M + i, i - 1)] = k;
        }
        if i + 1 < M {
            a_gap[(M + i, i + 1)] = k;
        }
        a_gap[(M + i, M + i)] = -c;
    }
    let mut a_spring = a_gap;
    a_spring[(M, 0)] -= kg;
    let mut b_up = SVector::<f64, N>::zeros();
    b_up[M] = kg * s;
    let b_low = -b_up;
    let mut cvec = SVector::<f64, N>::zeros();
    cvec[0] = 1.0;
    DeadBand {
        a: [a_spring, a_gap, a_spring],
        b: [b_low, SVector::zeros(), b_up],
        c: cvec,
        s,
        centre: 0.0,
    }
}

fn bench(cr: &mut Criterion) {
    let sys = system();
    let mut x0 = SVector::<f64, N>::zeros();
    x0[M] = 1.0; // initial velocity of mass 1
    let opts = Options::default();
    let out = integrate(&sys, Region::Gap, 0.0, x0, 2.0, &opts, ()).unwrap();
    eprintln!(
        "24-state dead band, 2 s, rtol 1e-8: steps = {}, rejections = {}, rhs evaluations = {}, switches = {}",
        out.stats.steps, out.stats.rejections, out.stats.rhs_evaluations, out.stats.switches
    );
    cr.bench_function("deadband_24_states_2s", |b| {
        b.iter(|| {
            integrate(&sys, Region::Gap, 0.0, black_box(x0), 2.0, &opts, ())
                .unwrap()
                .x
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Validation tests: Blair benchmark, Prandtl–Glauert, Theodorsen, symmetry, linearity.

use nalgebra::DVector;
use num_complex::Complex64;

use crate::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn blair(
    kernel: KernelApproximation,
    integral: IntegralApproximation,
    steady: SteadyPart,
    n: usize,
) -> Vec<Complex64> {
    let wing = RectangularWing::new(12.0, 12.0, n, n).unwrap();
    let lat = wing.half_lattice().unwrap();
    let opts = DlmOptions::new(0.5, 1.0)
        .unwrap()
        .with_reference_semichord(6.0)
        .with_kernel(kernel)
        .with_integral(integral)
        .with_steady(steady);
    let d = influence_matrix(&lat, &opts).unwrap();
    let w = DVector::from_element(lat.len(), c(0.0, -1.0));
    solve(&d, &w).unwrap().iter().copied().collect()
}

fn mean(v: &[Complex64]) -> Complex64 {
    v.iter().sum::<Complex64>() / v.len() as f64
}

/// Blair's published box pressures (WL-TR-92-3028), strip-major (root strip first,
/// leading-edge box first), and their mean −2.50384 + 2.84534i.
const BLAIR_BOXES: [(f64, f64); 9] = [
    (-0.54900, 6.2682),
    (-3.8862, 2.4495),
    (-3.8736, 1.1745),
    (-0.59144, 5.8092),
    (-3.6405, 2.1530),
    (-3.6234, 1.0281),
    (-0.58286, 4.5474),
    (-2.8983, 1.4663),
    (-2.8893, 0.71186),
];

#[test]
fn blair_benchmark_reproduced_by_albano_rodden_parabolic_laschka() {
    // Blair's example integrates the whole kernel (steady part included) with the parabolic
    // approximation and Laschka's I1. Our value agrees to ~1e-6; 0.05 % is the tolerance
    // the 5-digit published mean allows with margin, and 5e-4 absolute per box covers the
    // published 4-5 significant digits.
    let target = c(-2.50384, 2.84534);
    let boxes = blair(
        KernelApproximation::Parabolic,
        IntegralApproximation::Laschka,
        SteadyPart::Kernel,
        3,
    );
    let m = mean(&boxes);
    eprintln!(
        "Blair parabolic/Laschka/kernel steady: {m:.6}, rel err {:.2e}",
        (m - target).norm() / target.norm()
    );
    assert!((m - target).norm() / target.norm() < 5e-4, "{m}");
    for (v, &(re, im)) in boxes.iter().zip(BLAIR_BOXES.iter()) {
        assert!((v - c(re, im)).norm() < 5e-4, "{v} vs {re}+{im}i");
    }
    // Desmarais instead of Laschka: the I1 approximation alone moves the answer by < 0.1 %.
    let md = mean(&blair(
        KernelApproximation::Parabolic,
        IntegralApproximation::Desmarais,
        SteadyPart::Kernel,
        3,
    ));
    assert!((md - target).norm() / target.norm() < 1e-3, "{md}");
}

#[test]
fn blair_case_quartic_and_vortex_lattice() {
    // Blair's number carries the error of the parabola on his 4×4-unit boxes
    // (ωe/U = 0.33, ωΔx/U = 0.67). The quartic numerator with either steady
    // discretisation gives a mean 7 % away from Blair on 3×3 and converges, with box
    // refinement, to the same limit as the parabola. Tolerances: quartic VLM vs quartic
    // kernel-steady within 0.5 % on 3×3 (measured 0.1 %: the quartic represents K10
    // well); parabolic kernel-steady vs quartic VLM at 12×12 within 3 % (measured 2.3 %, from
    // 7 % at 3×3: the parabola's steady error shrinks roughly with the box size),
    // and closer than on 3×3.
    use KernelApproximation::{Parabolic, Quartic};
    use SteadyPart::{Kernel, VortexLattice};
    let l = IntegralApproximation::Laschka;
    let q_vlm3 = mean(&blair(Quartic, l, VortexLattice, 3));
    let q_ker3 = mean(&blair(Quartic, l, Kernel, 3));
    let p_ker3 = mean(&blair(Parabolic, l, Kernel, 3));
    let p_vlm3 = mean(&blair(Parabolic, l, VortexLattice, 3));
    let q_vlm12 = mean(&blair(Quartic, l, VortexLattice, 12));
    let p_ker12 = mean(&blair(Parabolic, l, Kernel, 12));
    let p_vlm12 = mean(&blair(Parabolic, l, VortexLattice, 12));
    let rel = |a: Complex64, b: Complex64| (a - b).norm() / b.norm();
    eprintln!("Blair case 3x3: quartic+VLM {q_vlm3:.5}, quartic+kernel {q_ker3:.5}, parabolic+VLM {p_vlm3:.5}, parabolic+kernel {p_ker3:.5}");
    eprintln!("Blair case 12x12: quartic+VLM {q_vlm12:.5}, parabolic+VLM {p_vlm12:.5}, parabolic+kernel {p_ker12:.5}");
    assert!(rel(q_vlm3, q_ker3) < 5e-3);
    assert!(rel(p_ker12, q_vlm12) < 0.03);
    assert!(rel(p_ker12, q_vlm12) < rel(p_ker3, q_vlm3));
    // Same sign pattern as Blair (negative real, positive imaginary part), within 10 %.
    let target = c(-2.50384, 2.84534);
    assert!(rel(q_vlm3, target) < 0.1, "{q_vlm3}");
}

fn theodorsen_c(k: f64) -> Complex64 {
    match k {
        x if (x - 0.1).abs() < 1e-12 => c(0.83192, -0.17230),
        x if (x - 0.3).abs() < 1e-12 => c(0.66497, -0.17932),
        x if (x - 1.0).abs() < 1e-12 => c(0.53944, -0.10027),
        _ => panic!("no C(k) for {k}"),
    }
}
/// Theodorsen c_l per unit h/b (h down) and per unit α about the quarter chord (a = −1/2).
fn theodorsen(k: f64) -> (Complex64, Complex64) {
    let pi = std::f64::consts::PI;
    let ck = theodorsen_c(k);
    let i = c(0.0, 1.0);
    let plunge = -pi * k * k + 2.0 * pi * i * k * ck;
    let a = -0.5;
    let pitch = pi * (i * k + a * k * k) + 2.0 * pi * ck * (1.0 + i * k * (0.5 - a));
    (plunge, pitch)
}

fn midspan_cl(ar: f64, nc: usize, ns: usize, k: f64, mach: f64) -> (Complex64, Complex64) {
    let chord = 1.0;
    let b = 0.5;
    let wing = RectangularWing::new(chord, 0.5 * ar * chord, nc, ns).unwrap();
    let lat = wing.half_lattice().unwrap();
    let opts = DlmOptions::new(mach, k).unwrap();
    let d = influence_matrix(&lat, &opts).unwrap();
    let wp = normalwash_from_downward_deflection(&lat, k, b, |_, _| (c(b, 0.0), c(0.0, 0.0)));
    let wa = normalwash_from_downward_deflection(&lat, k, b, |x, _| {
        (c(x - 0.25 * chord, 0.0), c(1.0, 0.0))
    });
    let pp = solve(&d, &wp).unwrap();
    let pa = solve(&d, &wa).unwrap();
    let sp = strip_section_coefficients(&lat, &pp, 0, 0.25).unwrap();
    let sa = strip_section_coefficients(&lat, &pa, 0, 0.25).unwrap();
    (sp.cl, sa.cl)
}

#[test]
fn theodorsen_explore() {
    for &(ar, ns) in &[(20.0, 20), (100.0, 50), (500.0, 100)] {
        for &k in &[0.1, 0.3, 1.0] {
            let (p, a) = midspan_cl(ar, 10, ns, k, 0.0);
            let (tp, ta) = theodorsen(k);
            eprintln!("AR={ar} k={k}: plunge {p:.4} th {tp:.4} | pitch {a:.4} th {ta:.4}");
        }
    }
}

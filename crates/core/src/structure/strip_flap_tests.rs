//! The strip with a flap (`structure.flap`): the rigid strip's 3-DOF mass matrix against the
//! hinged beam's, and the flexible strip's natural frequencies against the continuous
//! beam's closed form.

use super::*;
use crate::structure::NaturalFrequencies;

/// `sweeps/models/flexible-flap.json` with each `(from, to)` replaced.
pub(crate) fn flexible_flap_with(replacements: &[(&str, &str)]) -> ModelSpec {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../sweeps/models/flexible-flap.json"
    ))
    .unwrap();
    for (from, to) in replacements {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    ModelSpec::from_json(&text).unwrap()
}

/// The rigid strip with a flap is the hinged beam restricted to rigid motions: the hinged
/// mesh's mass projected on `[h, α, β]` (`z = h + (x − x_ea)α + (x − x_h)β·H(x − x_h)`,
/// nodal values and slopes, `β` on the hinge DOF) equals the 3×3 matrix built from the
/// plate's closed-form integrals (`m`, `S_α`, `I_α`, `S_β = μL_f²/2`, `I_β = μL_f³/3`,
/// coupling `I_β + (x_h − x_ea)S_β`), and its stiffness projects to `diag(K_h, K_α, K_β)`
/// (Hermite consistent mass integrates linear motions exactly): round-off, measured 1.3e-16
/// (mass) and 1.9e-15 (stiffness) relative, `ω_β` exact; bounds 1e-15, 2e-14 (8×, 10×),
/// 1e-12 relative.
#[test]
fn rigid_strip_with_flap_is_the_hinged_beam_on_rigid_motions() {
    let flexible = flexible_flap_with(&[]);
    let f = StructuralModel::from_spec(&flexible).unwrap();
    let mut rigid = flexible.clone();
    let StructureSpec::Flexible(s) = &flexible.structure else {
        panic!()
    };
    rigid.structure = StructureSpec::Rigid(s.clone());
    let r = StructuralModel::from_spec(&rigid).unwrap();
    assert_eq!((r.dofs(), f.dofs()), (3, 19));
    let mesh = f.mesh.as_ref().unwrap();
    let beta = f.flap_rotation().unwrap();
    let mut t = DMatrix::zeros(f.dofs(), 3);
    for i in 0..=mesh.elements {
        t[(2 * i, 0)] = 1.0;
        t[(2 * i, 1)] = mesh.node_position(i) - f.elastic_axis_x;
        t[(2 * i + 1, 1)] = 1.0;
    }
    t.set_column(2, &beta);
    let projected = t.transpose() * &f.mass * &t;
    let em = (&projected - &r.mass).norm() / r.mass.norm();
    let kp = t.transpose() * f.stiffness() * &t;
    let ek = (&kp - r.stiffness()).norm() / r.stiffness().norm();
    eprintln!("rigid strip with flap: mass {em:.1e}, stiffness {ek:.1e} relative");
    assert!(em < 1e-15, "{em}\n{projected}\n{}", r.mass);
    assert!(ek < 2e-14, "{ek}\n{kp}\n{}", r.stiffness());
    // The file's ω_β = 1500 rad/s is √(K_β/I_β) of both.
    for m in [&f, &r] {
        let w = m.uncoupled_frequencies().flap.unwrap();
        eprintln!("ω_β {w} rad/s ({:.1e} from 1500)", w - 1500.0);
        assert!((w - 1500.0).abs() < 1e-12 * 1500.0, "{w}");
    }
}

/// The natural frequencies (rad/s) of the continuous strip of `spec` (a uniform
/// Euler–Bernoulli beam, free at both edges, plunge and pitch springs at the elastic axis,
/// a hinge with spring `K_β` at `x_h`) below `max`, by the transfer matrix of the state
/// `[w, w', w'', w''']` (z down): over a length `L`, with `β⁴ = μω²/E'I` and Krylov's
/// functions `S₁ = (cosh βL + cos βL)/2`, `S₂ = (sinh βL + sin βL)/2β`,
/// `S₃ = (cosh βL − cos βL)/2β²`, `S₄ = (sinh βL − sin βL)/2β³` (`S₁' = β⁴S₄`, `S₂' = S₁`,
/// `S₃' = S₂`, `S₄' = S₃`); at the elastic axis the springs' jumps (from the variation of
/// the energy) `E'I Δw'' = K_α w'`, `E'I Δw''' = −K_h w`; at the hinge `w''` and `w'''`
/// continuous and the slope jumping by `β = E'I w''/K_β`. The edge at 0 is free
/// (`w'' = w''' = 0`: the state is `[w₀, w₀', 0, 0]`); the frequencies are the zeros of
/// the 2×2 determinant of `[w'', w''']` at the trailing edge, found by a scan and bisection.
fn continuous_frequencies(spec: &ModelSpec, max: f64) -> Vec<f64> {
    let StructureSpec::Flexible(s) = &spec.structure else {
        panic!()
    };
    let flap = s.flap.as_ref().unwrap();
    let nu = s.poisson_ratio.unwrap_or(0.0);
    let ei = s.youngs_modulus.unwrap() / (1.0 - nu * nu) * s.thickness.powi(3) / 12.0;
    let mu = s.density * s.thickness;
    let (x_e, x_h, c) = (s.elastic_axis * s.chord, flap.hinge_x(s), s.chord);
    let k_beta = flap.hinge_stiffness(s);
    let span = |b: f64, l: f64| -> nalgebra::Matrix4<f64> {
        let (x, b4) = (b * l, b.powi(4));
        let s1 = 0.5 * (x.cosh() + x.cos());
        let s2 = 0.5 * (x.sinh() + x.sin()) / b;
        let s3 = 0.5 * (x.cosh() - x.cos()) / (b * b);
        let s4 = 0.5 * (x.sinh() - x.sin()) / (b * b * b);
        nalgebra::Matrix4::new(
            s1,
            s2,
            s3,
            s4,
            b4 * s4,
            s1,
            s2,
            s3,
            b4 * s3,
            b4 * s4,
            s1,
            s2,
            b4 * s2,
            b4 * s3,
            b4 * s4,
            s1,
        )
    };
    let mut springs = nalgebra::Matrix4::identity();
    springs[(2, 1)] = s.pitch_stiffness / ei;
    springs[(3, 0)] = -s.plunge_stiffness / ei;
    let mut hinge = nalgebra::Matrix4::identity();
    hinge[(1, 2)] = ei / k_beta;
    let det = |w: f64| {
        let b = (mu * w * w / ei).sqrt().sqrt();
        let t = span(b, c - x_h) * hinge * span(b, x_h - x_e) * springs * span(b, x_e);
        t[(2, 0)] * t[(3, 1)] - t[(2, 1)] * t[(3, 0)]
    };
    let steps = 20_000;
    let mut roots = Vec::new();
    let mut previous = (max / steps as f64, det(max / steps as f64));
    for i in 2..=steps {
        let w = max * i as f64 / steps as f64;
        let d = det(w);
        if d.signum() != previous.1.signum() {
            let (mut lo, mut hi) = (previous.0, w);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if det(mid).signum() == det(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        previous = (w, d);
    }
    roots
}

/// The flexible strip with a hinge (`sweeps/models/flexible-flap.json`: the seed's strip,
/// K_α = 2400, hinge at ¾ chord, ω_β = 1500 rad/s) against the continuous beam's closed form
/// [`continuous_frequencies`], through what `freeplay modes` reports
/// ([`NaturalFrequencies`], the full-order linear model, the hinge spring in place), the
/// file's 8 elements and 16, 32. The four lowest modes (97.3, 165.2, 366.2, 835.9 Hz at 8
/// elements); the fourth is the hinge mode (the largest share of β). Measured relative
/// errors (all from above, Rayleigh–Ritz) at 8 elements 3.8e-6, 1.1e-5, 5.0e-5 and 2.5e-4
/// (the hinge mode); at 16 2.4e-7 … 1.7e-5, at 32 1.6e-8 … 1.1e-6 (×14.6–16.2 per
/// halving); bounds: each in [−1e-9, 1e-3] at 8
/// elements (4× the hinge mode's) and falling by more than 12× per halving of the elements
/// (cubic Hermite elements: h⁴, 16×).
#[test]
fn hinge_mode_matches_the_continuous_strip() {
    let mut all = Vec::new();
    for elements in [8, 16, 32] {
        let from = "\"elements\": 8";
        let to = format!("\"elements\": {elements}");
        let spec = flexible_flap_with(&[(from, &to)]);
        let model = StructuralModel::from_spec(&spec).unwrap();
        let f = NaturalFrequencies::new(&model, 6, &spec.reduction).unwrap();
        let fe: Vec<f64> = f.full_hz[..4]
            .iter()
            .map(|h| h * std::f64::consts::TAU)
            .collect();
        let exact = continuous_frequencies(&spec, 1.2 * fe[3]);
        assert!(exact.len() >= 4, "{exact:?}");
        let errors: Vec<f64> = (0..4).map(|j| (fe[j] - exact[j]) / exact[j]).collect();
        // The hinge mode: the mode with the largest β per unit of its largest entry.
        let modes = model.linear_modes().unwrap();
        let flap = model.flap.unwrap().dof;
        let share = |j: usize| {
            let v = modes.shapes.column(j);
            v[flap].abs() / v.amax()
        };
        let hinge = (0..4)
            .max_by(|&a, &b| share(a).total_cmp(&share(b)))
            .unwrap();
        eprintln!(
            "{elements} elements: FE {fe:.3?} rad/s, continuous {:.3?}, errors {errors:?}, hinge mode {hinge}",
            &exact[..4]
        );
        assert_eq!(hinge, 3, "the hinge mode is the fourth");
        all.push(errors);
    }
    for e in &all[0] {
        assert!((-1e-9..1e-3).contains(e), "{all:?}");
    }
    for pair in all.windows(2) {
        for (j, (coarse, fine)) in pair[0].iter().zip(&pair[1]).enumerate() {
            assert!(coarse / fine > 12.0, "mode {j}: {all:?}");
        }
    }
}

//! Butcher tableau of Verner's "most efficient" 6(5) pair with its 6th-order interpolant.
//!
//! Source: J. H. Verner, *Numerically optimal Runge–Kutta pairs with interpolants*,
//! Numer. Algorithms 53 (2010) 383–396, and Verner's tables
//! `RKV65.IIIXb.Efficient.00000144617.081204` (rational coefficients, "Jim Verner's Refuge
//! for Runge–Kutta Pairs"). This is the pair DifferentialEquations.jl calls `Vern6`.
//!
//! * Stages 1–9 form the step; stage 9 is evaluated at the new point (FSAL). The propagated
//!   6th-order solution uses the weights `B = A[8]` (row 9), the embedded 5th-order solution
//!   uses `B_HAT` (which includes stage 9), and the error estimate uses `E = B_HAT - B`.
//! * Stages 10–12 are the extra stages of the 6th-order continuous extension; the interpolant
//!   weights are the polynomials `b_i(θ) = Σ_{j=1..6} R[i][j-1] θ^j`.
//!
//! The coefficients are entered as the published rationals (`num / den`, each literal rounded
//! once to `f64`), so every coefficient is within ~1.5 ulp of its exact value.
#![allow(clippy::excessive_precision, clippy::unreadable_literal)]

/// Number of stages of the step proper (including the FSAL stage).
pub const STEP_STAGES: usize = 9;
/// Number of stages including the three extra stages of the interpolant.
pub const DENSE_STAGES: usize = 12;
/// Classical order of the propagated solution.
pub const ORDER: u32 = 6;
/// Order of the embedded (error-estimating) solution.
pub const EMBEDDED_ORDER: u32 = 5;

/// Nodes `c_i`, i = 1..12.
pub const C: [f64; DENSE_STAGES] = [
    0.0,
    3.0 / 50.0,
    1439.0 / 15000.0,
    1439.0 / 10000.0,
    4973.0 / 10000.0,
    389.0 / 400.0,
    1999.0 / 2000.0,
    1.0,
    1.0,
    1.0 / 2.0,
    207.0 / 250.0,
    7.0 / 25.0,
];

const A21: f64 = 3.0 / 50.0;
const A31: f64 = 519479.0 / 27000000.0;
const A32: f64 = 2070721.0 / 27000000.0;
const A41: f64 = 1439.0 / 40000.0;
const A43: f64 = 4317.0 / 40000.0;
const A51: f64 = 109225017611.0 / 82828840000.0;
const A53: f64 = -417627820623.0 / 82828840000.0;
const A54: f64 = 43699198143.0 / 10353605000.0;
const A61: f64 = -8036815292643907349452552172369.0 / 191934985946683241245914401600.0;
const A63: f64 = 246134619571490020064824665.0 / 1543816496655405117602368.0;
const A64: f64 = -13880495956885686234074067279.0 / 113663489566254201783474344.0;
const A65: f64 = 755005057777788994734129.0 / 136485922925633667082436.0;
const A71: f64 =
    -1663299841566102097180506666498880934230261.0 / 30558424506156170307020957791311384232000.0;
const A73: f64 = 130838124195285491799043628811093033.0 / 631862949514135618861563657970240.0;
const A74: f64 =
    -3287100453856023634160618787153901962873.0 / 20724314915376755629135711026851409200.0;
const A75: f64 = 2771826790140332140865242520369241.0 / 396438716042723436917079980147600.0;
const A76: f64 = -1799166916139193.0 / 96743806114007800.0;
const A81: f64 = -832144750039369683895428386437986853923637763.0
    / 15222974550069600748763651844667619945204887.0;
const A83: f64 = 818622075710363565982285196611368750.0 / 3936576237903728151856072395343129.0;
const A84: f64 = -9818985165491658464841194581385463434793741875.0
    / 61642597962658994069869370923196463581866011.0;
const A85: f64 =
    31796692141848558720425711042548134769375.0 / 4530254033500045975557858016006308628092.0;
const A86: f64 = -14064542118843830075.0 / 766928748264306853644.0;
const A87: f64 = -1424670304836288125.0 / 2782839104764768088217.0;
const A91: f64 = 382735282417.0 / 11129397249634.0;
const A94: f64 = 5535620703125000.0 / 21434089949505429.0;
const A95: f64 = 13867056347656250.0 / 32943296570459319.0;
const A96: f64 = 626271188750.0 / 142160006043.0;
const A97: f64 = -51160788125000.0 / 289890548217.0;
const A98: f64 = 163193540017.0 / 946795234.0;

// Extra stages of the interpolant.
const A10_1: f64 = 35289331988986254405692535758830683.0 / 2135620454874580332949729350544993288.0;
const A10_4: f64 =
    313937014583068512255490687992212890625.0 / 1028247080705354654473994781524199691557.0;
const A10_5: f64 =
    1309307687253621245836726130885318359375.0 / 6321490412177191231557635904400612215708.0;
const A10_6: f64 = -35295844079877524186147726060781875.0 / 27279088881521314684841470427640876.0;
const A10_7: f64 = 794353492803973228770716697389421875.0 / 13906777037439977359946774228636361.0;
const A10_8: f64 = -15228408956329265381787438679500067.0 / 272520859345009876882656783678732.0;
const A10_9: f64 = 28587810357600962662801.0 / 1151340224617184234295192.0;

const A11_1: f64 = 2486392061981208591025761263164027224438868971.0
    / 65173964076983042387381877152862343994140625000.0;
const A11_4: f64 =
    2330654500023704838558579323179918419669.0 / 9313832252765893609365894760182968220625.0;
const A11_5: f64 =
    5283259505481013273874688940942473187741.0 / 16258977397575080328080339260289640472500.0;
const A11_6: f64 =
    9989685106081485386057729811605187743723.0 / 5481427003263510055949691042076757812500.0;
const A11_7: f64 =
    -65815640423883764662985178413751186161.0 / 971969007022721623945108012714453125.0;
const A11_8: f64 =
    183066350554023250298437927498791289370414247.0 / 2772225538584491748887703284492309570312500.0;
const A11_9: f64 = -426178927623072052719640507155669.0 / 11712038417736656029207275390625000.0;
const A11_10: f64 = 3248339841.0 / 30517578125.0;

const A12_1: f64 = 4676747786898097735038451956075910033997933945857.0
    / 41838231186922043164464169766109251031526972656250.0;
const A12_4: f64 =
    1320032412954312695441306548681592444623240.0 / 51248457773784347881352490499724836575577977.0;
const A12_5: f64 = 2087002134582726310861746540254017903014374710.0
    / 551367099344274428347227263044005314054687829.0;
const A12_6: f64 = 3432932836484348829479408524345545011748570706.0
    / 37176735450871998946806722732624135633015625.0;
const A12_7: f64 = -2316434358511265475362584844804601519943610264.0
    / 606481922490173339581866127622363581143375.0;
const A12_8: f64 = 82514605285282414051716141603447021470923168793.0
    / 22107104196177512751528507591142367597656250.0;
const A12_9: f64 =
    -7560161019374651900153317984708038834.0 / 7028170531590816328729091157353515625.0;
const A12_10: f64 =
    -21655450552377696842870155771710589332.0 / 6701278878958685336695179940732421875.0;
const A12_11: f64 = -3194830887993202085244614477336220.0 / 678662636676110315314332975245759.0;

/// Runge–Kutta matrix (strictly lower triangular), rows/columns = stages 1..12.
pub const A: [[f64; DENSE_STAGES]; DENSE_STAGES] = {
    let z = 0.0;
    [
        [z, z, z, z, z, z, z, z, z, z, z, z],
        [A21, z, z, z, z, z, z, z, z, z, z, z],
        [A31, A32, z, z, z, z, z, z, z, z, z, z],
        [A41, z, A43, z, z, z, z, z, z, z, z, z],
        [A51, z, A53, A54, z, z, z, z, z, z, z, z],
        [A61, z, A63, A64, A65, z, z, z, z, z, z, z],
        [A71, z, A73, A74, A75, A76, z, z, z, z, z, z],
        [A81, z, A83, A84, A85, A86, A87, z, z, z, z, z],
        [A91, z, z, A94, A95, A96, A97, A98, z, z, z, z],
        [
            A10_1, z, z, A10_4, A10_5, A10_6, A10_7, A10_8, A10_9, z, z, z,
        ],
        [
            A11_1, z, z, A11_4, A11_5, A11_6, A11_7, A11_8, A11_9, A11_10, z, z,
        ],
        [
            A12_1, z, z, A12_4, A12_5, A12_6, A12_7, A12_8, A12_9, A12_10, A12_11, z,
        ],
    ]
};

/// Weights of the propagated 6th-order solution (= row 9 of `A`; FSAL).
pub const B: [f64; STEP_STAGES] = [A91, 0.0, 0.0, A94, A95, A96, A97, A98, 0.0];

/// Weights of the embedded 5th-order solution.
pub const B_HAT: [f64; STEP_STAGES] = [
    124310637869885675646798613.0 / 2890072468789466426596827670.0,
    0.0,
    0.0,
    265863151737164990361330921875.0 / 1113197271463372303940319369579.0,
    3075493557174030806536302953125.0 / 6843749922042323876546949699876.0,
    67798000008733879813263055.0 / 29532792147666737550036372.0,
    -1099436585155390846238326375.0 / 15055706496446408859196167.0,
    26171252653086373181571802.0 / 368794478890732346033505.0,
    1.0 / 30.0,
];

/// Error-estimate weights `E = B_HAT - B`, entered from the published exact differences
/// (avoids the cancellation of subtracting the rounded weights).
pub const E: [f64; STEP_STAGES] = [
    12461131651614938103148389.0 / 1445036234394733213298413835.0,
    0.0,
    0.0,
    -21633909117387045317965953125.0 / 1113197271463372303940319369579.0,
    21633909117387045317965953125.0 / 760416658004702652949661077764.0,
    -6922850917563854501749105.0 / 3281421349740748616670708.0,
    173071272939096362543727625.0 / 1672856277382934317688463.0,
    -74791376208282344108625901.0 / 737588957781464692067010.0,
    1.0 / 30.0,
];

/// Interpolant coefficients: `b_i(θ) = Σ_{j=1..6} R[i][j-1] θ^j` for stages i = 1..12.
pub const R: [[f64; 6]; DENSE_STAGES] = [
    [
        1.0,
        -940811006205413129.0 / 120948724610397495.0,
        88342864458754360181.0 / 3265615564480732365.0,
        -99667000922033025307.0 / 2177077042987154910.0,
        7995049273203130972.0 / 217707704298715491.0,
        -7303903485456272500.0 / 653123112896146473.0,
    ],
    [0.0; 6],
    [0.0; 6],
    [
        0.0,
        2214248281250000.0 / 133130993475189.0,
        -49918013252500000000.0 / 578720428636646583.0,
        1440368506953125000.0 / 8387252588936907.0,
        -28873797587500000000.0 / 192906809545548861.0,
        27678103515625000000.0 / 578720428636646583.0,
    ],
    [
        0.0,
        893038428789062500.0 / 32943296570459319.0,
        -125047567320625000000.0 / 889469007402401613.0,
        82988785418183593750.0 / 296489669134133871.0,
        -72330565909375000000.0 / 296489669134133871.0,
        69335281738281250000.0 / 889469007402401613.0,
    ],
    [
        0.0,
        40331864555500.0 / 142160006043.0,
        -5647463071672000.0 / 3838320163161.0,
        3747982556193250.0 / 1279440054387.0,
        -3266630520520000.0 / 1279440054387.0,
        3131355943750000.0 / 3838320163161.0,
    ],
    [
        0.0,
        -143250206750000.0 / 12603936879.0,
        461347522996000000.0 / 7827044801859.0,
        -13312037070125000.0 / 113435431911.0,
        266854670860000000.0 / 2609014933953.0,
        -255803940625000000.0 / 7827044801859.0,
    ],
    [
        0.0,
        3753451420391.0 / 338141155.0,
        -3679035166143248.0 / 63908678295.0,
        4883240297928691.0 / 42605785530.0,
        -425608752364336.0 / 4260578553.0,
        407983850042500.0 / 12781735659.0,
    ],
    [
        0.0,
        -69713.0 / 23220.0,
        4685161.0 / 313470.0,
        -135239.0 / 4860.0,
        228046.0 / 10449.0,
        -186250.0 / 31347.0,
    ],
    [
        0.0,
        -132664.0 / 6765.0,
        17011336.0 / 182655.0,
        -10067296.0 / 60885.0,
        1579832.0 / 12177.0,
        -1385000.0 / 36531.0,
    ],
    [
        0.0,
        -2734375000.0 / 149990751.0,
        391796875000.0 / 4049750277.0,
        -6250000000.0 / 31393413.0,
        244140625000.0 / 1349916759.0,
        -244140625000.0 / 4049750277.0,
    ],
    [
        0.0,
        -15453125.0 / 1139292.0,
        1393796875.0 / 15380442.0,
        -2092203125.0 / 10253628.0,
        488281250.0 / 2563407.0,
        -488281250.0 / 7690221.0,
    ],
];

/// Coefficients of `b_7(θ) + b_8(θ)`. Stages 7 and 8 sit at c ≈ 1 and their weights
/// (coefficients ~1e5) nearly cancel, so the interpolant is evaluated as
/// `b_7 (k_7 − k_8) + (b_7 + b_8) k_8`, which cuts the rounding noise of the dense output
/// from ~1e-11 to ~1e-13 relative (this matters for locating crossings).
pub const R78: [f64; 6] = {
    let mut r = [0.0; 6];
    let mut j = 0;
    while j < 6 {
        r[j] = R[6][j] + R[7][j];
        j += 1;
    }
    r
};

#[inline]
fn horner(r: &[f64; 6], theta: f64) -> f64 {
    let mut p = r[5];
    for j in (0..5).rev() {
        p = p * theta + r[j];
    }
    p * theta
}

#[inline]
fn horner_derivative(r: &[f64; 6], theta: f64) -> f64 {
    let mut p = 6.0 * r[5];
    for j in (0..5).rev() {
        p = p * theta + (j as f64 + 1.0) * r[j];
    }
    p
}

/// Grouped interpolant weights: like [`dense_weights`] except that entry 7 (0-based) holds
/// `b_7 + b_8` (to multiply `k_8`) and entry 6 holds `b_7` (to multiply `k_7 − k_8`).
#[inline]
pub fn grouped_weights(theta: f64, derivative: bool) -> [f64; DENSE_STAGES] {
    let mut w = [0.0; DENSE_STAGES];
    for (i, (wi, r)) in w.iter_mut().zip(R.iter()).enumerate() {
        if i == 7 {
            continue;
        }
        *wi = if derivative {
            horner_derivative(r, theta)
        } else {
            horner(r, theta)
        };
    }
    w[7] = if derivative {
        horner_derivative(&R78, theta)
    } else {
        horner(&R78, theta)
    };
    w
}

/// Interpolant weights `b_i(θ)` (12 stages) for `x(t_n + θh) = x_n + h Σ b_i(θ) k_i`.
#[inline]
pub fn dense_weights(theta: f64) -> [f64; DENSE_STAGES] {
    let mut w = [0.0; DENSE_STAGES];
    for (wi, r) in w.iter_mut().zip(R.iter()) {
        *wi = horner(r, theta);
    }
    w
}

/// Derivatives `b_i'(θ)` for `ẋ(t_n + θh) = Σ b_i'(θ) k_i`.
#[inline]
pub fn dense_weight_derivatives(theta: f64) -> [f64; DENSE_STAGES] {
    let mut w = [0.0; DENSE_STAGES];
    for (wi, r) in w.iter_mut().zip(R.iter()) {
        *wi = horner_derivative(r, theta);
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rooted tree: its order and the indices (into the tree list) of its children.
    struct Tree {
        order: usize,
        children: Vec<usize>,
    }

    /// All rooted trees up to `max_order`, sorted by order (Butcher's enumeration).
    fn trees(max_order: usize) -> Vec<Tree> {
        fn multisets(
            list: &[Tree],
            remaining: usize,
            min_idx: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if remaining == 0 {
                out.push(cur.clone());
                return;
            }
            for idx in min_idx..list.len() {
                if list[idx].order <= remaining {
                    cur.push(idx);
                    multisets(list, remaining - list[idx].order, idx, cur, out);
                    cur.pop();
                }
            }
        }
        let mut list = vec![Tree {
            order: 1,
            children: vec![],
        }];
        for n in 2..=max_order {
            let mut out = Vec::new();
            multisets(&list, n - 1, 0, &mut Vec::new(), &mut out);
            for children in out {
                list.push(Tree { order: n, children });
            }
        }
        list
    }

    /// Neumaier-compensated sum of products, so the residual measures the coefficients and
    /// not the summation order.
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        let (mut s, mut c) = (0.0f64, 0.0f64);
        for (x, y) in a.iter().zip(b) {
            let v = x * y;
            let t = s + v;
            c += if s.abs() >= v.abs() {
                (s - t) + v
            } else {
                (v - t) + s
            };
            s = t;
        }
        s + c
    }

    /// Stage vectors Φ_i(t) of every tree, for a tableau with `s` stages; returns (Φ, γ).
    fn elementary(list: &[Tree], s: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
        let mut phi: Vec<Vec<f64>> = Vec::with_capacity(list.len());
        let mut gamma = Vec::with_capacity(list.len());
        for t in list {
            let mut v = vec![1.0; s];
            let mut g = t.order as f64;
            for &ch in &t.children {
                g *= gamma[ch];
                for (i, vi) in v.iter_mut().enumerate() {
                    *vi *= dot(&A[i][..s], &phi[ch]);
                }
            }
            phi.push(v);
            gamma.push(g);
        }
        (phi, gamma)
    }

    #[test]
    fn tree_count_is_butcher() {
        // 1, 1, 2, 4, 9, 20 trees of orders 1..6: 37 in total (Butcher).
        let t = trees(6);
        assert_eq!(t.len(), 37);
        assert_eq!(t.iter().filter(|t| t.order == 6).count(), 20);
    }

    #[test]
    fn row_sums_equal_nodes() {
        // c_i = Σ_j a_ij to 1e-12 (brief). Only coefficient rounding enters (compensated
        // sum); row 12 has entries ~4e3, whose rounding errors (~1e-13 each) partly cancel.
        for i in 0..DENSE_STAGES {
            let s = dot(&A[i], &[1.0; DENSE_STAGES]);
            assert!((s - C[i]).abs() < 1e-12, "row {i}: {s} vs {}", C[i]);
        }
    }

    /// Worst residual over all trees up to `max_order`, absolute and scaled by the
    /// condition number `Σ_i |w_i Φ_i(t)|` of each condition.
    fn max_residual(weights: &[f64], max_order: usize, theta: f64) -> (f64, f64) {
        let list = trees(max_order);
        let (phi, gamma) = elementary(&list, weights.len());
        let (mut abs, mut scaled) = (0.0f64, 0.0f64);
        for (k, t) in list.iter().enumerate() {
            let lhs = dot(weights, &phi[k]);
            let rhs = theta.powi(t.order as i32) / gamma[k];
            let cond: f64 = weights
                .iter()
                .zip(&phi[k])
                .map(|(w, p)| (w * p).abs())
                .sum();
            abs = abs.max((lhs - rhs).abs());
            scaled = scaled.max((lhs - rhs).abs() / cond.max(1.0));
        }
        (abs, scaled)
    }

    // Tolerances of the order-condition tests. The published rationals satisfy every
    // condition *exactly* (verified in rational arithmetic by scripts/check_tableau_exact.py,
    // which parses this file). In f64 each coefficient carries ~1 ulp of rounding, and the
    // weights b7 ≈ -176, b8 ≈ 172 (and interpolant coefficients up to 1.2e5) amplify it: the
    // absolute residuals are ~3e-11 (weights) and ~1e-9 (interpolant). So each condition is
    // tested relative to its condition number Σ|w_i Φ_i| at 1e-12 (≈ 5000 ulp), and the
    // absolute residual at a bound 3x above the observed rounding floor. A typo in any
    // coefficient digit that matters in f64 changes a residual by ≫ 1e-9.

    #[test]
    fn order_conditions_sixth_order_weights() {
        // All 37 trees up to order 6 for B; tolerance 1e-12 (brief). Only the rounding of
        // the coefficients enters (compensated sums).
        let (abs, rel) = max_residual(&B, 6, 1.0);
        assert!(
            rel < 1e-12 && abs < 1e-10,
            "residual {abs:e} (scaled {rel:e})"
        );
        // And B is *not* 7th order (so the test can tell orders apart).
        let list = trees(7);
        let (phi, gamma) = elementary(&list, B.len());
        let worst7 = list
            .iter()
            .enumerate()
            .filter(|(_, t)| t.order == 7)
            .map(|(k, _)| (dot(&B, &phi[k]) - 1.0 / gamma[k]).abs())
            .fold(0.0, f64::max);
        assert!(worst7 > 1e-6, "order-7 residual {worst7:e}");
    }

    #[test]
    fn order_conditions_embedded_weights() {
        // All 17 trees up to order 5 for B_HAT, to 1e-12; and it fails some order-6 tree.
        let (abs, rel) = max_residual(&B_HAT, 5, 1.0);
        assert!(
            rel < 1e-12 && abs < 1e-10,
            "residual {abs:e} (scaled {rel:e})"
        );
        let (r6, _) = max_residual(&B_HAT, 6, 1.0);
        assert!(r6 > 1e-6, "embedded weights unexpectedly 6th order: {r6:e}");
    }

    #[test]
    fn error_weights_are_difference() {
        // E was entered independently of B and B_HAT; they must agree to rounding
        // (|E_i| ≤ 1.1e2, so 1e-12 absolute is ~40 ulp of the largest entry).
        for i in 0..STEP_STAGES {
            assert!((E[i] - (B_HAT[i] - B[i])).abs() < 1e-12, "stage {}", i + 1);
        }
    }

    #[test]
    fn interpolant_order_conditions() {
        // A 6th-order continuous extension satisfies Σ b_i(θ) Φ_i(t) = θ^|t| / γ(t) for all
        // trees with |t| ≤ 6 and every θ (scaled tolerance as explained above; the weights
        // b_i(θ) are themselves evaluated with cancellation among terms up to 1.2e5).
        for &theta in &[0.1, 0.25, 0.5, 0.8, 1.0] {
            let w = dense_weights(theta);
            let (abs, rel) = max_residual(&w, 6, theta);
            assert!(
                rel < 1e-12 && abs < 3e-9,
                "θ = {theta}: residual {abs:e} (scaled {rel:e})"
            );
        }
        // At θ = 1 the interpolant reproduces the step weights.
        let w = dense_weights(1.0);
        for i in 0..STEP_STAGES {
            assert!((w[i] - B[i]).abs() < 1e-10, "stage {}", i + 1);
        }
        for wi in &w[STEP_STAGES..] {
            assert!(wi.abs() < 1e-10);
        }
    }

    #[test]
    fn interpolant_derivative_matches_finite_difference() {
        // Central difference with δ = 1e-5: truncation ~δ²·|b'''| ≈ 1e-10·1e6, rounding
        // ~1e-16·1e5/δ = 1e-6; tolerance 1e-3 relative to the weight scale (1e5).
        let d = 1e-5;
        for &theta in &[0.2, 0.5, 0.9] {
            let wd = dense_weight_derivatives(theta);
            let wp = dense_weights(theta + d);
            let wm = dense_weights(theta - d);
            for i in 0..DENSE_STAGES {
                let fd = (wp[i] - wm[i]) / (2.0 * d);
                assert!((fd - wd[i]).abs() < 1e-3 * (1.0 + wd[i].abs()), "stage {i}");
            }
        }
    }
}

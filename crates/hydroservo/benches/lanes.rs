//! What running samples side by side in 4 x f64 lanes (AVX2, chosen at
//! run time) would buy, measured on the part of the right-hand side that
//! dominates it: one axis's valve flows (two signed square roots with the
//! laminar corner, Eq. 1 with erratum 1) and its chambers' pressure rates
//! (Eqs. 3-4: the volumes, one division for both, the leakage), stepped by
//! explicit Euler,
//!
//! ```text
//! p_A += h beta / V_A (Q_A(u, p_A) - A_A v - C_l (p_A - p_B)),   p_B likewise.
//! ```
//!
//! `C` independent chains, one per sample, are stepped in one loop: scalar
//! by the library's own `Valve::flows` and `CylinderParams::pressure_rates`,
//! and four to a 256-bit register by the same operations in the same order
//! (both branches' pressure drops chosen per lane, the laminar corner by a
//! blend). Square roots, divisions, products and sums are correctly
//! rounded in either form, so the lanes give the library's numbers to the
//! bit, which is checked before anything is timed.
//!
//! The scalar chains run as the library is compiled for the simulator
//! (`Valve::flows` and `CylinderParams::pressure_rates` out of line), so
//! the ratio per chain-step is what lanes would buy on this part of a
//! sweep; `docs/performance.md` ("A second host") has the numbers.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hydroservo::plant::Plant;
use hydroservo::plant::cylinder::{CavitationModel, CylinderParams};
use hydroservo::plant::supply::Supply;
use hydroservo::plant::valve::Valve;
use hydroservo::reference;

/// Euler step \[s\]: well inside the chambers' stability with the valve open.
const H: f64 = 1e-6;

/// One axis's parts and where its chains start.
struct Axis {
    valve: Valve,
    cylinder: CylinderParams,
    supply: Supply,
}

/// Chain `k`'s command, piston position and velocity, and its start.
/// Every chain extends at the velocity that the valve's flow holds at
/// mid pressure, `v = K_v u sqrt(p_S - p_m) / A_A`, and starts near it:
/// the chambers settle at `p_m`, far from the laminar corner, so the
/// scalar code's branches go the same way every time (as they do over
/// most of a sample run alone) and a long measurement stays where the
/// lanes were checked (the lanes take either side by a blend).
fn chain(k: usize, a: &Axis) -> (f64, f64, f64, f64, f64) {
    let f = k as f64;
    let u = 0.05 + 0.5 * (f * 0.37).fract();
    let x_p = a.cylinder.stroke * (0.2 + 0.6 * (f * 0.61).fract());
    let mid = 0.5 * (a.supply.supply_pressure + a.supply.tank_pressure);
    let v = a.valve.k_v() * u * (a.supply.supply_pressure - mid).sqrt() / a.cylinder.area_a;
    (u, x_p, v, mid * (1.0 + 0.01 * f), mid * (1.0 - 0.01 * f))
}

/// One Euler step of every chain, by the library.
#[inline(always)]
fn scalar_step<const C: usize>(
    a: &Axis,
    u: &[f64; C],
    x: &[f64; C],
    v: &[f64; C],
    pa: &mut [f64; C],
    pb: &mut [f64; C],
) {
    for k in 0..C {
        let (q_a, q_b) = a.valve.flows(u[k], pa[k], pb[k], &a.supply);
        let (dpa, dpb) = a.cylinder.pressure_rates(x[k], v[k], pa[k], pb[k], q_a, q_b);
        pa[k] += H * dpa;
        pb[k] += H * dpb;
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    //! The same step, four chains to a register.
    use std::arch::x86_64::*;

    use super::{Axis, H};
    use hydroservo_control::cylinder::MIN_VOLUME_FRACTION;

    /// `s(dp)`: `dp / sqrt(dp_tr)` inside the laminar corner, else
    /// `sqrt(|dp|)` with the sign of `dp`.
    #[target_feature(enable = "avx2")]
    fn signed_sqrt(dp: __m256d, dp_tr: __m256d, sqrt_dp_tr: __m256d, sign: __m256d) -> __m256d {
        let a = _mm256_andnot_pd(sign, dp);
        let laminar = _mm256_div_pd(dp, sqrt_dp_tr);
        let turbulent = _mm256_or_pd(_mm256_sqrt_pd(a), _mm256_and_pd(dp, sign));
        _mm256_blendv_pd(turbulent, laminar, _mm256_cmp_pd::<_CMP_LT_OQ>(a, dp_tr))
    }

    /// One Euler step of the chains in `pa`, `pb` (four to an element);
    /// `false` if a chamber fell below the cavitation floor, where the
    /// library takes its other branch (not restated here).
    #[target_feature(enable = "avx2")]
    pub fn step<const V: usize>(
        a: &Axis,
        u: &[__m256d; V],
        x: &[__m256d; V],
        v: &[__m256d; V],
        pa: &mut [__m256d; V],
        pb: &mut [__m256d; V],
    ) -> bool {
        let c = &a.cylinder;
        let k = |x: f64| _mm256_set1_pd(x);
        let (sign, zero) = (k(-0.0), k(0.0));
        // The valve's own constants, as its scalar flows use them.
        let model = a.valve.controller_model();
        let (dp_tr, sq) = (k(model.transition_pressure), k(model.sqrt_transition_pressure));
        let (ps, pt, kv) = (k(a.supply.supply_pressure), k(a.supply.tank_pressure), k(a.valve.k_v()));
        let (area_a, area_b, leak, beta, floor) =
            (k(c.area_a), k(c.area_b), k(c.leakage), k(c.bulk_modulus), k(c.cavitation.floor));
        let (min_a, min_b) = (k(MIN_VOLUME_FRACTION * c.dead_volume_a), k(MIN_VOLUME_FRACTION * c.dead_volume_b));
        let mut above = true;
        for j in 0..V {
            let (p_a, p_b) = (pa[j], pb[j]);
            // Valve::flows, zero lap: u clamped, the branch of sign(u).
            let uc = _mm256_max_pd(_mm256_min_pd(u[j], k(1.0)), k(-1.0));
            let extending = _mm256_cmp_pd::<_CMP_GE_OQ>(uc, zero);
            let d1 = _mm256_blendv_pd(_mm256_sub_pd(p_a, pt), _mm256_sub_pd(ps, p_a), extending);
            let d2 = _mm256_blendv_pd(_mm256_sub_pd(ps, p_b), _mm256_sub_pd(p_b, pt), extending);
            let q_a = _mm256_mul_pd(uc, _mm256_mul_pd(kv, signed_sqrt(d1, dp_tr, sq, sign)));
            let q_b = _mm256_mul_pd(uc, _mm256_mul_pd(kv, signed_sqrt(d2, dp_tr, sq, sign)));
            // CylinderParams::pressure_rates above the floor.
            let v_a = _mm256_max_pd(_mm256_add_pd(k(c.dead_volume_a), _mm256_mul_pd(area_a, x[j])), min_a);
            let v_b = _mm256_max_pd(
                _mm256_add_pd(k(c.dead_volume_b), _mm256_mul_pd(area_b, _mm256_sub_pd(k(c.stroke), x[j]))),
                min_b,
            );
            let beta_over = _mm256_div_pd(beta, _mm256_mul_pd(v_a, v_b));
            let (seen_a, seen_b) = (_mm256_max_pd(p_a, floor), _mm256_max_pd(p_b, floor));
            let l = _mm256_mul_pd(leak, _mm256_sub_pd(seen_a, seen_b));
            let net_a = _mm256_sub_pd(_mm256_sub_pd(q_a, _mm256_mul_pd(area_a, v[j])), l);
            let net_b = _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(area_b, v[j]), q_b), l);
            let below = _mm256_or_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(p_a, floor), _mm256_cmp_pd::<_CMP_LT_OQ>(p_b, floor));
            above &= _mm256_movemask_pd(below) == 0;
            let dpa = _mm256_mul_pd(_mm256_mul_pd(beta_over, v_b), net_a);
            let dpb = _mm256_mul_pd(_mm256_mul_pd(beta_over, v_a), net_b);
            pa[j] = _mm256_add_pd(p_a, _mm256_mul_pd(k(H), dpa));
            pb[j] = _mm256_add_pd(p_b, _mm256_mul_pd(k(H), dpb));
        }
        above
    }

    /// Four values to a register.
    #[target_feature(enable = "avx2")]
    pub fn pack<const V: usize, const C: usize>(s: &[f64; C]) -> [__m256d; V] {
        std::array::from_fn(|j| _mm256_setr_pd(s[4 * j], s[4 * j + 1], s[4 * j + 2], s[4 * j + 3]))
    }

    /// The registers' values in order.
    pub fn unpack<const V: usize, const C: usize>(r: &[__m256d; V]) -> [f64; C] {
        let mut out = [0.0; C];
        for (j, reg) in r.iter().enumerate() {
            // SAFETY: `out[4 j .. 4 j + 4]` is in bounds (C = 4 V) and
            // `storeu` needs no alignment.
            unsafe { _mm256_storeu_pd(out[4 * j..].as_mut_ptr(), *reg) };
        }
        out
    }
}

fn axis() -> Axis {
    let robot = reference::robot();
    let a = robot.axes[0];
    assert_eq!(a.valve.params.lap, 0.0, "the lanes restate the zero-lap valve");
    assert!(a.cylinder.cavitation.model == CavitationModel::Deficit && a.cylinder.cavitation.air_fraction == 0.0);
    Axis { valve: a.valve, cylinder: a.cylinder, supply: robot.nominal_supply() }
}

#[cfg(target_arch = "x86_64")]
fn chains<const C: usize, const V: usize>(c: &mut Criterion, a: &Axis) {
    let starts: [(f64, f64, f64, f64, f64); C] = std::array::from_fn(|k| chain(k, a));
    let (u, x, v) = (starts.map(|s| s.0), starts.map(|s| s.1), starts.map(|s| s.2));
    let (pa0, pb0) = (starts.map(|s| s.3), starts.map(|s| s.4));
    let mut g = c.benchmark_group(format!("valve and chambers, {C} chains"));
    g.throughput(Throughput::Elements(C as u64));
    let (mut pa, mut pb) = (pa0, pb0);
    g.bench_function("scalar (the library)", |b| b.iter(|| scalar_step(a, black_box(&u), &x, &v, &mut pa, &mut pb)));
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("no AVX2 on this machine: 4 x f64 lanes not measured");
        return;
    }
    // SAFETY (every `unsafe` below): AVX2 is present, checked above.
    let (u4, x4, v4) = unsafe { (avx2::pack::<V, C>(&u), avx2::pack::<V, C>(&x), avx2::pack::<V, C>(&v)) };
    // The lanes against the library, bit for bit, over 10,000 steps.
    let (mut sa, mut sb) = (pa0, pb0);
    let (mut la, mut lb) = unsafe { (avx2::pack::<V, C>(&pa0), avx2::pack::<V, C>(&pb0)) };
    for _ in 0..10_000 {
        scalar_step(a, &u, &x, &v, &mut sa, &mut sb);
        assert!(unsafe { avx2::step(a, &u4, &x4, &v4, &mut la, &mut lb) }, "a chamber went below the floor");
    }
    let (ua, ub) = (avx2::unpack::<V, C>(&la), avx2::unpack::<V, C>(&lb));
    for k in 0..C {
        assert_eq!((ua[k].to_bits(), ub[k].to_bits()), (sa[k].to_bits(), sb[k].to_bits()), "chain {k}");
    }
    g.bench_function("4 x f64 lanes (AVX2)", |b| {
        b.iter(|| unsafe { avx2::step(a, black_box(&u4), &x4, &v4, &mut la, &mut lb) })
    });
    g.finish();
}

fn lanes(c: &mut Criterion) {
    let a = axis();
    #[cfg(target_arch = "x86_64")]
    {
        chains::<4, 1>(c, &a);
        chains::<8, 2>(c, &a);
        chains::<16, 4>(c, &a);
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (c, a);
        eprintln!("4 x f64 lanes are measured on x86_64 only");
    }
}

criterion_group!(benches, lanes);
criterion_main!(benches);

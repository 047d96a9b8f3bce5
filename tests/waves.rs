//! Dispersion roots, brackets, limits and inner products (src/waves.rs).
use std::f64::consts::PI;
use tlp_surge::waves::*;

const G: f64 = 9.81;

#[test]
fn propagating_root_residual_across_kh() {
    // kh from 0.01 (shallow) to well past 300 (deep).
    for &h in &[0.5, 5.0, 20.0, 200.0, 5000.0] {
        for i in 0..60 {
            let omega = 0.01 * 1.2f64.powi(i);
            let k = propagating_wavenumber(omega, h, G);
            let kh = k * h;
            if !(1e-3..=2000.0).contains(&kh) {
                continue;
            }
            let res = (G * k * kh.tanh() - omega * omega).abs() / (omega * omega);
            assert!(res < 4e-15, "h={h} ω={omega} kh={kh} residual {res}");
            assert!(k.is_finite() && k > 0.0);
        }
    }
}

#[test]
fn shallow_and_deep_limits() {
    // kh = 0.01: k ≈ σ/√(gh) to O(kh²).
    let h = 1.0;
    let omega = 0.01 * (G / h).sqrt() * (1.0f64 - 0.0).sqrt();
    let k = propagating_wavenumber(omega, h, G);
    let shallow = omega / (G * h).sqrt();
    assert!((k - shallow).abs() / shallow < 1e-4, "shallow k {k} vs {shallow}");
    // kh ≈ 300: k = σ²/g to round-off (tanh = 1).
    let omega = (300.0 * G / 10.0f64).sqrt();
    let k = propagating_wavenumber(omega, 10.0, G);
    assert!((k - omega * omega / G).abs() / k < 1e-15, "deep k");
    assert!(k * 10.0 > 299.0);
    // Group velocity limits: √(gh) and g/(2σ).
    let (h, omega) = (1.0, 0.003);
    let k = propagating_wavenumber(omega, h, G);
    assert!((group_velocity(omega, k, h) - (G * h).sqrt()).abs() / (G * h).sqrt() < 1e-5);
    let (h, omega) = (1000.0, 3.0);
    let k = propagating_wavenumber(omega, h, G);
    assert!((group_velocity(omega, k, h) - G / (2.0 * omega)).abs() / (G / (2.0 * omega)) < 1e-12);
}

#[test]
fn evanescent_roots_in_brackets_with_residual() {
    for &(h, omega) in &[(20.0, 0.3), (20.0, 3.0), (5.0, 10.0), (20.0, 0.01), (100.0, 20.0)] {
        let ks = evanescent_wavenumbers(omega, h, G, 80);
        assert_eq!(ks.len(), 80);
        for (i, &kn) in ks.iter().enumerate() {
            let n = (i + 2) as f64;
            let x = kn * h;
            assert!(x > (n - 1.5) * PI && x < (n - 1.0) * PI, "n={n} x={x} out of bracket");
            // Well-conditioned form x + atan(νh/x) = (n-1)π to round-off...
            let nuh = omega * omega * h / G;
            let res = (x + (nuh / x).atan() - (n - 1.0) * PI).abs() / ((n - 1.0) * PI);
            assert!(res < 4e-16, "h={h} ω={omega} n={n} residual {res}");
            // ...and σ² = -g K tan(K h) up to the conditioning of tan near its pole.
            let res = (omega * omega + G * kn * x.tan()).abs() / (G * kn * (1.0 + x.tan().abs()));
            assert!(res < 1e-12, "h={h} ω={omega} n={n} tan residual {res}");
        }
    }
}

/// Composite Simpson quadrature of f on [a, b].
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn inner_products_match_quadrature_including_near_equal_wavenumbers() {
    // Depths and drafts chosen so some K_n lands close to a λ_m.
    for &(h, d, omega) in &[(20.0, 2.0, 1.2), (10.0, 5.0, 0.7), (20.0, 10.0, 2.0)] {
        let n = 12;
        let m = VerticalModes::new(omega, h, d, G, n, n);
        let l = h - d;
        let k = m.k;
        let z1 = |z: f64| cosh_over_cosh(k, z + h, h);
        for nn in 0..n {
            let zn = |z: f64| if nn == 0 { z1(z) } else { (m.kx[nn] * (z + h)).cos() };
            let norm = simpson(|z| zn(z) * zn(z), -h, 0.0, 4000);
            assert!((norm - m.norm[nn]).abs() < 1e-9 * h, "N_{nn}");
            let wall = simpson(zn, -d, 0.0, 4000);
            assert!((wall - m.wall[nn]).abs() < 1e-9 * h, "W_{nn}");
            for mm in 0..n {
                let lam = gap_wavenumber(mm, l);
                let gq = simpson(|z| zn(z) * (lam * (z + h)).cos(), -h, -d, 4000);
                assert!((gq - m.g(nn, mm)).abs() < 1e-9 * h, "G_{nn},{mm}: {gq} vs {}", m.g(nn, mm));
            }
        }
    }
    // Exactly equal: choose ω so that K_2 = λ_2 (K h = π h/ℓ must lie in (π/2, π)).
    let (h, d) = (20.0, 6.0); // ℓ = 14, λ_2 h = 20π/14 ≈ 1.43π — not in bracket; use n = 3
    let l = h - d;
    let lam = gap_wavenumber(2, l); // 2π/14
    let x = lam * h; // ≈ 2.857π, in (2.5π, 3π) → K_4
    assert!(x > 2.5 * PI && x < 3.0 * PI);
    let omega = (-G * lam * x.tan()).sqrt();
    let m = VerticalModes::new(omega, h, d, G, 5, 5);
    assert!((m.kx[3] - lam).abs() < 1e-12, "K_4 = λ_3 setup");
    assert!((m.g(3, 2) - l / 2.0).abs() < 1e-9, "equal-wavenumber limit ℓ/2, got {}", m.g(3, 2));
}

#[test]
fn no_overflow_in_deep_water_modes() {
    let m = VerticalModes::new(12.0, 50.0, 2.0, G, 20, 20);
    assert!(m.k * 50.0 > 700.0, "kh {}", m.k * 50.0);
    for v in m.norm.iter().chain(&m.wall).chain(&m.gap_inner) {
        assert!(v.is_finite());
    }
}

/// c = νh values from 1e-6 (long waves, deep cut) to 1e4 (short waves in
/// deep water), where c ≫ mπ and c ≪ mπ both occur.
const CS: [f64; 9] = [1e-6, 1e-3, 0.05, 0.7, 3.0, 25.0, 300.0, 2500.0, 1e4];

/// The root offsets ε_m = mπ - x_m satisfy the dispersion relation
/// σ² = -gK tan Kh in its ε forms, ε = atan(c/(mπ - ε)) and
/// c = (mπ - ε) tan ε, to round-off, lie in (0, π/2), and fall
/// with m like c/(mπ) once mπ ≫ c (first correction (c - c²/3)/(mπ)²).
#[test]
fn root_offsets_satisfy_the_dispersion_relation() {
    for &c in &CS {
        let mut eps = vec![0.0; 5000];
        evanescent_root_offsets(c, 1, &mut eps);
        for (i, &e) in eps.iter().enumerate() {
            let big = (i + 1) as f64 * PI;
            assert!(e > 0.0 && e < 0.5 * PI, "c={c} m={} ε={e} out of (0, π/2)", i + 1);
            let x = big - e;
            // Well-conditioned form ε = atan(c/x) to round-off relative to ε...
            let res = ((c / x).atan() - e).abs() / e;
            assert!(res < 1e-15, "c={c} m={} ε={e} atan residual {res}", i + 1);
            // ...and c = x tan ε relative to its condition number 1 + c/x
            // (tan ε → ∞ as ε → π/2 when c ≫ mπ).
            let res = (x * e.tan() - c).abs() / (c * (1.0 + c / x));
            assert!(res < 2e-15, "c={c} m={} ε={e} tan residual {res}", i + 1);
            if big > 1e3 * c {
                // ε = (c/M)(1 + (c - c²/3)/M² + …), M = mπ.
                assert!((e * big / c - 1.0).abs() <= 1.01 * c / (big * big) + 1e-14, "c={c} m={} ε={e}: not ~ c/(mπ)", i + 1);
            }
        }
        // Starting at m0 gives the same offsets as the tail of a run from 1.
        let mut tail = vec![0.0; 10];
        evanescent_root_offsets(c, 4001, &mut tail);
        assert_eq!(&tail[..], &eps[4000..4010]);
    }
}

/// The x-form bracketed Newton on x + atan(c/x) = mπ in ((m-1/2)π, mπ): an
/// independent root finder for `evanescent_wavenumbers` (the library's ε form is 1.7–3×
/// faster, measured over 1600 roots at c = 0.05 to 300): kept here as an independent path.
fn x_form_root(c: f64, m: usize) -> f64 {
    let n1 = m as f64 * PI;
    let f = |x: f64| x + (c / x).atan() - n1;
    let df = |x: f64| 1.0 - c / (x * x + c * c);
    let (mut a, mut b, mut x) = (n1 - 0.5 * PI, n1, n1 - (c / n1).atan());
    for _ in 0..100 {
        let fx = f(x);
        if fx > 0.0 {
            b = x;
        } else if fx < 0.0 {
            a = x;
        } else {
            break;
        }
        let mut xn = x - fx / df(x);
        if !(xn > a && xn < b) {
            xn = 0.5 * (a + b);
        }
        if (xn - x).abs() <= 2e-16 * x {
            return xn;
        }
        x = xn;
    }
    x
}

/// The ε-form root finder (behind `evanescent_wavenumbers` and the Galerkin
/// solver) and the x-form bracketed Newton are independent code paths for
/// the same roots: they agree to 1e-13 relative in K over c from 1e-6 to 1e4
/// and m to 5000.
#[test]
fn root_offsets_agree_with_the_x_form_newton() {
    let h = 20.0;
    for &c in &CS {
        let omega = (c * G / h).sqrt();
        let ks = evanescent_wavenumbers(omega, h, G, 5000);
        let mut worst = 0.0f64;
        for (i, &k) in ks.iter().enumerate() {
            let k2 = x_form_root(c, i + 1) / h;
            worst = worst.max((k - k2).abs() / k2);
        }
        assert!(worst < 1e-13, "c={c}: K differ by {worst:e} relative");
    }
}

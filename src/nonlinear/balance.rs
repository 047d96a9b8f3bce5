//! The harmonic balance at one period: Newton–GMRES on the extra drag
//! loads P_n at the tether nodes (docs/model.md §16).
//!
//! Unknowns: P_{n,j}(s_q), the drag harmonics beyond the reference drag
//! b_j V_n of the linear operator ([`super::string`]), for n = 1, 3, …, K,
//! both tethers, every node. Residual: `R_n = P_n − (κ (|V|V)_n − b_j V_n)`
//! with κ = ½ρw D Cd and V_n = v_free + T_n P_n; P = 0 is the Lorentz
//! solution, the start. The Jacobian is real-linear (V enters through |V|):
//! `δ(κ|V|V)_n = κ Σ_m (c_{n−m} δV_m + c_{n+m} conj δV_m)` with c_k the
//! coefficients of 2|V| ([`super::harmonics`]); GMRES works on ℂ^N as ℝ^{2N}
//! (inner product Re x^H y) with its matrix-free action. Inexact Newton
//! (GMRES to a tenth of the relative residual r, within 1e-3; from a close
//! start, r ≤ [`CLOSE_START`], to 0.01·[`TOLERANCE`]/r, so that the step
//! converges at once; at most [`KRYLOV_MAX`] vectors) with a
//! backtracking line search; converged when ‖R‖ ≤ [`TOLERANCE`]·‖κ(|V|V)‖
//! (2-norms over all nodes and harmonics).
//!
//! Failure modes: no convergence in [`NEWTON_MAX`] steps or a line search
//! that finds no decrease: reported (`converged: false` with the residual
//! of the best iterate), never NaN.

use super::harmonics::{drag_coefficients_with, ClosedFormScratch, SampleTable};
use super::string::HarmonicOperator;
use num_complex::Complex64 as C64;

/// Relative residual at which the balance counts as converged.
pub const TOLERANCE: f64 = 1e-10;
/// Most Newton steps.
pub const NEWTON_MAX: usize = 40;
/// A relative residual from which one Newton step is solved to converge:
/// the step's own (quadratic) error was measured at about 1e-5 r² in the
/// base case (r = 2e-2 → 5e-9), so from here it is 1e-11 and below.
pub const CLOSE_START: f64 = 1e-3;
/// Most Krylov vectors per Newton step.
pub const KRYLOV_MAX: usize = 80;

/// The converged (or best) state of one period's balance.
#[derive(Clone, Debug)]
pub struct Balance {
    /// P per harmonic, tether 1 nodes then tether 2 (N/m).
    pub loads: Vec<Vec<C64>>,
    /// V per harmonic at the nodes (m/s).
    pub velocity: Vec<Vec<C64>>,
    /// S_n per harmonic (m).
    pub surge: Vec<C64>,
    /// Newton steps taken.
    pub iterations: usize,
    /// ‖R‖/‖κ(|V|V)‖.
    pub residual: f64,
    /// Whether the residual met [`TOLERANCE`].
    pub converged: bool,
    /// Krylov vectors used in all.
    pub krylov: usize,
}

/// The residual and what its Jacobian needs, at one iterate; vectors flat,
/// harmonic-major (`[h * size + q]`).
struct State {
    velocity: Vec<C64>,
    residual: Vec<C64>,
    /// Per node q, κ c_k of 2|V| for k = −2(H − 1), …, 0, …, 2(2H − 1) (even k,
    /// c_{−k} = conj c_k) at `[q * (3H − 1) + (k/2 + H − 1)]`, H harmonics.
    slopes: Vec<C64>,
    norm: f64,
    force_norm: f64,
}

fn norm(x: &[C64]) -> f64 {
    dot(x, x).sqrt()
}

/// Re x^H y.
fn dot(x: &[C64], y: &[C64]) -> f64 {
    let zero = C64::new(0.0, 0.0);
    let mut acc = [zero; 4];
    let (cx, cy) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = cx.remainder().iter().zip(cy.remainder()).map(|(a, b)| a.re * b.re + a.im * b.im).sum();
    for (a, b) in cx.zip(cy) {
        for k in 0..4 {
            acc[k].re += a[k].re * b[k].re;
            acc[k].im += a[k].im * b[k].im;
        }
    }
    acc.iter().map(|c| c.re + c.im).sum::<f64>() + tail
}

fn axpy(alpha: f64, x: &[C64], y: &mut [C64]) {
    for (a, b) in x.iter().zip(y.iter_mut()) {
        *b += a * alpha;
    }
}

/// The problem of one period: the harmonics' operators and the drag constant.
pub struct BalanceProblem<'a> {
    /// One operator per odd harmonic, n = 1, 3, ….
    pub harmonics: &'a [HarmonicOperator],
    /// κ = ½ ρw D Cd (kg/m²: N/m per (m/s)²).
    pub kappa: f64,
}

impl BalanceProblem<'_> {
    fn size(&self) -> usize {
        self.harmonics[0].velocity_free.len()
    }

    /// δV = ∂V/∂P · δP, every harmonic (flat).
    fn transfer_all(&self, p: &[C64], out: &mut [C64]) {
        let size = self.size();
        for (h, op) in self.harmonics.iter().enumerate() {
            op.transfer(&p[h * size..(h + 1) * size], &mut out[h * size..(h + 1) * size]);
        }
    }

    fn state(&self, table: &SampleTable, p: &[C64]) -> State {
        let (hn, size) = (self.harmonics.len(), self.size());
        let mut velocity = vec![C64::new(0.0, 0.0); hn * size];
        self.transfer_all(p, &mut velocity);
        for (h, op) in self.harmonics.iter().enumerate() {
            for (v, f) in velocity[h * size..(h + 1) * size].iter_mut().zip(&op.velocity_free) {
                *v += f;
            }
        }
        let mut residual = vec![C64::new(0.0, 0.0); hn * size];
        let width = 3 * hn - 1;
        let mut slopes = Vec::with_capacity(size * width);
        let (mut v, mut force, mut force_sq) = (vec![C64::new(0.0, 0.0); hn], vec![C64::new(0.0, 0.0); hn], 0.0);
        let mut slope = vec![C64::new(0.0, 0.0); 2 * hn];
        let half = size / 2;
        let mut scratch = ClosedFormScratch::default();
        for q in 0..size {
            for h in 0..hn {
                v[h] = velocity[h * size + q];
            }
            drag_coefficients_with(table, &mut scratch, &v, &mut force, &mut slope);
            let tether = q / half;
            for h in 0..hn {
                let f = force[h] * self.kappa;
                force_sq += f.norm_sqr();
                let b = self.harmonics[h].tethers[tether].reference_drag;
                residual[h * size + q] = p[h * size + q] - (f - v[h] * b);
            }
            slopes.extend(slope[1..hn].iter().rev().map(|c| c.conj() * self.kappa));
            slopes.extend(slope.iter().map(|c| c * self.kappa));
        }
        let norm = norm(&residual);
        State { velocity, residual, slopes, norm, force_norm: force_sq.sqrt() }
    }

    /// J δP at the state `s`: `δP_n − (κ Σ_m (c_{n−m} δV_m + c_{n+m} conj δV_m) − b_n δV_n)`
    /// at every node, δV = ∂V/∂P δP.
    fn jacobian(&self, s: &State, dp: &[C64], out: &mut [C64], dv: &mut [C64]) {
        let (hn, size) = (self.harmonics.len(), self.size());
        self.transfer_all(dp, dv);
        let width = 3 * hn - 1;
        let half = size / 2;
        let mut x = vec![C64::new(0.0, 0.0); hn];
        out.copy_from_slice(dp);
        for q in 0..size {
            for (h, xh) in x.iter_mut().enumerate() {
                *xh = dv[h * size + q];
            }
            // c at index (k/2 + H − 1): c_{n−m} at h − m_h + H − 1, c_{n+m} at h + m_h + H.
            let c = &s.slopes[q * width..(q + 1) * width];
            for h in 0..hn {
                let mut df = C64::new(0.0, 0.0);
                for (mh, xm) in x.iter().enumerate() {
                    df += c[h + hn - 1 - mh] * xm + c[h + mh + hn] * xm.conj();
                }
                let b = self.harmonics[h].tethers[q / half].reference_drag;
                out[h * size + q] -= df - x[h] * b;
            }
        }
    }

    /// GMRES on J x = −R (real-linear, no preconditioner); returns x and the vectors used.
    fn newton_step(&self, s: &State, tol: f64) -> (Vec<C64>, usize) {
        let beta = s.norm;
        let total = s.residual.len();
        let mut basis: Vec<Vec<C64>> = vec![s.residual.iter().map(|v| -v / beta).collect()];
        let mut hess: Vec<Vec<f64>> = Vec::new();
        let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut g = vec![beta];
        let mut used = 0;
        let mut dv = vec![C64::new(0.0, 0.0); total];
        for k in 0..KRYLOV_MAX {
            let mut w = vec![C64::new(0.0, 0.0); total];
            self.jacobian(s, &basis[k], &mut w, &mut dv);
            // Modified Gram–Schmidt, repeated once where it cancelled (the
            // norm fell below 1/√2 of its value before: Daniel, Gragg,
            // Kaufman and Stewart's criterion).
            let mut col = vec![0.0; k + 2];
            let mut before = norm(&w);
            let mut wn = before;
            for _ in 0..2 {
                for (i, b) in basis.iter().enumerate() {
                    let hij = dot(b, &w);
                    col[i] += hij;
                    axpy(-hij, b, &mut w);
                }
                wn = norm(&w);
                if wn > std::f64::consts::FRAC_1_SQRT_2 * before {
                    break;
                }
                before = wn;
            }
            col[k + 1] = wn;
            for i in 0..k {
                let (a, b) = (col[i], col[i + 1]);
                col[i] = cs[i] * a + sn[i] * b;
                col[i + 1] = -sn[i] * a + cs[i] * b;
            }
            let r = col[k].hypot(col[k + 1]);
            let (c, sgn) = if r == 0.0 { (1.0, 0.0) } else { (col[k] / r, col[k + 1] / r) };
            cs.push(c);
            sn.push(sgn);
            col[k] = r;
            col[k + 1] = 0.0;
            g.push(-sgn * g[k]);
            g[k] *= c;
            hess.push(col);
            used = k + 1;
            if g[k + 1].abs() <= tol * beta || wn == 0.0 {
                break;
            }
            w.iter_mut().for_each(|v| *v /= wn);
            basis.push(w);
        }
        // Back substitution of the upper-triangular Hessenberg.
        let mut y = vec![0.0; used];
        for i in (0..used).rev() {
            let mut acc = g[i];
            for (j, yj) in y.iter().enumerate().skip(i + 1) {
                acc -= hess[j][i] * yj;
            }
            y[i] = if hess[i][i] != 0.0 { acc / hess[i][i] } else { 0.0 };
        }
        let mut x = vec![C64::new(0.0, 0.0); total];
        for (yi, b) in y.iter().zip(&basis) {
            axpy(*yi, b, &mut x);
        }
        (x, used)
    }

    /// Solves from `start` (None: P = 0, the Lorentz solution).
    pub fn solve(&self, start: Option<Vec<Vec<C64>>>) -> Balance {
        self.solve_past(start, 0)
    }

    /// [`BalanceProblem::solve`] with `extra` Newton steps past the
    /// tolerance (each kept only where it lowers the residual).
    pub fn solve_past(&self, start: Option<Vec<Vec<C64>>>, extra: usize) -> Balance {
        let (hn, size) = (self.harmonics.len(), self.size());
        let mut p: Vec<C64> = match start.filter(|s| s.len() == hn && s.iter().all(|r| r.len() == size)) {
            Some(s) => s.concat(),
            None => vec![C64::new(0.0, 0.0); hn * size],
        };
        let table = SampleTable::new(hn);
        let mut s = self.state(&table, &p);
        let rel = |s: &State| if s.force_norm > 0.0 { s.norm / s.force_norm } else if s.norm == 0.0 { 0.0 } else { f64::INFINITY };
        let (mut iterations, mut krylov, mut extra) = (0, 0, extra);
        while (rel(&s) > TOLERANCE || extra > 0) && iterations < NEWTON_MAX && s.norm > 0.0 {
            if rel(&s) <= TOLERANCE {
                extra -= 1;
            }
            iterations += 1;
            // GMRES to a tenth of the relative residual (the step's own
            // quadratic error is of its square), within 1e-3; from a close
            // start (r ≤ [`CLOSE_START`]) to a hundredth of the tolerance,
            // so that the step converges at once, well inside it.
            let r = rel(&s);
            let forcing = if r <= CLOSE_START { 0.01 * TOLERANCE / r } else { 0.1 * r };
            let (dx, used) = self.newton_step(&s, forcing.clamp(1e-12, 1e-3));
            krylov += used;
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..12 {
                let mut trial = p.clone();
                axpy(alpha, &dx, &mut trial);
                let ts = self.state(&table, &trial);
                if ts.norm.is_finite() && ts.norm <= (1.0 - 1e-4 * alpha) * s.norm {
                    accepted = Some((trial, ts));
                    break;
                }
                alpha *= 0.5;
            }
            match accepted {
                Some((trial, ts)) => {
                    p = trial;
                    s = ts;
                }
                None => break,
            }
        }
        let residual = rel(&s);
        let split = |x: &[C64]| -> Vec<Vec<C64>> { x.chunks(size).map(<[C64]>::to_vec).collect() };
        let surge = self.harmonics.iter().zip(p.chunks(size)).map(|(op, ph)| op.surge(ph)).collect();
        Balance { loads: split(&p), velocity: split(&s.velocity), surge, iterations, residual, converged: residual <= TOLERANCE, krylov }
    }
}

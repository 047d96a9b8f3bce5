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
//! (GMRES to 1e-3 of the residual, or to a tenth of the tolerance over the
//! relative residual where that is smaller, so that a step from a close
//! start converges at once; at most [`KRYLOV_MAX`] vectors) with a
//! backtracking line search; converged when ‖R‖ ≤ [`TOLERANCE`]·‖κ(|V|V)‖
//! (2-norms over all nodes and harmonics).
//!
//! Failure modes: no convergence in [`NEWTON_MAX`] steps or a line search
//! that finds no decrease: reported (`converged: false` with the residual
//! of the best iterate), never NaN.

use super::harmonics::{drag_coefficients_on, SampleTable};
use super::string::HarmonicOperator;
use num_complex::Complex64 as C64;

/// Relative residual at which the balance counts as converged.
pub const TOLERANCE: f64 = 1e-10;
/// Most Newton steps.
pub const NEWTON_MAX: usize = 40;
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

/// The residual and what its Jacobian needs, at one iterate.
struct State {
    velocity: Vec<Vec<C64>>,
    residual: Vec<Vec<C64>>,
    /// Per node: c_k of 2|V|, k = 0, 2, …, 2K.
    slopes: Vec<Vec<C64>>,
    norm: f64,
    force_norm: f64,
}

fn norm(x: &[Vec<C64>]) -> f64 {
    x.iter().flatten().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

fn dot(x: &[Vec<C64>], y: &[Vec<C64>]) -> f64 {
    x.iter().flatten().zip(y.iter().flatten()).map(|(a, b)| a.re * b.re + a.im * b.im).sum()
}

fn axpy(alpha: f64, x: &[Vec<C64>], y: &mut [Vec<C64>]) {
    for (xs, ys) in x.iter().zip(y.iter_mut()) {
        for (a, b) in xs.iter().zip(ys.iter_mut()) {
            *b += a * alpha;
        }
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

    fn state(&self, p: &[Vec<C64>]) -> State {
        let (hn, size) = (self.harmonics.len(), self.size());
        let mut velocity = vec![vec![C64::new(0.0, 0.0); size]; hn];
        for (h, op) in self.harmonics.iter().enumerate() {
            op.transfer(&p[h], &mut velocity[h]);
            for (v, f) in velocity[h].iter_mut().zip(&op.velocity_free) {
                *v += f;
            }
        }
        let mut residual = vec![vec![C64::new(0.0, 0.0); size]; hn];
        let mut slopes = Vec::with_capacity(size);
        let (mut v, mut force, mut force_sq) = (vec![C64::new(0.0, 0.0); hn], vec![C64::new(0.0, 0.0); hn], 0.0);
        let half = size / 2;
        let table = SampleTable::new(hn);
        for q in 0..size {
            for h in 0..hn {
                v[h] = velocity[h][q];
            }
            let mut slope = vec![C64::new(0.0, 0.0); 2 * hn];
            drag_coefficients_on(&table, &v, &mut force, &mut slope);
            let b = self.harmonics.iter().map(|op| op.tethers[q / half].reference_drag);
            for (h, bh) in b.enumerate() {
                let f = force[h] * self.kappa;
                force_sq += f.norm_sqr();
                residual[h][q] = p[h][q] - (f - v[h] * bh);
            }
            slopes.push(slope);
        }
        let norm = norm(&residual);
        State { velocity, residual, slopes, norm, force_norm: force_sq.sqrt() }
    }

    /// J δP at the state `s`.
    fn jacobian(&self, s: &State, dp: &[Vec<C64>]) -> Vec<Vec<C64>> {
        let (hn, size) = (self.harmonics.len(), self.size());
        let mut dv = vec![vec![C64::new(0.0, 0.0); size]; hn];
        for (h, op) in self.harmonics.iter().enumerate() {
            op.transfer(&dp[h], &mut dv[h]);
        }
        let half = size / 2;
        let mut out = dp.to_vec();
        for q in 0..size {
            let c = &s.slopes[q];
            let coef = |k: isize| if k >= 0 { c[(k / 2) as usize] } else { c[(-k / 2) as usize].conj() };
            for h in 0..hn {
                let n = (2 * h + 1) as isize;
                let mut df = C64::new(0.0, 0.0);
                for (m_h, dvm) in dv.iter().enumerate() {
                    let m = (2 * m_h + 1) as isize;
                    df += coef(n - m) * dvm[q] + coef(n + m) * dvm[q].conj();
                }
                let b = self.harmonics[h].tethers[q / half].reference_drag;
                out[h][q] -= df * self.kappa - dv[h][q] * b;
            }
        }
        out
    }

    /// GMRES on J x = −R (real-linear, no preconditioner); returns x and the vectors used.
    fn newton_step(&self, s: &State, tol: f64) -> (Vec<Vec<C64>>, usize) {
        let beta = s.norm;
        let mut basis: Vec<Vec<Vec<C64>>> = vec![s.residual.iter().map(|r| r.iter().map(|v| -v / beta).collect()).collect()];
        let mut hess: Vec<Vec<f64>> = Vec::new();
        let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut g = vec![beta];
        let mut used = 0;
        for k in 0..KRYLOV_MAX {
            let mut w = self.jacobian(s, &basis[k]);
            let mut col = vec![0.0; k + 2];
            for _ in 0..2 {
                for (i, b) in basis.iter().enumerate() {
                    let hij = dot(b, &w);
                    col[i] += hij;
                    axpy(-hij, b, &mut w);
                }
            }
            let wn = norm(&w);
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
            basis.push(w.iter().map(|r| r.iter().map(|v| v / wn).collect()).collect());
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
        let mut x: Vec<Vec<C64>> = s.residual.iter().map(|r| vec![C64::new(0.0, 0.0); r.len()]).collect();
        for (yi, b) in y.iter().zip(&basis) {
            axpy(*yi, b, &mut x);
        }
        (x, used)
    }

    /// Solves from `start` (None: P = 0, the Lorentz solution).
    pub fn solve(&self, start: Option<Vec<Vec<C64>>>) -> Balance {
        let (hn, size) = (self.harmonics.len(), self.size());
        let mut p = start.filter(|s| s.len() == hn && s.iter().all(|r| r.len() == size)).unwrap_or_else(|| vec![vec![C64::new(0.0, 0.0); size]; hn]);
        let mut s = self.state(&p);
        let rel = |s: &State| if s.force_norm > 0.0 { s.norm / s.force_norm } else if s.norm == 0.0 { 0.0 } else { f64::INFINITY };
        let (mut iterations, mut krylov) = (0, 0);
        while rel(&s) > TOLERANCE && iterations < NEWTON_MAX {
            iterations += 1;
            // GMRES to 1e-3 of the residual, or further when that is what
            // the step needs to bring the residual below the tolerance.
            let (dx, used) = self.newton_step(&s, (0.1 * TOLERANCE / rel(&s)).clamp(1e-12, 1e-3));
            krylov += used;
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..12 {
                let mut trial = p.clone();
                axpy(alpha, &dx, &mut trial);
                let ts = self.state(&trial);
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
        let surge = self.harmonics.iter().zip(&p).map(|(op, ph)| op.surge(ph)).collect();
        Balance { loads: p, velocity: s.velocity, surge, iterations, residual, converged: residual <= TOLERANCE, krylov }
    }
}

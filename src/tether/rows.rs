//! The gap modes' rows at a grid's nodes, cos(λ_m s_q) (λ_m = mπ/ℓ), and
//! the mode sums Σ_m c_m cos(λ_m s_q) at every node that the tether paths
//! are built from.
//!
//! A grid ([`TetherGrid`]) tabulates the first rows, mode-major, filled by
//! rotation (`cos_table`: e^{iλ_{m+1} s} = e^{iλ_m s} e^{iλ_1 s}, one complex
//! product per entry instead of a libm cos, re-evaluated directly every
//! [`COS_RESYNC`] rows, so the rounding grows over at most 31 products:
//! within 1e-14 of libm plus libm's own 1e-16 λ_m s for the rounded
//! argument); rows past the table come in mode order from the same rotation
//! ([`ModeRows`]). The sums ([`TetherGrid::add_mode_sums`]) take four table
//! rows per pass over the nodes: on long tables (thousands of nodes by
//! hundreds of modes) they are bound by memory traffic, which this quarters.

// Index loops over the node arrays keep the SIMD-friendly layout explicit.
#![allow(clippy::needless_range_loop)]

use super::TetherGrid;
use crate::waves;

impl TetherGrid {
    /// Modes whose rows are tabulated in [`TetherGrid::cos_by_mode`].
    pub fn tabulated_modes(&self) -> usize {
        self.cos_by_mode.len().checked_div(self.len()).unwrap_or(0)
    }

    /// The rows cos(λ_m s_q) at every node q in mode order m = 0, 1, 2, …
    /// ([`ModeRows::next_row`]): the table's rows while it holds them, then
    /// by the table's own rotation (one complex product per entry instead of
    /// a libm cos, re-evaluated directly every [`COS_RESYNC`] rows: the
    /// accuracy of [`cos_table`]).
    pub fn mode_rows(&self) -> ModeRows<'_> {
        self.mode_rows_from(0)
    }

    /// [`TetherGrid::mode_rows`] from mode `first` on.
    pub fn mode_rows_from(&self, first: usize) -> ModeRows<'_> {
        ModeRows { grid: self, m: first, wr: Vec::new(), wi: Vec::new(), zr: Vec::new(), zi: Vec::new() }
    }

    /// The table's row of mode `m` (cos(λ_m s_q) at every node q), `None`
    /// past the table.
    pub fn tabulated_row(&self, m: usize) -> Option<&[f64]> {
        let n = self.len();
        (m < self.tabulated_modes()).then(|| &self.cos_by_mode[m * n..(m + 1) * n])
    }

    /// U(s_q) = Σ_m u_m cos(λ_m s_q) at every node q, for the first
    /// min(u.len(), modes) modes of `u` (a flow's modes, m/s).
    pub fn mode_sum_at_nodes(&self, u: &[num_complex::Complex64]) -> Vec<num_complex::Complex64> {
        let n = self.len();
        let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
        self.add_mode_sums(&mut [(re.as_mut_slice(), im.as_mut_slice())], 0, [u.len().min(self.modes)], |_, m| u[m]);
        re.into_iter().zip(im).map(|(r, i)| num_complex::Complex64::new(r, i)).collect()
    }

    /// `v[j] += Σ_{first ≤ m < modes[j]} c(j, m) cos(λ_m s_q)` at every node q, for
    /// `K` sums (re, im arrays of the node count) over the same rows: four
    /// tabulated rows per pass over the nodes (each node's sum loaded and
    /// stored once per four modes: on long tables the sums are bound by
    /// memory traffic), then row by row past the table ([`ModeRows`]).
    pub fn add_mode_sums<const K: usize>(&self, v: &mut [(&mut [f64], &mut [f64]); K], first: usize, modes: [usize; K], c: impl Fn(usize, usize) -> num_complex::Complex64) {
        let coef = |j: usize, m: usize| if m < modes[j] { c(j, m) } else { num_complex::Complex64::new(0.0, 0.0) };
        let nmax = modes.iter().copied().max().unwrap_or(0);
        let mut m = first;
        while m + 4 <= nmax {
            let (Some(r0), Some(r1), Some(r2), Some(r3)) = (self.tabulated_row(m), self.tabulated_row(m + 1), self.tabulated_row(m + 2), self.tabulated_row(m + 3)) else { break };
            for (j, (re, im)) in v.iter_mut().enumerate() {
                add_rows4(re, im, [coef(j, m), coef(j, m + 1), coef(j, m + 2), coef(j, m + 3)], [r0, r1, r2, r3]);
            }
            m += 4;
        }
        let mut rows = self.mode_rows_from(m);
        for m in m..nmax {
            let row = rows.next_row();
            for (j, (re, im)) in v.iter_mut().enumerate() {
                if m < modes[j] {
                    let cm = c(j, m);
                    for ((r, i), x) in re.iter_mut().zip(im.iter_mut()).zip(row) {
                        *r += cm.re * x;
                        *i += cm.im * x;
                    }
                }
            }
        }
    }
}

/// `re + i·im += Σ_k c_k rows_k` at every node, four rows per pass.
#[inline]
fn add_rows4(re: &mut [f64], im: &mut [f64], c: [num_complex::Complex64; 4], rows: [&[f64]; 4]) {
    let n = re.len().min(im.len()).min(rows.iter().map(|r| r.len()).min().unwrap_or(0));
    let [r0, r1, r2, r3] = rows.map(|r| &r[..n]);
    let (re, im) = (&mut re[..n], &mut im[..n]);
    for q in 0..n {
        let (x0, x1, x2, x3) = (r0[q], r1[q], r2[q], r3[q]);
        re[q] += c[0].re * x0 + c[1].re * x1 + c[2].re * x2 + c[3].re * x3;
        im[q] += c[0].im * x0 + c[1].im * x1 + c[2].im * x2 + c[3].im * x3;
    }
}

/// The mode rows of a grid in mode order ([`TetherGrid::mode_rows`]).
pub struct ModeRows<'a> {
    grid: &'a TetherGrid,
    /// The mode of the next row.
    m: usize,
    /// Re, Im e^{iλ_m s_q} past the table (the row handed out next).
    wr: Vec<f64>,
    wi: Vec<f64>,
    /// Re, Im e^{iλ_1 s_q}: one rotation step.
    zr: Vec<f64>,
    zi: Vec<f64>,
}

impl ModeRows<'_> {
    /// The row of the next mode, cos(λ_m s_q) for every node q.
    pub fn next_row(&mut self) -> &[f64] {
        let g = self.grid;
        let n = g.len();
        let m = self.m;
        self.m += 1;
        let table = g.tabulated_modes();
        if m < table {
            return &g.cos_by_mode[m * n..(m + 1) * n];
        }
        let fresh = self.zr.is_empty();
        if fresh {
            let lam1 = waves::gap_wavenumber(1, g.length);
            (self.zr, self.zi) = g.s.iter().map(|&sq| { let (si, co) = (lam1 * sq).sin_cos(); (co, si) }).unzip();
            self.wr = vec![0.0; n];
            self.wi = vec![0.0; n];
        } else {
            // e^{iλ_m s} = e^{iλ_{m-1} s} e^{iλ_1 s}.
            for q in 0..n {
                let r = self.wr[q] * self.zr[q] - self.wi[q] * self.zi[q];
                self.wi[q] = self.wr[q] * self.zi[q] + self.wi[q] * self.zr[q];
                self.wr[q] = r;
            }
        }
        if fresh || (m - table).is_multiple_of(COS_RESYNC) {
            let lam = waves::gap_wavenumber(m, g.length);
            for ((r, i), &sq) in self.wr.iter_mut().zip(self.wi.iter_mut()).zip(&g.s) {
                let (si, co) = (lam * sq).sin_cos();
                *r = co;
                *i = si;
            }
        }
        &self.wr
    }
}

/// Rows between two directly evaluated rows of [`cos_table`].
pub const COS_RESYNC: usize = 32;

/// cos(λ_m s_q) for m < `rows`, mode-major (m · nodes + q): e^{iλ_m s} by
/// rotation, e^{iλ_{m+1} s} = e^{iλ_m s} e^{iλ_1 s} (one complex product per
/// entry instead of a libm cos; about a fifth of the cost), re-evaluated
/// directly as cos/sin(λ_m s) every [`COS_RESYNC`] rows, so the rounding of
/// the rotation grows over at most 31 products (≤ 1e-14; the direct cos of
/// the rounded argument λ_m s is itself off by about 1e-16 · λ_m s).
pub(super) fn cos_table(s: &[f64], gap_length: f64, rows: usize) -> Vec<f64> {
    let n = s.len();
    let mut table = vec![0.0; rows * n];
    let lam1 = waves::gap_wavenumber(1, gap_length);
    let (zr, zi): (Vec<f64>, Vec<f64>) = s.iter().map(|&sq| { let (si, co) = (lam1 * sq).sin_cos(); (co, si) }).unzip();
    let (mut wr, mut wi) = (vec![1.0; n], vec![0.0; n]);
    for (m, row) in table.chunks_exact_mut(n.max(1)).enumerate() {
        if m % COS_RESYNC == 0 {
            let lam = waves::gap_wavenumber(m, gap_length);
            for ((r, i), &sq) in wr.iter_mut().zip(wi.iter_mut()).zip(s) {
                let (si, co) = (lam * sq).sin_cos();
                *r = co;
                *i = si;
            }
        }
        row.copy_from_slice(&wr);
        for q in 0..n {
            let r = wr[q] * zr[q] - wi[q] * zi[q];
            wi[q] = wr[q] * zi[q] + wi[q] * zr[q];
            wr[q] = r;
        }
    }
    table
}

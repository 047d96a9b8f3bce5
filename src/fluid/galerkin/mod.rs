//! Singularity-aware Galerkin matching (docs/model.md §10): the second fluid
//! solver behind [`FluidSolution`], converging spectrally in the basis size M
//! where plain matching converges like N^(-4/3).
//!
//! Conventions (as in [`super::split`] and docs/model.md): time factor `e^{-iσt}`,
//! `u = -∇φ`, `φ = (g/σ) ψ`, `ν = σ²/g` (1/m), ℓ = h - d (m), t = (z+h)/ℓ.
//! SI units; forces per unit water density (multiply by ρw). Scattering per
//! unit incident amplitude A (`φ_inc = (g/σ) A Z_1 e^{ikx}`), radiation per
//! unit surge S.
//!
//! Method. The unknown of each half problem (even / odd in x, solved on
//! x ≥ 0) is the horizontal velocity `u(z) = ψ_x(b, z)` over the gap,
//! expanded in Gegenbauer functions `w(t) = (1-t²)^{ν-1/2} C_{2j}^ν(t)` of
//! three families carrying the corner behaviour r^{-1/3}, r^{1/3}, r^0:
//! A (ν = 1/6), B (ν = 5/6), C (ν = 1/2, Legendre), taken round-robin
//! A0 C0 B0 A1 C1 B1 … ([`acb_basis`]). The even part has one extra A
//! function and the zero-flux constraint `∫u dz = 0` (null space, QR by a
//! Householder reflection). All projections are closed-form Bessel values
//! (scaled I for the propagating mode, so deep water cannot overflow); there
//! is no gap/outer inner product, so K_n = λ_m is not special.
//!
//! Mode sums (§1.7). Terms decay like n^{-7/3}, so:
//! * exact, m ≤ Nsum (outer modes, per period) and m ≤ N2g (gap modes,
//!   period independent, cached per geometry): term by term with the exact
//!   K_n, N_n, W_n and J_μ ([`crate::bessel`]). Nsum = 50 (the design study, docs/model.md §10.5 and §11.2,
//!   suggests 100 and measures every Nsum from 25 to 800 within 6e-9 of
//!   Nsum = 3000 at M = 9; 50 halves the per-period cost) raised to
//!   2μ_max² h/(πℓ)+1 and 2μ_max²/π+1, exactly as §1.7;
//! * asymptotic band, Nsum < m ≤ N2 = max(16 Nsum, 40/θ_min): exact K_n, D_n,
//!   W_n, and J_μ by its Hankel expansion (β_k, k ≤ 5), so that the mode
//!   dependence collapses into the scalar sums `Σ D_n K_n^{-r/3} e^{iK_n y}`
//!   (y = 0, 2ℓ for the kernel, h+ℓ, d for V; W_self summed directly),
//!   combined per pair with cached coefficients: O(N2) scalar work plus
//!   O(M² p) per period, no Bessel calls. Hankel orders whose relative size
//!   falls below 1e-12 are dropped where x = K_nℓ is large enough (the top
//!   orders are summed only near the band start). Per mode there is one
//!   arctan (one Newton step from the large-m series of the root offset ε)
//!   and no other transcendental call (cached e^{imπℓ/h}, (mπ/h)^{-1/3},
//!   Taylor series in ε);
//! * beyond N2: closed form. J_μ by its Hankel expansion, K_n and
//!   D_n K_n^{-q} by their large-n expansions with the c_K/m² terms, the
//!   phases `e^{iK y} = z^m e^{-iνy/(mπ)}` expanded to (1/m)^4;
//!   non-oscillating sums by the Hurwitz ζ (Euler–Maclaurin), oscillating ones
//!   by 8-fold summation by parts (differences of m^{-s} from their exact
//!   Stirling/derivative series, so no cancellation). The E(s, θ) sums are
//!   period independent and cached. The W_self term cos 2K_n h → 1 - 2ε²
//!   (the 2(νh/π)² ζ(5) term) falls out of the same phase expansion at y = 2h.
//!
//! [`GalerkinProblem::with_exact_sums`] keeps the reference path: every outer
//! mode to N2 term by term with exact Bessel values, same tail. The band
//! agrees with it to the solve's noise floor (tests/galerkin.rs
//! `fast_band_agrees_with_exact_sums`: ≤ 3e-11 at M = 6, 12 in the base case,
//! 6e-9 at M = 9, ≤ 6e-7 thin/deep, where the exact path itself moves by
//! 2e-6 with Nsum).
//!
//! Linear algebra (§1.8): K^R (real symmetric) is Jacobi-scaled, eigen-
//! decomposed, eigenvalues below 1e-15 λ_max dropped, and the rank-one
//! propagating term i c_1 F_1 F_1ᵀ added by Sherman–Morrison.
//!
//! Arithmetic: K^R is ill-conditioned (cond ~1e14–1e15 at M = 9), so a
//! last-bit change in any of its entries moves μ_a, λ_r, |F_exc| and T by
//! ~1e-10 relative. To give the same bits natively and in wasm, every
//! transcendental function of the fluid solvers, [`crate::bessel`] and
//! [`crate::waves`] is the `libm` crate's (the code wasm32's std runs;
//! glibc's differs from it by an ulp at many arguments), complex e^{iθ} and
//! |z| are [`crate::waves::polar`] and [`crate::waves::modulus`], and the
//! even part's QᵀK^RQ is summed in plain loops (nalgebra's product of
//! dynamic f64 matrices calls matrixmultiply, whose native kernels fuse
//! multiply-adds). tests/galerkin.rs `the_fluid_solver_source_calls_no_platform_math`
//! keeps it so.
//!
//! Outputs: far-field amplitudes, wall forces (variational, errors quadratic
//! in the basis error), and the gap flow as exact projections of the solved u
//! on any number of gap modes ([`GalerkinGapFlow`], a [`GapSource`]).
//!
//! Known failure modes and limits:
//! * thin bodies (b ≪ d) and short waves in deep water over a shallow draft
//!   converge slowly in M (docs/model.md §11.2, §12): the polynomial basis is
//!   global;
//! * M above ~15–20 reaches the precision floor (cond(K^R) ~ 1e17–1e19);
//!   results stay finite but stop improving;
//! * d ≪ h or ℓ ≪ h makes N2 grow like h/d or h/ℓ (capped at
//!   [`MAX_EXACT_MODES`]: beyond the cap the summation-by-parts tail loses
//!   accuracy); b → 0 makes the cached gap sum grow like ℓ/b (same cap);
//! * the gap flow is a projection, not variational: 1–3 orders less accurate
//!   than μ_a at equal M.
//!
//! * at M = 9 the eigen-truncated solve has a noise floor of up to ~7e-8 in
//!   μ_a at T = 2 s in the base case (an eigenvalue sits near the 1e-15 cut;
//!   the design study, docs/model.md §11.2, quotes 6e-9 for numpy), ~1e-6 for the thin body; M = 6 and
//!   12 are quieter (≤ 1e-10 base).
//!
//! Cost (release, native, shared 2-core machine, base case, 200-period
//! sweep): ≈ 1 ms per geometry for the cached gap sums and tail tables;
//! per period ≈ 0.10 ms (M = 3), 0.12–0.13 ms (M = 6, 9), 0.17–0.25 ms
//! (M = 12, 15), against 0.014 ms (N = 15) and 0.07 ms (N = 30) for plain
//! split matching; the exact-sum reference path costs ≈ 0.47 ms at M = 9.
//! At M = 9 about 40 % of it is the band sums, 15 % the Bessel values of the
//! first Nsum modes, 15 % the 1600 root solves (examples/galerkin_check.rs).
//!
//! Not done: the basis is ACB only (no "A alone" option in the public API);
//! N2 stays at docs/model.md §10's 16 Nsum (a longer closed-form tail expansion,
//! e.g. the (c²-c³/3)/M³ phase and the O(1/m⁴) D_n terms, would allow a
//! shorter band).

// Index loops over several parallel arrays mirror the formulas of docs/model.md §10.
#![allow(clippy::needless_range_loop)]


/// Default number of basis functions per half problem (docs/model.md §10.2);
/// defined once, in [`crate::params`].
pub use crate::params::DEFAULT_BASIS;
/// Default Nsum of docs/model.md §10.5 (sets N2 = 16 Nsum). 50 rather than the
/// suggested 100: the same results to the solver's noise floor (tested in
/// `tail_makes_results_independent_of_nsum`) at about half the cost.
pub const DEFAULT_NSUM: usize = 50;
/// Cap on the outer modes summed term by term per period and on the gap
/// modes summed per geometry.
pub const MAX_EXACT_MODES: usize = 200_000;
/// Fewest gap modes a tether is given ([`wanted_gap_modes`]).
pub const MIN_GAP_MODES: usize = 16;
/// Most gap modes of a series converged at the tether ([`wanted_gap_modes`]):
/// the page's sliders need up to about 37 000 (h = 60 m, ε = 0.01 m). The
/// cost is the tether tables, nodes × modes per basis flow once per geometry
/// (≈ 110 nodes on the smooth grid), and the grid's mode table
/// (`tether::MAX_TABLE_ENTRIES`: 50 000 modes × 160 nodes).
pub const MAX_CONVERGED_GAP_MODES: usize = 50_000;
/// Gap modes of a truncated series: where a converged one would need more
/// than [`MAX_CONVERGED_GAP_MODES`] (ε < 20ℓ/(50 000π): tiny insets, deep
/// water), and in the sea-state table (which interpolates the modal
/// amplitudes in k, 4 × modes complex values per frequency node). The
/// series is then not converged at the tether (`gap_series_converged`).
pub const TRUNCATED_GAP_MODES: usize = 1200;
/// λ_N ε of the first gap mode left out at a tether at inset ε
/// ([`wanted_gap_modes`]): the omitted modes carry e^{-λ_m ε} ≤
/// e^{-20} ≈ 2e-9 there, so Rd is converged in the mode count (the error is
/// quadratic in the omitted tail: measured 1e-12) and the series has no
/// truncation ripple along the tether (the tether quadrature's smooth grid,
/// `tether::TetherGrid::smooth`).
pub const GAP_TAIL_PHASE: f64 = 20.0;
/// Hankel terms β_0..β_{HANKEL_TERMS-1} used in the closed-form tails.
pub(super) const HANKEL_TERMS: usize = 6;
/// Relative size (against the leading Hankel term) below which a higher
/// Hankel order is dropped from the asymptotic band sums.
pub(super) const BAND_TOL: f64 = 1e-12;
/// Relative eigenvalue cut of the truncated solve.
pub(super) const EIGEN_CUT: f64 = 1e-15;

// The method in three parts; imports flow basis → sums → solve (sums and
// basis see only the constants above).
mod basis;
mod gap_flow;
mod solve;
mod sums;

pub use basis::*;
pub use gap_flow::*;
pub use solve::*;
pub use sums::*;

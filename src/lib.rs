//! tlp-surge: dragged surge vibration of a 2D tension-leg platform in linear
//! waves (eigenfunction matching, taut elastic tethers, Lorentz drag).
//!
//! Modules flow one way: [`waves`] → [`fluid`] → [`tether`] → [`platform`]
//! → [`field`] → [`sweep`] → [`sea`] → bindings / CLI; [`nonlinear`] (the exact
//! quadratic drag by harmonic balance) adds to [`sweep`] as [`sea`] does. [`monolithic`] is the paper's (4N+1) system,
//! kept as a reference path. Conventions are stated in each module; the
//! model is docs/model.md.

pub mod bessel;
pub mod field;
pub mod fields;
pub mod fixed_point;
pub mod fluid;
pub mod inputs;
pub mod monolithic;
pub mod nonlinear;
pub mod params;
pub mod platform;
pub mod sea;
pub mod sweep;
pub mod tether;
pub mod warm_start;
pub mod waves;

#[cfg(target_arch = "wasm32")]
pub mod bindings;

pub use num_complex::Complex64;

//! Singularity-aware Galerkin matching (GALERKIN.md) — work in progress.

//! Bessel functions for the Galerkin fluid solver (work in progress).

//! Verner 6(5) integrator with dense output and exact switching for piecewise-smooth systems (no aero knowledge).

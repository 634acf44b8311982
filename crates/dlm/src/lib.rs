//! Doublet-lattice unsteady aerodynamics for planar lifting surfaces (no structural knowledge).

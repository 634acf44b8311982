//! Response classification: damped, LCO, periodic, chaotic, divergent (no airfoil knowledge).

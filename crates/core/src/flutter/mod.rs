//! Frequency-domain flutter analysis: V-g and p-k, divergence, describing-function LCO,
//! parameter studies.

//! The sweep's fingerprint: the hash that ties chunk files to the spec that made them.

use super::SweepSpec;
use crate::error::SweepError;

/// Hash of what changes the results: the resolved spec without `description` (free text)
/// and `limits` (they only allow a run).
pub(super) fn fingerprint(spec: &SweepSpec) -> Result<String, SweepError> {
    let mut s = spec.clone();
    s.description = None;
    s.limits = None;
    s.check_modes = None;
    let json = serde_json::to_string(&s)?;
    Ok(format!("{:016x}", fnv1a(json.as_bytes())))
}

/// FNV-1a, 64 bit: a stable hash (unlike `std`'s, fixed across Rust versions).
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

//! `state_hash`: a bit-exact fingerprint of the full physical state (everything `World`
//! serialises: blocks, planes, contacts with their history, materials, constants, counters),
//! FNV-1a 64 over its bincode encoding, so two states hash equal exactly when every f64 bit
//! and counter is equal.

use super::world::World;

/// FNV-1a, 64 bit: stable across builds and machines (also the key of the discrepancy
/// study's run folders).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl World {
    /// The state as bytes (bincode 2, standard configuration).
    pub fn state_bytes(&self) -> Vec<u8> {
        // Encoding into a Vec cannot fail for these types; an empty encoding would still hash.
        bincode::serde::encode_to_vec(self, bincode::config::standard()).unwrap_or_default()
    }

    /// Hash of the full physical state: over the restart layout, without its version-3
    /// mechanism tail when the world has no mechanism state (so a legacy deck's fingerprint is
    /// the one earlier format versions gave).
    pub fn state_hash(&self) -> u64 {
        fnv1a(&self.hashed_bytes())
    }

    /// `state_hash` as 16 hex digits, as `inspect` and run logs print it.
    pub fn state_hash_hex(&self) -> String {
        format!("{:016x}", self.state_hash())
    }
}

//! Per-device random streams: every random draw of a device comes from its own ChaCha8 stream,
//! keyed by the scene seed and selected by a fixed hash of the device name, so a run is
//! byte-reproducible and adding a device never shifts another device's draws.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// FNV-1a 64-bit offset basis.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64-bit prime.
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a 64-bit hash of `text`: fixed across platforms, Rust versions and runs.
pub fn fnv1a64(text: &str) -> u64 {
    text.bytes().fold(FNV_OFFSET, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(FNV_PRIME)
    })
}

/// The random stream of device `device` in a scene seeded with `seed`: ChaCha8 keyed by `seed`
/// (`seed_from_u64`), on stream number FNV-1a(`device`).
pub fn device_rng(seed: u64, device: &str) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(fnv1a64(device));
    rng
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    fn draws(seed: u64, name: &str) -> Vec<u64> {
        let mut r = device_rng(seed, name);
        (0..16).map(|_| r.random::<u64>()).collect()
    }

    #[test]
    fn same_seed_and_name_give_the_same_stream() {
        assert_eq!(draws(7, "ft_sensor"), draws(7, "ft_sensor"));
    }

    #[test]
    fn names_and_seeds_separate_streams() {
        assert_ne!(draws(7, "ft_sensor"), draws(7, "resolver_j1"));
        assert_ne!(draws(7, "ft_sensor"), draws(8, "ft_sensor"));
    }

    #[test]
    fn fnv_matches_the_reference_vectors() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a64(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64("foobar"), 0x8594_4171_f739_67e8);
    }
}

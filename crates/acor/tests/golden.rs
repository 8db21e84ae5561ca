//! Seeded runs are pinned bit for bit: a fingerprint (FNV-1a over the bits of every archive member
//! and cost, and the counters) of runs with every bounds handling, two q and two batch sizes, on a
//! function with an interior optimum (Rosenbrock) and one whose optimum lies at a corner of the box.
//! A change of the random stream or of the arithmetic of ask/tell changes a fingerprint; the
//! figures below were recorded before the overhead work of issue 13, which keeps them.

use acor::BoundsHandling;

fn fnv(hash: &mut u64, word: u64) {
    for byte in word.to_le_bytes() {
        *hash ^= u64::from(byte);
        *hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
}

fn fingerprint(handling: BoundsHandling, q: f64, n_ants: usize, corner: bool) -> u64 {
    let params = acor::Params {
        n_ants,
        q,
        max_evaluations: 2_000,
        bounds_handling: handling,
        ..acor::Params::default()
    };
    let bounds = [(-5.0, 10.0); 5];
    let objective = |x: &[f64]| {
        if corner {
            x.iter().map(|v| (v - 10.0) * (v - 10.0)).sum()
        } else {
            acor::test_functions::rosenbrock(x)
        }
    };
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for seed in 0..3 {
        let mut opt = acor::Acor::new(&bounds, &params, seed).expect("valid input");
        let sol = opt.run(objective);
        for (x, cost) in opt.archive().iter() {
            x.iter().for_each(|v| fnv(&mut hash, v.to_bits()));
            fnv(&mut hash, cost.to_bits());
        }
        fnv(&mut hash, sol.evaluations as u64);
        fnv(&mut hash, sol.iterations as u64);
    }
    hash
}

const HANDLINGS: [BoundsHandling; 4] = [
    BoundsHandling::Resample { max_tries: 16 },
    BoundsHandling::Resample { max_tries: 1 },
    BoundsHandling::Reflect,
    BoundsHandling::Clamp,
];

fn all_fingerprints() -> Vec<u64> {
    let mut out = Vec::new();
    for handling in HANDLINGS {
        for q in [1e-4, 0.1] {
            for n_ants in [2, 5] {
                for corner in [false, true] {
                    out.push(fingerprint(handling, q, n_ants, corner));
                }
            }
        }
    }
    out
}

#[test]
fn seeded_runs_are_pinned_bit_for_bit() {
    let got = all_fingerprints();
    assert_eq!(got, EXPECTED);
}

/// Recorded at commit 37905a5 (before the overhead work), in the order of `all_fingerprints`.
#[rustfmt::skip]
const EXPECTED: [u64; 32] = [
    0x0f35343c7ef71eb6,
    0x0fbf3263cf30a966,
    0x1d4f44080feb688b,
    0xda576e82f7e56a14,
    0xe8ee3e35966acd62,
    0x9ca2be96fae646ec,
    0xf5d1cecc022cfc53,
    0x19200357e80d726b,
    0xf59202f230c07593,
    0x4139ddc1db142501,
    0x76f2f45bb70782f7,
    0xf1fe75acca59b6f7,
    0x4d6ebdc7723d6236,
    0x32a300ca59856c54,
    0x4e97011b23631185,
    0x4f4711cedca74c2c,
    0xf59202f230c07593,
    0x4139ddc1db142501,
    0x76f2f45bb70782f7,
    0xf1fe75acca59b6f7,
    0x4d6ebdc7723d6236,
    0x32a300ca59856c54,
    0x4e97011b23631185,
    0x4f4711cedca74c2c,
    0xade07575cbeeff04,
    0xba9f5737097777f2,
    0xd31e0fc2638ec77f,
    0xce466547c359f771,
    0x785952ab04e6ca8f,
    0xba9f5737097777f2,
    0x5ee2ee6aeae50147,
    0xce466547c359f771,
];

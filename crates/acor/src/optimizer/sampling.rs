//! Sampling of one ant's variables (eq. 16): the spread σ of the Gaussian around the guide, one
//! draw brought within the bounds (resample, reflect or clamp), and the reflection at the bounds.

use rand::Rng;
use rand_distr::StandardNormal;

use super::AcorRng;
use crate::archive::Archive;
use crate::params::BoundsHandling;

/// σ^i = ξ Σ_r |S_r^i − S_guide^i| / (k − 1) for every variable i (eq. 16), into `sigma`.
///
/// Each sum runs over the ranks in order (the guide's own term, an exact zero, is skipped: adding
/// +0 to a sum ≥ 0 changes no bit), so every specialisation below gives the same bits; up to 16
/// variables the sums are kept in registers.
pub(super) fn guide_sigma(archive: &Archive, guide: usize, xi: f64, sigma: &mut [f64]) {
    macro_rules! fixed {
        ($($d:literal)*) => {
            match archive.dim() {
                $($d => sums_fixed::<$d>(archive, guide, sigma),)*
                _ => sums_any(archive, guide, sigma),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    let scale = xi / (archive.len().max(2) - 1) as f64;
    for s in sigma.iter_mut() {
        *s *= scale;
    }
}

/// Σ_r |S_r^i − S_guide^i| for a dimension D known at compile time.
fn sums_fixed<const D: usize>(archive: &Archive, guide: usize, sigma: &mut [f64]) {
    let Ok(guide_x) = <&[f64; D]>::try_from(archive.row(guide)) else {
        return sums_any(archive, guide, sigma);
    };
    let mut acc = [0.0; D];
    for (rank_idx, row) in archive.flat().chunks_exact(D).enumerate() {
        let Ok(row) = <&[f64; D]>::try_from(row) else {
            continue; // never: the chunks have D variables
        };
        if rank_idx == guide {
            continue;
        }
        for i in 0..D {
            acc[i] += (row[i] - guide_x[i]).abs();
        }
    }
    sigma.copy_from_slice(&acc);
}

/// Σ_r |S_r^i − S_guide^i| for any dimension.
fn sums_any(archive: &Archive, guide: usize, sigma: &mut [f64]) {
    let dim = archive.dim();
    let guide_x = archive.row(guide);
    sigma.fill(0.0);
    for (rank_idx, row) in archive.flat().chunks_exact(dim).enumerate() {
        if rank_idx == guide {
            continue;
        }
        for ((s, &v), &g) in sigma.iter_mut().zip(row).zip(guide_x) {
            *s += (v - g).abs();
        }
    }
}

/// One Gaussian draw N(mean, sd) brought within `[lo, hi]` as `handling` says.
pub(super) fn sample_within(
    mean: f64,
    sd: f64,
    lo: f64,
    hi: f64,
    handling: BoundsHandling,
    rng: &mut AcorRng,
) -> f64 {
    let z: f64 = rng.sample(StandardNormal);
    let mut x = mean + sd * z;
    match handling {
        BoundsHandling::Resample { max_tries } => {
            let mut tries = 1;
            while !(lo..=hi).contains(&x) && tries < max_tries {
                let z: f64 = rng.sample(StandardNormal);
                x = mean + sd * z;
                tries += 1;
            }
            reflect(x, lo, hi, mean)
        }
        BoundsHandling::Reflect => reflect(x, lo, hi, mean),
        BoundsHandling::Clamp => {
            if x.is_finite() {
                x.clamp(lo, hi)
            } else {
                mean.clamp(lo, hi)
            }
        }
    }
}

/// Folds `x` back into `[lo, hi]` by reflection at the bounds (repeatedly for far excursions),
/// then clamps against rounding; a non-finite `x` falls back to `fallback`.
pub(super) fn reflect(x: f64, lo: f64, hi: f64, fallback: f64) -> f64 {
    if (lo..=hi).contains(&x) {
        return x;
    }
    if !x.is_finite() {
        return fallback.clamp(lo, hi);
    }
    let width = hi - lo;
    let t = (x - lo).rem_euclid(2.0 * width);
    let folded = if t > width { 2.0 * width - t } else { t };
    (lo + folded).clamp(lo, hi)
}

//! No panic through the public constructor (issue 23): 10 000 random cases of `Acor::new` (bounds,
//! every parameter and the bounds handling, with NaN, ±∞, zero and huge values among the numbers),
//! then, when accepted, two ask/tell generations with costs that include NaN and ±∞, and a wrong
//! number of costs, which must be an error. About 1 s in release; `HEVCO_PROPTEST_CASES=N` changes
//! the number of cases.

use acor::{Acor, BoundsHandling, Params};
use proptest::prelude::*;

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(1e300),
    ]
}

fn handling() -> impl Strategy<Value = BoundsHandling> {
    prop_oneof![
        Just(BoundsHandling::Clamp),
        Just(BoundsHandling::Reflect),
        (0u32..4).prop_map(|max_tries| BoundsHandling::Resample { max_tries }),
    ]
}

fn config() -> ProptestConfig {
    let cases = std::env::var("HEVCO_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn acor_is_built_or_refused_and_then_runs(
        bounds in prop::collection::vec((number(), number()), 0..5),
        archive_size in 0usize..12, n_ants in 0usize..6, q in number(), xi in number(),
        max_evaluations in 0usize..40, handling in handling(), seed in any::<u64>(),
        costs in prop::collection::vec(number(), 12),
    ) {
        let params = Params {
            archive_size,
            n_ants,
            q,
            xi,
            max_evaluations,
            bounds_handling: handling,
            ..Params::default()
        };
        let Ok(mut acor) = Acor::new(&bounds, &params, seed) else {
            return Ok(());
        };
        prop_assert_eq!(acor.params(), &params);
        for _ in 0..2 {
            if acor.termination().is_some() {
                break;
            }
            let ants = acor.ask();
            for x in &ants {
                prop_assert_eq!(x.len(), bounds.len());
            }
            let mut c: Vec<f64> = costs.iter().copied().cycle().take(ants.len() + 1).collect();
            prop_assert!(acor.tell(&c).is_err(), "one cost too many is refused");
            c.pop();
            prop_assert!(acor.tell(&c).is_ok());
        }
    }
}

//! No panic through the public constructor (issue 23): 10 000 random cases of `Acor::new` (bounds,
//! every parameter and the bounds handling, plausible values twelve times in thirteen, else NaN, ±∞,
//! zero or huge), then, when accepted, two ask/tell generations with costs that include NaN and ±∞,
//! and one cost too many, which must be an error. The test states the share of accepted cases (at
//! least 20 %, else the property would hold trivially). About 1 s in release; `HEVCO_PROPTEST_CASES=N`
//! changes the number of cases.

use std::sync::atomic::{AtomicUsize, Ordering};

use acor::{Acor, BoundsHandling, Params};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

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

fn field(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![12 => lo..hi, 1 => number()]
}

fn handling() -> impl Strategy<Value = BoundsHandling> {
    prop_oneof![
        Just(BoundsHandling::Clamp),
        Just(BoundsHandling::Reflect),
        (0u32..4).prop_map(|max_tries| BoundsHandling::Resample { max_tries }),
    ]
}

fn cases() -> u32 {
    std::env::var("HEVCO_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000)
}

#[test]
fn acor_is_built_or_refused_and_then_runs() {
    let bounds = prop::collection::vec((field(-5.0, 0.0), field(0.1, 5.0)), 0..5);
    let strategy = (
        bounds,
        (
            0usize..12,
            0usize..6,
            field(0.01, 1.0),
            field(0.1, 1.0),
            0usize..40,
        ),
        handling(),
        any::<u64>(),
        prop::collection::vec(number(), 12),
    );
    let accepted = AtomicUsize::new(0);
    let mut runner = TestRunner::new(ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    runner
        .run(
            &strategy,
            |(bounds, (archive_size, n_ants, q, xi, max_evaluations), handling, seed, costs)| {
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
                accepted.fetch_add(1, Ordering::Relaxed);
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
                Ok(())
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let pct = 100.0 * accepted.into_inner() as f64 / f64::from(cases());
    eprintln!("Acor::new: {pct:.1} % of the cases accepted");
    assert!(pct >= 20.0, "only {pct:.1} % of the cases accepted");
}

//! The client-facing call of issue 3 compiles and works as written there.

#[test]
fn the_documented_client_call_compiles_and_solves_the_sphere() {
    let seed = 2024_u64;
    let bounds = vec![(-5.0, 5.0); 10];
    let params = acor::Params {
        max_evaluations: 10_000,
        ..acor::Params::default()
    };
    let sol: acor::Solution =
        acor::minimize(|x: &[f64]| x.iter().map(|v| v * v).sum(), &bounds, &params, seed);
    let x: Vec<f64> = sol.x;
    let f: f64 = sol.f;
    let evaluations: usize = sol.evaluations;
    assert_eq!(x.len(), 10);
    assert!(f < 1e-10, "f = {f}");
    assert_eq!(evaluations, 10_000);
    assert_eq!(sol.termination, acor::Termination::MaxEvaluations);
    assert_eq!(sol.seed, Some(seed));
}

#[test]
fn the_optimizer_reports_the_parameters_and_bounds_it_was_built_with() {
    let params = acor::Params {
        archive_size: 7,
        n_ants: 3,
        q: 0.3,
        xi: 0.6,
        max_evaluations: 99,
        ..acor::Params::default()
    };
    let bounds = [(-1.0, 2.0), (0.0, 5.0)];
    let opt = acor::Acor::new(&bounds, &params, 9).unwrap();
    assert_eq!(opt.params(), &params);
    assert_ne!(opt.params(), &acor::Params::default());
    assert_eq!(opt.bounds(), &bounds);
}

//! Runs test functions over 20 seeds and prints Markdown tables of the successes out of 20 and
//! the median evaluations to success.
//!
//! * `cargo run -p acor --release --example benchmarks` — the standard test functions of Socha &
//!   Dorigo (2008) with the default parameters (add q values, e.g. `-- 1e-4 0.1`, for more rows);
//! * `cargo run -p acor --release --example benchmarks -- bounds` — every bounds handling on
//!   functions whose optimum lies inside the box and on functions whose optimum lies on its
//!   boundary (a corner, a face, or beyond the box), the measurement the default bounds handling
//!   was chosen from.

use acor::test_functions::{
    branin, ellipsoid, goldstein_price, linear, on_face, rosenbrock, sphere, sphere_at_corner, sphere_beyond,
    trials, Trials, BRANIN_MIN,
};
use acor::BoundsHandling;

struct Case {
    name: &'static str,
    f: fn(&[f64]) -> f64,
    bounds: Vec<(f64, f64)>,
    f_opt: f64,
}

fn case(name: &'static str, f: fn(&[f64]) -> f64, bounds: Vec<(f64, f64)>, f_opt: f64) -> Case {
    Case {
        name,
        f,
        bounds,
        f_opt,
    }
}

/// The standard functions of Socha & Dorigo, optima inside their boxes.
fn standard_cases() -> Vec<Case> {
    vec![
        case("sphere 6-D", sphere, vec![(-3.0, 7.0); 6], 0.0),
        case("sphere 10-D", sphere, vec![(-3.0, 7.0); 10], 0.0),
        case("ellipsoid 10-D", ellipsoid, vec![(-3.0, 7.0); 10], 0.0),
        case("Rosenbrock 2-D", rosenbrock, vec![(-5.0, 10.0); 2], 0.0),
        case("Rosenbrock 5-D", rosenbrock, vec![(-5.0, 10.0); 5], 0.0),
        case("Rosenbrock 10-D", rosenbrock, vec![(-5.0, 10.0); 10], 0.0),
        case("Branin", branin, vec![(-5.0, 10.0), (0.0, 15.0)], BRANIN_MIN),
        case("Goldstein-Price", goldstein_price, vec![(-2.0, 2.0); 2], 3.0),
    ]
}

/// Functions whose optimum lies on the boundary of the box.
fn boundary_cases() -> Vec<Case> {
    vec![
        case(
            "sphere at a corner 2-D",
            sphere_at_corner,
            vec![(-3.0, 7.0); 2],
            0.0,
        ),
        case(
            "sphere at a corner 10-D",
            sphere_at_corner,
            vec![(-3.0, 7.0); 10],
            0.0,
        ),
        case(
            "sphere beyond the box 10-D",
            sphere_beyond,
            vec![(-3.0, 7.0); 10],
            90.0,
        ),
        case("linear 10-D", linear, vec![(-3.0, 7.0); 10], -30.0),
        case("optimum on a face 10-D", on_face, vec![(-3.0, 7.0); 10], -3.0),
        case(
            "Rosenbrock 2-D at a corner",
            rosenbrock,
            vec![(-5.0, 1.0); 2],
            0.0,
        ),
    ]
}

fn params(q: f64, bounds_handling: BoundsHandling) -> acor::Params {
    acor::Params {
        q,
        max_evaluations: 10_000,
        bounds_handling,
        ..acor::Params::default()
    }
}

fn median_text(t: &Trials) -> String {
    if t.successes == 0 {
        "—".to_owned()
    } else {
        format!("{}", t.median_evaluations)
    }
}

fn standard_table(q_values: &[f64]) {
    println!("| function | q | successes / 20 | median evaluations to success | worst final f − f* |");
    println!("|---|---|---|---|---|");
    for &q in q_values {
        for c in standard_cases() {
            let t = trials(
                c.f,
                &c.bounds,
                c.f_opt,
                &params(q, BoundsHandling::default()),
                0..20,
            );
            println!(
                "| {} | {q} | {}/20 | {} | {:.2e} |",
                c.name,
                t.successes,
                median_text(&t),
                t.worst_gap
            );
        }
    }
}

fn bounds_table(q_values: &[f64]) {
    let handlings = [
        ("resample", BoundsHandling::Resample { max_tries: 16 }),
        ("reflect", BoundsHandling::Reflect),
        ("clamp", BoundsHandling::Clamp),
    ];
    for &q in q_values {
        println!("\nq = {q}: successes / 20, median evaluations to success\n");
        let names: Vec<&str> = handlings.iter().map(|(name, _)| *name).collect();
        println!("| function | optimum | {} |", names.join(" | "));
        println!("|---|---|{}", "---|".repeat(handlings.len()));
        let groups = [("inside", standard_cases()), ("boundary", boundary_cases())];
        for (place, cases) in groups {
            for c in cases
                .iter()
                .filter(|c| !c.name.starts_with("Rosenbrock 5") && !c.name.starts_with("Rosenbrock 10"))
            {
                let cells: Vec<String> = handlings
                    .iter()
                    .map(|&(_, handling)| {
                        let t = trials(c.f, &c.bounds, c.f_opt, &params(q, handling), 0..20);
                        format!("{}/20, {}", t.successes, median_text(&t))
                    })
                    .collect();
                println!("| {} | {place} | {} |", c.name, cells.join(" | "));
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let bounds_mode = args.iter().any(|a| a == "bounds");
    let q_values: Vec<f64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let q_values = if q_values.is_empty() { vec![1e-4] } else { q_values };
    if bounds_mode {
        bounds_table(&q_values);
    } else {
        standard_table(&q_values);
    }
}

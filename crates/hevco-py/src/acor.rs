//! ACO_R (Socha & Dorigo 2008, doi:10.1016/j.ejor.2006.06.046) from Python: the ask/tell core of
//! the `acor` crate, a `minimize` driver for any Python objective, and `acor_minimize` that runs a
//! standard test function entirely in Rust (to check that Python's ask/tell reproduces it).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use acor::{BoundsHandling, Params, Termination};

use crate::value_error;

/// An ACO_R optimizer over a box, driven by ask/tell (or `minimize`).
#[pyclass(module = "hevco._hevco", name = "Acor")]
pub struct PyAcor {
    opt: acor::Acor,
}

fn termination_name(t: Termination) -> &'static str {
    match t {
        Termination::MaxEvaluations => "max_evaluations",
        Termination::MaxIterations => "max_iterations",
        Termination::TargetReached => "target_reached",
        Termination::Stagnation => "stagnation",
        Termination::StoppedByCaller => "stopped_by_caller",
    }
}

/// Floats from any iterable of numbers (list, tuple, numpy array).
fn floats(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let mut out = Vec::new();
    for item in obj
        .try_iter()
        .map_err(|_| value_error(format!("{what}: not an iterable of numbers")))?
    {
        let item = item?;
        out.push(
            item.extract::<f64>()
                .map_err(|_| value_error(format!("{what}: got {item}; allowed: a number")))?,
        );
    }
    Ok(out)
}

/// Refuses a NaN cost: it names the point (`ants[i]`), since a NaN would rank worst silently and can
/// end up as the reported `f: nan`.
fn no_nan(costs: &[f64], ants: &[Vec<f64>], what: &str) -> PyResult<()> {
    match costs.iter().position(|c| c.is_nan()) {
        Some(i) => Err(value_error(format!(
            "{what}: got nan for {}; allowed: a number (a large finite value or inf for a point to avoid)",
            ants.get(i).map_or(format!("entry {i}"), |x| format!("x = {x:?}"))
        ))),
        None => Ok(()),
    }
}

#[allow(clippy::too_many_arguments)]
fn params(
    archive_size: usize,
    n_ants: usize,
    q: f64,
    xi: f64,
    max_evaluations: usize,
    target_cost: Option<f64>,
    max_iterations: Option<usize>,
    stagnation_limit: Option<usize>,
    bounds_handling: &str,
    max_tries: u32,
) -> PyResult<Params> {
    let bounds_handling = match bounds_handling {
        "resample" => BoundsHandling::Resample { max_tries },
        "reflect" => BoundsHandling::Reflect,
        "clamp" => BoundsHandling::Clamp,
        other => {
            return Err(value_error(format!(
                "bounds_handling: got `{other}`; allowed: resample, reflect or clamp"
            )))
        }
    };
    Ok(Params {
        archive_size,
        n_ants,
        q,
        xi,
        max_evaluations,
        target_cost,
        max_iterations,
        stagnation_limit,
        bounds_handling,
    })
}

fn solution_dict<'py>(
    py: Python<'py>,
    opt: &acor::Acor,
    termination: Termination,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let (x, f) = match opt.best() {
        Some((x, f)) => (x.to_vec(), f),
        None => (Vec::new(), f64::NAN),
    };
    out.set_item("x", x)?;
    out.set_item("f", f)?;
    out.set_item("evaluations", opt.evaluations())?;
    out.set_item("iterations", opt.iterations())?;
    out.set_item("termination", termination_name(termination))?;
    out.set_item("seed", opt.seed())?;
    Ok(out)
}

#[pymethods]
impl PyAcor {
    /// A new optimizer over `bounds` (one (lo, hi) per variable), seeded with `seed`. Defaults are
    /// Socha & Dorigo's: k = 50, m = 2, q = 1e-4, ξ = 0.85, 10 000 evaluations.
    #[new]
    #[pyo3(signature = (bounds, *, seed=1, archive_size=50, n_ants=2, q=1e-4, xi=0.85,
        max_evaluations=10_000, target_cost=None, max_iterations=None, stagnation_limit=None,
        bounds_handling="resample", max_tries=16))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        bounds: Vec<(f64, f64)>,
        seed: u64,
        archive_size: usize,
        n_ants: usize,
        q: f64,
        xi: f64,
        max_evaluations: usize,
        target_cost: Option<f64>,
        max_iterations: Option<usize>,
        stagnation_limit: Option<usize>,
        bounds_handling: &str,
        max_tries: u32,
    ) -> PyResult<Self> {
        let params = params(
            archive_size,
            n_ants,
            q,
            xi,
            max_evaluations,
            target_cost,
            max_iterations,
            stagnation_limit,
            bounds_handling,
            max_tries,
        )?;
        let opt = acor::Acor::new(&bounds, &params, seed).map_err(|e| value_error(e.to_string()))?;
        Ok(Self { opt })
    }

    /// The next batch of points to evaluate (the initial archive first, then m ants). Asking again
    /// before `tell` returns the same batch.
    fn ask(&mut self, py: Python<'_>) -> Vec<Vec<f64>> {
        py.allow_threads(|| self.opt.ask())
    }

    /// Tells the costs of the outstanding batch, in its order (+inf ranks worst; NaN is refused).
    fn tell(&mut self, py: Python<'_>, costs: &Bound<'_, PyAny>) -> PyResult<()> {
        let costs = floats(costs, "costs")?;
        no_nan(&costs, &[], "costs")?;
        py.allow_threads(|| self.opt.tell(&costs))
            .map_err(|e| value_error(e.to_string()))
    }

    /// Best point and its cost, `None` before the initial archive is told.
    #[getter]
    fn best(&self) -> Option<(Vec<f64>, f64)> {
        self.opt.best().map(|(x, f)| (x.to_vec(), f))
    }

    /// Why the run should stop now (`max_evaluations`, `target_reached`, …), or `None`.
    #[getter]
    fn termination(&self) -> Option<&'static str> {
        self.opt.termination().map(termination_name)
    }

    /// Evaluations told so far (the initial archive included).
    #[getter]
    fn evaluations(&self) -> usize {
        self.opt.evaluations()
    }

    /// Iterations after the initial archive.
    #[getter]
    fn iterations(&self) -> usize {
        self.opt.iterations()
    }

    /// Whether a batch is waiting for `tell`.
    #[getter]
    fn is_waiting(&self) -> bool {
        self.opt.is_waiting_for_costs()
    }

    /// The seed the run started from.
    #[getter]
    fn seed(&self) -> Option<u64> {
        self.opt.seed()
    }

    /// The archive, best first: (points, costs).
    #[getter]
    fn archive(&self) -> (Vec<Vec<f64>>, Vec<f64>) {
        let a = self.opt.archive();
        let n = a.len();
        let xs = (0..n)
            .filter_map(|i| a.solution(i).map(<[f64]>::to_vec))
            .collect();
        let fs = (0..n).filter_map(|i| a.cost(i)).collect();
        (xs, fs)
    }

    /// The per-iteration record of the current state, `None` before the initial archive.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(r) = self.opt.record() else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        out.set_item("iteration", r.iteration)?;
        out.set_item("evaluations", r.evaluations)?;
        out.set_item("best_cost", r.best_cost)?;
        out.set_item("best_x", r.best_x)?;
        out.set_item("archive_spread", r.archive_spread)?;
        Ok(Some(out))
    }

    /// Runs ask/tell until a termination applies. `fn(x) -> float` gets each point as a list; with
    /// `batch=True`, `fn(xs) -> costs` gets the whole batch (list of lists). Returns the solution
    /// {x, f, evaluations, iterations, termination, seed}, as `acor::minimize` does.
    #[pyo3(signature = (objective, *, batch=false))]
    fn minimize<'py>(
        &mut self,
        py: Python<'py>,
        objective: &Bound<'py, PyAny>,
        batch: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        loop {
            if let Some(reason) = self.opt.termination() {
                return solution_dict(py, &self.opt, reason);
            }
            let ants = self.opt.ask();
            let costs =
                if batch {
                    floats(&objective.call1((ants.clone(),))?, "objective's costs")?
                } else {
                    let mut costs = Vec::with_capacity(ants.len());
                    for ant in &ants {
                        let f = objective.call1((ant.clone(),))?;
                        costs.push(f.extract::<f64>().map_err(|_| {
                            value_error(format!("objective: returned {f}; allowed: a number"))
                        })?);
                    }
                    costs
                };
            no_nan(&costs, &ants, "objective")?;
            self.opt.tell(&costs).map_err(|e| value_error(e.to_string()))?;
        }
    }

    /// The whole state (RNG included) as JSON, for exact checkpoint and resume.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.opt)
            .map_err(|e| value_error(format!("cannot serialise the optimizer: {e}")))
    }

    /// An optimizer from `to_json()`.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let opt: acor::Acor =
            serde_json::from_str(text).map_err(|e| value_error(format!("not an ACO_R checkpoint: {e}")))?;
        Ok(Self { opt })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_json")?;
        let args = PyTuple::new(py, [slf.borrow().to_json()?])?;
        Ok((ctor, args))
    }

    fn __repr__(&self) -> String {
        format!(
            "Acor(dim={}, evaluations={}, iterations={}, best={:?})",
            self.opt.bounds().len(),
            self.opt.evaluations(),
            self.opt.iterations(),
            self.opt.best().map(|(_, f)| f)
        )
    }
}

/// Runs `acor::minimize` on a built-in test function entirely in Rust (GIL released) and returns
/// the solution dict; the same parameters as `Acor`.
#[pyfunction]
#[pyo3(signature = (function, bounds, *, seed=1, archive_size=50, n_ants=2, q=1e-4, xi=0.85,
    max_evaluations=10_000, target_cost=None, max_iterations=None, stagnation_limit=None,
    bounds_handling="resample", max_tries=16))]
#[allow(clippy::too_many_arguments)]
pub fn acor_minimize<'py>(
    py: Python<'py>,
    function: &str,
    bounds: Vec<(f64, f64)>,
    seed: u64,
    archive_size: usize,
    n_ants: usize,
    q: f64,
    xi: f64,
    max_evaluations: usize,
    target_cost: Option<f64>,
    max_iterations: Option<usize>,
    stagnation_limit: Option<usize>,
    bounds_handling: &str,
    max_tries: u32,
) -> PyResult<Bound<'py, PyDict>> {
    use acor::test_functions as tf;
    let f: fn(&[f64]) -> f64 = match function {
        "sphere" => tf::sphere,
        "ellipsoid" => tf::ellipsoid,
        "rosenbrock" => tf::rosenbrock,
        "branin" => tf::branin,
        "goldstein_price" => tf::goldstein_price,
        other => {
            return Err(value_error(format!(
                "function: got `{other}`; allowed: sphere, ellipsoid, rosenbrock, branin or goldstein_price"
            )))
        }
    };
    let params = params(
        archive_size,
        n_ants,
        q,
        xi,
        max_evaluations,
        target_cost,
        max_iterations,
        stagnation_limit,
        bounds_handling,
        max_tries,
    )?;
    let solution = py
        .allow_threads(|| acor::try_minimize(f, &bounds, &params, seed))
        .map_err(|e| value_error(e.to_string()))?;
    let out = PyDict::new(py);
    out.set_item("x", solution.x)?;
    out.set_item("f", solution.f)?;
    out.set_item("evaluations", solution.evaluations)?;
    out.set_item("iterations", solution.iterations)?;
    out.set_item("termination", termination_name(solution.termination))?;
    out.set_item("seed", solution.seed)?;
    Ok(out)
}

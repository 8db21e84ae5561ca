//! The outer loop as a resumable state machine: [`Study::start`], [`Study::step`] (one batch of outer
//! candidates, evaluated in parallel), [`Study::run`] / [`Study::resume`] with an observer, and
//! [`Study::finish`] (the optimum's inner search re-run with recording, before and after, binding).

use super::*;

impl Study {
    /// Starts a study: the outer optimizer seeded from `config.seed`, nothing evaluated yet.
    pub fn start(&self) -> Result<StudyState, SimError> {
        let bounds = self.outer_bounds();
        let params = self.config.outer.to_params();
        let outer = acor::Acor::new(&bounds, &params, self.config.seed)
            .map_err(|e| SimError::invalid("outer optimizer", e, "valid ACO_R settings"))?;
        Ok(StudyState {
            config: self.config.clone(),
            inputs: self.inputs_fingerprint(),
            outer,
            history: Vec::new(),
            convergence: Vec::new(),
            elapsed_s: 0.0,
        })
    }

    /// Checks that a saved state belongs to this study (same configuration).
    pub fn check_state(&self, state: &StudyState) -> Result<(), SimError> {
        if state.inputs != self.inputs_fingerprint() {
            return Err(SimError::invalid(
                "checkpoint",
                format!("a study of {}", state.inputs),
                format!("a checkpoint of this study: {}", self.inputs_fingerprint()),
            ));
        }
        if state.config != self.config {
            return Err(SimError::invalid(
                "checkpoint",
                "a study with another configuration",
                "a checkpoint written by the same configuration, cycle and seed",
            ));
        }
        Ok(())
    }

    /// Cycle and maps this study runs on, as text.
    pub fn inputs_fingerprint(&self) -> String {
        let cycles: Vec<String> = self
            .cycles
            .iter()
            .map(|c| {
                format!(
                    "{} ({} steps, {:.3} m, weight {:.4})",
                    c.cycle.name,
                    c.demand.steps.len(),
                    c.demand.distance_m,
                    c.weight
                )
            })
            .collect();
        format!(
            "cycles {}, engine map {}, motor map {}",
            cycles.join(" + "),
            self.engine_map.name,
            self.motor_map.name
        )
    }

    /// True when the outer search has finished.
    pub fn is_done(&self, state: &StudyState) -> bool {
        state.outer.termination().is_some()
    }

    /// Runs one outer iteration: asks for a batch, evaluates it in parallel (each with its inner search)
    /// and tells the costs. Returns the progress.
    pub fn step(&self, state: &mut StudyState) -> Result<Progress, SimError> {
        let started = Instant::now();
        if state.outer.termination().is_none() {
            let ants = state.outer.ask();
            let first = state.history.len();
            let evaluated = self.evaluate_batch(&state.history, first, &ants);
            let costs: Vec<f64> = evaluated.iter().map(|e| e.objective).collect();
            state.history.extend(evaluated);
            state
                .outer
                .tell(&costs)
                .map_err(|e| SimError::invalid("outer optimizer", e, "one cost per ant"))?;
            if let Some(rec) = state.outer.record() {
                state.convergence.push(ConvergencePoint {
                    iteration: rec.iteration,
                    evaluations: rec.evaluations,
                    best_objective: rec.best_cost,
                    archive_spread: rec.archive_spread,
                });
            }
        }
        state.elapsed_s += started.elapsed().as_secs_f64();
        let best = best_evaluation(&state.history);
        Ok(Progress {
            evaluations: state.history.len(),
            budget: self.config.outer.max_evaluations,
            best_objective: best.map_or(f64::INFINITY, |b| b.objective),
            best: best.map(|b| b.design),
        })
    }

    /// Runs the nested co-design. `observer` sees the progress after every outer iteration and may stop
    /// the run (the best design so far is then reported, marked interrupted).
    pub fn run<O>(&self, observer: O) -> Result<StudyResult, SimError>
    where
        O: FnMut(&Progress) -> ControlFlow<()>,
    {
        let mut state = self.start()?;
        self.resume(&mut state, observer)
    }

    /// Continues a study from `state` (fresh from [`Study::start`] or restored from a checkpoint) until
    /// the budget is spent or `observer` stops it.
    pub fn resume<O>(&self, state: &mut StudyState, mut observer: O) -> Result<StudyResult, SimError>
    where
        O: FnMut(&Progress) -> ControlFlow<()>,
    {
        self.check_state(state)?;
        let mut interrupted = false;
        while !self.is_done(state) {
            let progress = self.step(state)?;
            if observer(&progress).is_break() {
                interrupted = !self.is_done(state);
                break;
            }
        }
        self.finish(state, interrupted)
    }

    /// Turns a (finished or interrupted) state into the study result: re-runs the optimum's inner
    /// search with recording, simulates before and after, probes what binds.
    pub fn finish(&self, state: &StudyState, interrupted: bool) -> Result<StudyResult, SimError> {
        let started = Instant::now();
        let before = self.before()?;
        let termination = if interrupted {
            "interrupted by the user".to_string()
        } else {
            state
                .outer
                .termination()
                .map_or_else(|| "not finished".to_string(), |t| t.to_string())
        };
        let mut result = self.result(
            before,
            state.history.clone(),
            state.convergence.clone(),
            termination,
            interrupted,
        )?;
        result.elapsed_s = state.elapsed_s + started.elapsed().as_secs_f64();
        Ok(result)
    }

    pub(super) fn result(
        &self,
        before: Outcome,
        history: Vec<Evaluation>,
        convergence: Vec<ConvergencePoint>,
        termination: String,
        interrupted: bool,
    ) -> Result<StudyResult, SimError> {
        let Some(best) = best_evaluation(&history).cloned() else {
            return Err(SimError::invalid(
                "study",
                "no evaluation",
                "at least one outer evaluation",
            ));
        };
        // The optimum's control is tuned once more, with recording (and with the larger polish
        // budget when a vector is tuned); it replaces the outer loop's control only when better.
        let polish = self.config.control.is_vector();
        let rerun = self.optimize_control(
            best.design.design(),
            design_seed(
                self.config.seed,
                &[best.design.ice_kw, best.design.batt_kwh, best.design.em_kw],
            ),
            true,
            polish,
        )?;
        let (n_inner_rerun, inner_convergence) = (rerun.evaluations, rerun.points);
        let mut after = self.outcome(&best.design)?;
        if polish {
            let polished = self.outcome(&DesignPoint {
                tau_s: rerun.tau_s,
                control: rerun.control,
                ..best.design
            })?;
            if polished.all_ok >= after.all_ok && polished.objective <= after.objective {
                let better_fuel = polished.fuel_l_per_100km < after.fuel_l_per_100km;
                if better_fuel || polished.objective < after.objective {
                    after = polished;
                }
            }
        }
        let dp_reference = self.dp_reference(&after);
        let sequential = if self.config.sequential_baseline
            && self.config.controller.strategy == Strategy::Rule
            && !self.config.control.tune.is_empty()
        {
            Some(self.sequential()?)
        } else {
            None
        };
        let (binding_constraints, binding_sims) = self.binding(&after);
        let inner: usize = history.iter().map(|e| e.inner_evaluations).sum();
        let cached = history.iter().filter(|e| e.cached).count();
        let evaluations = Counters {
            outer: history.len(),
            cached,
            inner,
            // Inner simulations + one outcome per outer candidate + the before, the re-run of the
            // optimum's inner search, the after, and the binding probes.
            simulations: (inner + history.len() - cached
                + 1
                + n_inner_rerun
                + 1
                + polish as usize
                + binding_sims)
                * self.cycles.len()
                + sequential.as_ref().map_or(0, |s| s.simulations),
        };
        let pct = |b: f64, a: f64| if b != 0.0 { (b - a) / b * 100.0 } else { 0.0 };
        Ok(StudyResult {
            seed: self.config.seed,
            elapsed_s: 0.0,
            evaluations,
            objective: self.config.objective.kind,
            formulation: self.config.ems.formulation,
            controller: self.config.controller,
            control_tuned: self.config.control.tune.clone(),
            cycle: self
                .cycles
                .iter()
                .map(|c| c.cycle.name.clone())
                .collect::<Vec<_>>()
                .join(" + "),
            improvement_pct: Improvement {
                fuel: pct(before.fuel_l_per_100km, after.fuel_l_per_100km),
                cost: pct(before.cost_eur, after.cost_eur),
            },
            feasible_found: history.iter().any(|e| e.feasible),
            margins_before: constraint_margins(&before.summary, &self.config.constraints),
            margins_after: constraint_margins(&after.summary, &self.config.constraints),
            before,
            after,
            binding_constraints,
            dp_reference,
            sequential,
            termination,
            performance_requirements: self.config.performance,
            mass_model: self.config.mass.enabled,
            interrupted,
            convergence,
            inner_convergence,
            history,
        })
    }
}

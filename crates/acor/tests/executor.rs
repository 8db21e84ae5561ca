//! The executor: bit-identical to a hand-written ask/tell loop, stopped by an observer or by the
//! interruption flag, checkpoint → resume equal to an uninterrupted run, every generation and
//! every batch observed, the JSON-lines log, errors that leave the run resumable, and a solver
//! that wraps `Acor` with a history of its own (what a study does).

use std::convert::Infallible;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use acor::{Acor, AskTell, BoxError, Executor, ExecutorError, IterationRecord, Observer, Termination};
use serde::{Deserialize, Serialize};

fn params() -> acor::Params {
    acor::Params {
        n_ants: 3,
        q: 0.1,
        max_evaluations: 1_500,
        ..acor::Params::default()
    }
}

const BOUNDS: [(f64, f64); 4] = [(-3.0, 7.0); 4];

fn objective(x: &[f64]) -> f64 {
    acor::test_functions::ellipsoid(x)
}

fn costs(ants: &[Vec<f64>]) -> Vec<f64> {
    ants.iter().map(|x| objective(x)).collect()
}

fn evaluate(_: &Acor, ants: &[Vec<f64>]) -> Result<Vec<f64>, Infallible> {
    Ok(costs(ants))
}

/// Records every call it gets; stops at `stop_at` if given.
#[derive(Default)]
struct Recorder {
    generations: Vec<IterationRecord>,
    evaluated: usize,
    stop_at: Option<usize>,
}

impl Observer<Acor> for Recorder {
    fn on_batch(
        &mut self,
        _: &Acor,
        batch: &[Vec<f64>],
        values: &[f64],
    ) -> Result<ControlFlow<()>, BoxError> {
        assert_eq!(batch.len(), values.len());
        self.evaluated += values.len();
        Ok(ControlFlow::Continue(()))
    }

    fn on_generation(&mut self, _: &Acor, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        self.generations.push(record.clone());
        Ok(if self.stop_at == Some(record.iteration) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        })
    }
}

fn hand_written_loop(seed: u64) -> Acor {
    let mut opt = Acor::new(&BOUNDS, &params(), seed).unwrap();
    while opt.termination().is_none() {
        let ants = opt.ask();
        opt.tell(&costs(&ants)).unwrap();
    }
    opt
}

#[test]
fn executor_is_bit_identical_to_an_ask_tell_loop_and_to_the_drivers() {
    for seed in [1, 2, 3] {
        let reference = hand_written_loop(seed);
        let mut opt = Acor::new(&BOUNDS, &params(), seed).unwrap();
        let mut recorder = Recorder::default();
        let termination = Executor::new()
            .observe(&mut recorder)
            .run(&mut opt, evaluate)
            .unwrap();
        assert_eq!(termination, Termination::MaxEvaluations);
        assert_eq!(opt, reference, "seed {seed}");
        let bits = |o: &Acor| -> Vec<u64> {
            o.archive()
                .iter()
                .flat_map(|(x, c)| x.iter().chain([&c]).map(|v| v.to_bits()).collect::<Vec<_>>())
                .collect()
        };
        assert_eq!(bits(&opt), bits(&reference));
        let driven = Acor::new(&BOUNDS, &params(), seed).unwrap().run(objective);
        assert_eq!(opt.solution(termination), driven);
        assert_eq!(driven.f.to_bits(), reference.best().unwrap().1.to_bits());
    }
}

#[test]
fn observers_see_every_generation_and_every_evaluation() {
    let mut opt = Acor::new(&BOUNDS, &params(), 5).unwrap();
    let mut first = Recorder::default();
    let mut second = Recorder::default();
    Executor::new()
        .observe(&mut first)
        .observe(&mut second)
        .run(&mut opt, evaluate)
        .unwrap();
    let iterations: Vec<usize> = first.generations.iter().map(|r| r.iteration).collect();
    assert_eq!(iterations, (0..=opt.iterations()).collect::<Vec<_>>());
    assert_eq!(first.evaluated, opt.evaluations());
    assert_eq!(first.evaluated, 1_500);
    assert_eq!(first.generations, second.generations);
    assert_eq!(first.generations.last().unwrap(), &opt.record().unwrap());
}

#[test]
fn an_observer_stops_the_run_after_its_generation() {
    let mut opt = Acor::new(&BOUNDS, &params(), 6).unwrap();
    let mut recorder = Recorder {
        stop_at: Some(7),
        ..Recorder::default()
    };
    let termination = Executor::new()
        .observe(&mut recorder)
        .run(&mut opt, evaluate)
        .unwrap();
    assert_eq!(termination, Termination::StoppedByCaller);
    assert_eq!(opt.iterations(), 7);
    assert_eq!(opt.evaluations(), 50 + 7 * 3);
    assert!(!opt.is_waiting_for_costs());
}

/// Sets the flag after `at` generations, as a Ctrl-C handler would at any time.
struct Interrupter<'a> {
    flag: &'a AtomicBool,
    at: usize,
}

impl Observer<Acor> for Interrupter<'_> {
    fn on_generation(&mut self, _: &Acor, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        if record.iteration == self.at {
            self.flag.store(true, Ordering::SeqCst);
        }
        Ok(ControlFlow::Continue(()))
    }
}

#[test]
fn the_interruption_flag_stops_before_the_next_generation() {
    let flag = AtomicBool::new(false);
    let mut interrupter = Interrupter { flag: &flag, at: 12 };
    let mut opt = Acor::new(&BOUNDS, &params(), 7).unwrap();
    let termination = Executor::new()
        .observe(&mut interrupter)
        .stop_when(&flag)
        .run(&mut opt, evaluate)
        .unwrap();
    assert_eq!(termination, Termination::StoppedByCaller);
    assert_eq!(opt.iterations(), 12);
    // A flag already set stops a fresh run before its first batch.
    let mut fresh = Acor::new(&BOUNDS, &params(), 7).unwrap();
    let termination = Executor::new()
        .stop_when(&flag)
        .run(&mut fresh, evaluate)
        .unwrap();
    assert_eq!(termination, Termination::StoppedByCaller);
    assert_eq!(fresh.evaluations(), 0);
}

#[test]
fn checkpoint_then_resume_equals_an_uninterrupted_run() {
    let uninterrupted = hand_written_loop(8);
    let mut saves: Vec<(usize, Vec<u8>)> = Vec::new();
    let mut sink = |state: &Acor, iteration: usize| -> Result<(), BoxError> {
        saves.push((iteration, serde_json::to_vec(state)?));
        Ok(())
    };
    let mut opt = Acor::new(&BOUNDS, &params(), 8).unwrap();
    let flag = AtomicBool::new(false);
    let mut interrupter = Interrupter { flag: &flag, at: 95 };
    let termination = Executor::new()
        .observe(&mut interrupter)
        .checkpoint_every(20, &mut sink)
        .stop_when(&flag)
        .run(&mut opt, evaluate)
        .unwrap();
    assert_eq!(termination, Termination::StoppedByCaller);
    let iterations: Vec<usize> = saves.iter().map(|(i, _)| *i).collect();
    assert_eq!(iterations, vec![0, 20, 40, 60, 80, 95], "every 20th and the last");
    for (iteration, bytes) in &saves {
        let mut resumed: Acor = serde_json::from_slice(bytes).unwrap();
        assert_eq!(resumed.iterations(), *iteration);
        let termination = Executor::new().run(&mut resumed, evaluate).unwrap();
        assert_eq!(termination, Termination::MaxEvaluations);
        assert_eq!(resumed, uninterrupted, "resumed from iteration {iteration}");
    }
}

#[test]
fn the_json_lines_log_writes_one_record_per_generation() {
    let mut opt = Acor::new(&BOUNDS, &params(), 9).unwrap();
    let mut recorder = Recorder::default();
    let mut log = acor::JsonLinesLog::new(Vec::new());
    Executor::new()
        .observe(&mut recorder)
        .observe(&mut log)
        .run(&mut opt, evaluate)
        .unwrap();
    let text = String::from_utf8(log.into_inner()).unwrap();
    let parsed: Vec<IterationRecord> = text
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect();
    assert_eq!(parsed, recorder.generations);
}

#[test]
fn errors_stop_the_run_and_leave_it_resumable() {
    let uninterrupted = hand_written_loop(10);
    let mut opt = Acor::new(&BOUNDS, &params(), 10).unwrap();
    let mut calls = 0;
    let failing = Executor::new().run(&mut opt, |_, ants: &[Vec<f64>]| {
        calls += 1;
        if calls == 30 {
            Err("the cluster went away")
        } else {
            Ok(costs(ants))
        }
    });
    assert!(matches!(
        failing,
        Err(ExecutorError::Evaluation("the cluster went away"))
    ));
    assert!(opt.is_waiting_for_costs(), "the failed batch stays outstanding");
    assert_eq!(opt.iterations(), 28);
    let wrong = Executor::new().run(&mut opt, |_, _: &[Vec<f64>]| Ok::<_, Infallible>(vec![1.0]));
    assert!(matches!(
        wrong,
        Err(ExecutorError::Solver(acor::AcorError::CostCountMismatch {
            expected: 3,
            got: 1
        }))
    ));
    Executor::new().run(&mut opt, evaluate).unwrap();
    assert_eq!(opt, uninterrupted);

    let mut full_disk = |_: &Acor, _: usize| -> Result<(), BoxError> { Err("disk full".into()) };
    let mut opt = Acor::new(&BOUNDS, &params(), 10).unwrap();
    let err = Executor::new()
        .checkpoint_every(5, &mut full_disk)
        .run(&mut opt, evaluate)
        .unwrap_err();
    assert!(matches!(err, ExecutorError::Checkpoint { iteration: 0, .. }));
    assert_eq!(err.to_string(), "checkpoint after iteration 0: disk full");
}

/// A solver that wraps `Acor` and keeps every evaluation with a label, as a study keeps its
/// history; the evaluator reads that history (a cache).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct WithHistory {
    outer: Acor,
    history: Vec<(f64, String)>,
}

impl AskTell for WithHistory {
    type Value = (f64, String);
    type State = WithHistory;

    fn ask_batch(&mut self) {
        self.outer.ask_batch();
    }
    fn batch(&self) -> &[Vec<f64>] {
        self.outer.batch()
    }
    fn tell_batch(&mut self, values: Vec<(f64, String)>) -> Result<(), acor::AcorError> {
        let costs: Vec<f64> = values.iter().map(|(c, _)| *c).collect();
        self.outer.tell(&costs)?;
        self.history.extend(values);
        Ok(())
    }
    fn termination(&self) -> Option<Termination> {
        self.outer.termination()
    }
    fn record(&self) -> Option<IterationRecord> {
        self.outer.record()
    }
    fn state(&self) -> &WithHistory {
        self
    }
}

fn labelled(solver: &WithHistory, ants: &[Vec<f64>]) -> Result<Vec<(f64, String)>, Infallible> {
    let first = solver.history.len();
    Ok(ants
        .iter()
        .enumerate()
        .map(|(i, x)| (objective(x), format!("#{}", first + i)))
        .collect())
}

#[test]
fn a_solver_with_its_own_history_checkpoints_and_resumes() {
    let fresh = || WithHistory {
        outer: Acor::new(&BOUNDS, &params(), 11).unwrap(),
        history: Vec::new(),
    };
    let mut uninterrupted = fresh();
    Executor::new().run(&mut uninterrupted, labelled).unwrap();
    assert_eq!(uninterrupted.outer, hand_written_loop(11));
    assert_eq!(uninterrupted.history.len(), 1_500);
    assert_eq!(uninterrupted.history[1_499].1, "#1499");

    let mut saved = Vec::new();
    let mut sink = acor::JsonCheckpoint::new(|bytes: &[u8]| {
        saved = bytes.to_vec();
        Ok(())
    });
    let mut stopper = StopAt(40);
    let mut first = fresh();
    Executor::new()
        .observe(&mut stopper)
        .checkpoint_every(1_000, &mut sink)
        .run(&mut first, labelled)
        .unwrap();
    drop(sink);
    let mut resumed: WithHistory = serde_json::from_slice(&saved).unwrap();
    assert_eq!(resumed.outer.iterations(), 40);
    Executor::new().run(&mut resumed, labelled).unwrap();
    assert_eq!(resumed, uninterrupted);
}

struct StopAt(usize);

impl<S: AskTell> Observer<S> for StopAt {
    fn on_generation(&mut self, _: &S, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        Ok(if record.iteration == self.0 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        })
    }
}

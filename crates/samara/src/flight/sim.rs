//! The driver: `geometry → mass → aero` (the [`Seed`]), then
//! `dynamics → integrate → analysis`, in that fixed order.

use crate::config::{Config, IntegratorConfig, MethodKind};
use crate::error::{Error, Result};
use crate::flight::analysis::{Analyzer, Flight, Outcome, Summary};
use crate::flight::dynamics::{Dynamics, State};
use crate::flight::integrate::{self, Control, End, Failure, StepStats, Tolerances};
use crate::model::aero::StripDetail;
use crate::model::seed::Seed;
use std::time::Instant;

/// Receives the samples of a run as they are produced.
pub trait Observer {
    /// Called for every output sample (every `output_every`-th analysis
    /// sample, and the last one).
    fn sample(&mut self, _flight: &Flight) {}
    /// Called now and then with the current and the end time.
    fn progress(&mut self, _t: f64, _t_end: f64) {}
}

/// An observer that keeps nothing.
pub struct NoObserver;
impl Observer for NoObserver {}

/// Keeps every output sample in memory (for tests and small runs).
#[derive(Default)]
pub struct Collect(pub Vec<Flight>);
impl Observer for Collect {
    fn sample(&mut self, f: &Flight) {
        self.0.push(*f);
    }
}

/// Everything a run produced besides the streamed samples.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The judgement.
    pub summary: Summary,
    /// The last state reached (finite).
    pub final_state: State,
    /// Flight quantities at the last state.
    pub final_flight: Flight,
    /// What every strip sees at the last state.
    pub span: Vec<StripDetail>,
    /// Integrator work.
    pub stats: StepStats,
    /// Integration method used.
    pub method: MethodKind,
    /// Wall time of the integration and analysis [s].
    pub wall_s: f64,
}

/// Checks the integrator settings, naming the key of a bad value.
pub fn validate(cfg: &IntegratorConfig) -> Result<()> {
    let pos = |k: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(Error::invalid(k, v, "must be a finite number > 0"))
        }
    };
    pos("integrator.dt", cfg.dt)?;
    pos("integrator.t_end", cfg.t_end)?;
    pos("integrator.rtol", cfg.rtol)?;
    pos("integrator.atol", cfg.atol)?;
    let steps = grid_steps(cfg);
    if steps > cfg.max_steps as f64 {
        return Err(Error::invalid(
            "integrator.dt",
            cfg.dt,
            format!(
                "gives about {steps:.3e} steps to t_end = {}, more than integrator.max_steps = {} \
                 (raise integrator.max_steps if you mean it)",
                cfg.t_end, cfg.max_steps
            ),
        ));
    }
    if cfg.output_every == 0 {
        return Err(Error::invalid("integrator.output_every", 0, "must be >= 1"));
    }
    if cfg.max_steps == 0 {
        return Err(Error::invalid("integrator.max_steps", 0, "must be >= 1"));
    }
    Ok(())
}

/// Steps of the time grid `t_end / dt` (for the adaptive method, the
/// analysis samples; its own steps adapt).
pub fn grid_steps(cfg: &IntegratorConfig) -> f64 {
    (cfg.t_end / cfg.dt).ceil()
}

/// Samples a run streams to its observer: every `output_every`-th grid
/// point, plus the first and the last.
pub fn output_samples(cfg: &IntegratorConfig) -> f64 {
    (grid_steps(cfg) / cfg.output_every.max(1) as f64).floor() + 2.0
}

/// Simulates a seed from the configured initial state, streaming output
/// samples to `obs`.
pub fn simulate(seed: &Seed, cfg: &Config, obs: &mut dyn Observer) -> Result<RunResult> {
    validate(&cfg.integrator)?;
    let a = &cfg.analysis;
    if a.average_revolutions == 0 || a.judge_revolutions == 0 {
        return Err(Error::invalid(
            "analysis.average_revolutions",
            a.average_revolutions.min(a.judge_revolutions),
            "revolution counts must be >= 1",
        ));
    }
    for (k, v) in [
        ("analysis.min_revolutions", a.min_revolutions),
        ("analysis.lambda_min", a.lambda_min),
        ("analysis.beta_max_deg", a.beta_max_deg),
        ("analysis.steady_tol", a.steady_tol),
        ("analysis.amplitude_tol", a.amplitude_tol),
        ("analysis.tumble_time", a.tumble_time),
    ] {
        if !v.is_finite() || v < 0.0 {
            return Err(Error::invalid(k, v, "must be a finite number >= 0"));
        }
    }
    let state0 = State::initial(&cfg.initial)?;
    Ok(simulate_from(seed, cfg, state0, obs))
}

/// Simulates from a given initial state (settings assumed valid).
pub fn simulate_from(
    seed: &Seed,
    cfg: &Config,
    state0: State,
    obs: &mut dyn Observer,
) -> RunResult {
    let clock = Instant::now();
    let ic = &cfg.integrator;
    let sys = Dynamics::new(seed);
    let mut analyzer = Analyzer::new(seed, &cfg.analysis);
    let every = ic.output_every as u64;
    let progress_every = 1000u64;
    let mut k = 0u64;
    let mut last_flight: Option<Flight> = None;
    let mut last_written = u64::MAX;
    let tol = Tolerances {
        rtol: ic.rtol,
        atol: ic.atol,
    };
    let (end, last, stats) = integrate::run(
        &sys,
        ic.method,
        0.0,
        state0.to_vec(),
        ic.dt,
        ic.t_end,
        tol,
        |p| {
            let state = State::from_vec(&p.y);
            let (flight, stop) = analyzer.push(p.t, &state, &p.aux);
            if k % every == 0 {
                obs.sample(&flight);
                last_written = k;
            }
            if k % progress_every == 0 {
                obs.progress(p.t, ic.t_end);
            }
            last_flight = Some(flight);
            k += 1;
            if stop {
                Control::Stop
            } else {
                Control::Continue
            }
        },
    );
    let final_flight = last_flight.expect("the driver observes the initial point");
    if last_written != k - 1 {
        obs.sample(&final_flight);
    }
    obs.progress(final_flight.t, ic.t_end);
    let diverged_at = match end {
        End::Failed(Failure::NonFinite { t }) | End::Failed(Failure::StepTooSmall { t }) => Some(t),
        _ => None,
    };
    let summary = analyzer.finish(final_flight.t, diverged_at);
    let final_state = State::from_vec(&last.y);
    let mut span = Vec::with_capacity(seed.aero.strips.n);
    let u_body = final_state.rotation().transpose() * final_state.u_lab;
    seed.aero
        .loads_detailed(&u_body, &final_state.omega_body, &mut span);
    debug_assert!(summary.outcome != Outcome::Diverged || diverged_at.is_some());
    RunResult {
        summary,
        final_state,
        final_flight,
        span,
        stats,
        method: ic.method,
        wall_s: clock.elapsed().as_secs_f64(),
    }
}

/// Builds the seed and runs it: the whole pipeline from a configuration.
pub fn run(cfg: &Config, obs: &mut dyn Observer) -> Result<(Seed, RunResult)> {
    let seed = Seed::from_config(cfg)?;
    let result = simulate(&seed, cfg, obs)?;
    Ok((seed, result))
}

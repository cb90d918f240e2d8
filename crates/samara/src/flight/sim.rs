//! The driver: `geometry → mass → aero` (the [`Seed`]), then
//! `dynamics → integrate → analysis`, in that fixed order.

use crate::config::{Config, MethodKind};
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
    /// The induced inflow at the last state, when `aero.inflow` is on and
    /// the seed spins.
    pub inflow: Option<crate::model::terms::InflowState>,
    /// The ground contact, when the flight has a release height and
    /// reached the ground before `t_end`.
    pub landing: Option<Landing>,
    /// Integrator work.
    pub stats: StepStats,
    /// Integration method used.
    pub method: MethodKind,
    /// Wall time of the integration and analysis [s].
    pub wall_s: f64,
}

/// Where and when a flight reached the ground (MODEL §12.3), located
/// inside the last step by cubic Hermite interpolation of the position
/// with the velocities as slopes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Landing {
    /// Lab `x` of G at contact [c].
    pub x: f64,
    /// Lab `y` of G at contact [c].
    pub y: f64,
    /// Distance from the release point, `sqrt(x² + y²)` [c].
    pub distance: f64,
    /// Flight time [sqrt(c/g)].
    pub time: f64,
    /// Mean descent speed `H / time` [sqrt(g c)].
    pub mean_descent: f64,
}

/// Cubic Hermite interpolation on `[0, 1]` of a value going from `a` to `b`
/// with slopes `da`, `db` per unit of `s` (times already scaled by h).
fn hermite(a: f64, b: f64, da: f64, db: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * a
        + (s3 - 2.0 * s2 + s) * da
        + (-2.0 * s3 + 3.0 * s2) * b
        + (s3 - s2) * db
}

/// The ground contact between two states `h` apart in time, the first at
/// `t0`; `ground` is `z_lab` of the ground.
pub fn locate_landing(t0: f64, h: f64, a: &State, b: &State, ground: f64, height: f64) -> Landing {
    let z = |s: f64| hermite(a.x_lab.z, b.x_lab.z, h * a.u_lab.z, h * b.u_lab.z, s) - ground;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if z(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    let s = hi;
    let x = hermite(a.x_lab.x, b.x_lab.x, h * a.u_lab.x, h * b.u_lab.x, s);
    let y = hermite(a.x_lab.y, b.x_lab.y, h * a.u_lab.y, h * b.u_lab.y, s);
    let time = t0 + s * h;
    Landing {
        x,
        y,
        distance: x.hypot(y),
        time,
        mean_descent: height / time,
    }
}

/// Simulates a seed from the configured initial state, streaming output
/// samples to `obs`.
pub fn simulate(seed: &Seed, cfg: &Config, obs: &mut dyn Observer) -> Result<RunResult> {
    simulate_member(seed, cfg, 0, obs)
}

/// [`simulate`] as flight number `member` of an ensemble: the member
/// selects the turbulence stream and, with `release.random_attitude`, the
/// release attitude.
pub fn simulate_member(
    seed: &Seed,
    cfg: &Config,
    member: u64,
    obs: &mut dyn Observer,
) -> Result<RunResult> {
    let state0 = initial_state(cfg, member)?;
    Ok(fly(seed, cfg, state0, member, 1, obs))
}

/// What [`simulate_landing`] keeps of a flight: its outcome and its ground
/// contact.
#[derive(Debug, Clone)]
pub struct LandingRun {
    /// The outcome (MODEL §7.3).
    pub outcome: Outcome,
    /// Why, when it is not an autorotation.
    pub reason: Option<String>,
    /// The ground contact, when the flight reached the ground.
    pub landing: Option<Landing>,
    /// Integrator work.
    pub stats: StepStats,
}

/// The checked initial state of flight `member`.
fn initial_state(cfg: &Config, member: u64) -> Result<State> {
    cfg.integrator.validate()?;
    cfg.analysis.validate()?;
    let mut state0 = State::initial(&cfg.initial)?;
    if cfg.release.random_attitude {
        state0.q = crate::model::wind::random_attitude(cfg.wind.seed, member);
    }
    if let Some(why) = unbounded(&state0, 0.0) {
        // Name the key the user set: the full state, or the initial spin.
        let key = if cfg.initial.state.is_some() {
            "initial.state"
        } else {
            "initial.omega0"
        };
        return Err(Error::invalid(
            key,
            why.replace("grew without bound", "is beyond any flight"),
            format!(
                "a seed starts within |u| <= {MAX_SPEED}, |omega| <= {MAX_RATE} [non-dimensional]"
            ),
        ));
    }
    Ok(state0)
}

/// Spin periods of its equilibrium that a from-rest verdict flies at least
/// (MODEL §15.7): twice the analysis's three revolutions to call
/// autorotation and its five-revolution judged window, to settle in first.
pub const FROM_REST_PERIODS: f64 = 20.0;

/// The settings of a drop from rest that judges whether a seed reaches an
/// equilibrium spinning at `omega` [sqrt(g/c)]: `integrator.t_end` raised to
/// [`FROM_REST_PERIODS`] spin periods where it is shorter (no further than
/// `integrator.max_steps` allows), and the `t_end` it was raised from. The
/// thesis seed (a period of 1.8) keeps its 60; a seed in water spinning
/// ten times slower gets the revolutions it needs.
pub fn from_rest_config(cfg: &Config, omega: f64) -> (Config, Option<f64>) {
    let ic = &cfg.integrator;
    if !(omega.is_finite() && omega != 0.0) {
        return (cfg.clone(), None);
    }
    let want = FROM_REST_PERIODS * std::f64::consts::TAU / omega.abs();
    let most = ic.max_steps as f64 * ic.dt;
    let t_end = want.min(most);
    if !(t_end.is_finite() && t_end > ic.t_end) {
        return (cfg.clone(), None);
    }
    let mut out = cfg.clone();
    out.integrator.t_end = t_end;
    (out, Some(ic.t_end))
}

/// Time between two analysed samples of an ensemble's flight at the fast
/// accuracy [sqrt(c/g)]: only its outcome and its landing are kept, and a
/// sample this often still sees ten a revolution at the spin of the
/// thesis seed (a revolution in about 1.8).
pub const ENSEMBLE_ANALYSIS_SPACING: f64 = 0.16;

/// Steps of `dt` between two analysed samples `spacing` apart (at least 1).
pub fn analysis_stride(spacing: f64, dt: f64) -> u64 {
    ((spacing / dt).floor() as u64).max(1)
}

/// [`simulate_member`] for a flight of which only the outcome and the
/// landing are kept: the analysis sees every `stride`-th step (and the
/// last), and computes only what the outcome is judged on
/// ([`Analyzer::push_outcome`]); the landing and the runaway check see
/// every step. The outcome and the landing are those of
/// [`simulate_member`] with the same stride, bit for bit.
pub fn simulate_landing(seed: &Seed, cfg: &Config, member: u64, stride: u64) -> Result<LandingRun> {
    let state0 = initial_state(cfg, member)?;
    let f = fly_with(seed, cfg, state0, member, stride.max(1), None);
    let (outcome, reason) = f.analyzer.outcome(f.t_final, f.diverged);
    Ok(LandingRun {
        outcome,
        reason,
        landing: f.landing,
        stats: f.stats,
    })
}

/// Simulates from a given initial state (settings assumed valid).
pub fn simulate_from(
    seed: &Seed,
    cfg: &Config,
    state0: State,
    obs: &mut dyn Observer,
) -> RunResult {
    fly(seed, cfg, state0, 0, 1, obs)
}

/// A flight flown, before its judgement.
struct Flown<'a> {
    analyzer: Analyzer<'a>,
    /// The flight quantities of the last sample analysed (none when only
    /// the outcome is kept).
    last_flight: Option<Flight>,
    /// The last state reached (finite when every sample was analysed in
    /// full; only [`fly`] reads it).
    final_state: State,
    t_final: f64,
    diverged: Option<String>,
    landing: Option<Landing>,
    stats: StepStats,
    clock: Instant,
}

fn fly(
    seed: &Seed,
    cfg: &Config,
    state0: State,
    member: u64,
    stride: u64,
    obs: &mut dyn Observer,
) -> RunResult {
    let f = fly_with(seed, cfg, state0, member, stride, Some(obs));
    let final_flight = f
        .last_flight
        .expect("the driver observes the initial point");
    let is_diverged = f.diverged.is_some();
    let summary = f.analyzer.finish(f.t_final, f.diverged);
    let final_state = f.final_state;
    let mut span = Vec::with_capacity(seed.aero.strips.n);
    let r = final_state.rotation();
    let u_body = r.transpose() * final_state.u_lab;
    let down_body = r.transpose() * nalgebra::Vector3::z();
    let (_, inflow) =
        seed.aero
            .loads_detailed(&u_body, &final_state.omega_body, &down_body, &mut span);
    debug_assert!(summary.outcome != Outcome::Diverged || is_diverged);
    RunResult {
        summary,
        final_state,
        final_flight,
        span,
        inflow,
        landing: f.landing,
        stats: f.stats,
        method: cfg.integrator.method,
        wall_s: f.clock.elapsed().as_secs_f64(),
    }
}

/// Flies one flight; with an observer, every analysed sample's flight
/// quantities are computed and streamed to it, without one only what the
/// outcome needs ([`Analyzer::push_outcome`]).
fn fly_with<'a>(
    seed: &'a Seed,
    cfg: &Config,
    mut state0: State,
    member: u64,
    stride: u64,
    mut obs: Option<&mut dyn Observer>,
) -> Flown<'a> {
    let clock = Instant::now();
    let ic = &cfg.integrator;
    let height = cfg.release_height();
    let wind = crate::model::wind::Wind::of(cfg);
    let mut air =
        (!wind.is_still()).then(|| crate::flight::dynamics::Air::new(wind, height, member));
    // The initial velocity is relative to the air at the release point: a
    // seed let go moves with the air, so that in a uniform wind its flight
    // is the still-air flight carried along (MODEL §12.4).
    if let Some(a) = &mut air {
        a.prepare(0.0, 0.0, state0.x_lab.z, state0.u_lab.z);
        state0.u_lab += a.velocity(0.0, state0.x_lab.z);
    }
    let mut sys = match air {
        Some(a) => Dynamics::in_air(seed, a),
        None => Dynamics::new(seed),
    };
    // The ground is at z_lab = H below the release point.
    let ground = height.map(|h| state0.x_lab.z + h);
    let mut landing: Option<Landing> = None;
    let mut prev: Option<(f64, State)> = None;
    let mut analyzer = Analyzer::new(seed, &cfg.analysis);
    let every = ic.output_every as u64;
    let progress_every = 1000u64;
    let mut k = 0u64;
    let mut last_flight: Option<Flight> = None;
    let mut last_written = u64::MAX;
    let mut last_analysed = 0u64;
    let mut runaway: Option<(f64, String)> = None;
    let tol = Tolerances {
        rtol: ic.rtol,
        atol: ic.atol,
    };
    let late = (ic.late_dt > 0.0).then_some(integrate::LateStep {
        from: ic.late_from,
        dt: ic.late_dt,
    });
    let (end, last, stats) = integrate::run_late(
        &mut sys,
        ic.method,
        0.0,
        state0.to_vec(),
        ic.dt,
        late,
        ic.t_end,
        tol,
        |p| {
            let state = State::from_vec(&p.y);
            // The first point is always analysed, so a run has a last flight.
            if let Some(why) = unbounded(&state, p.t).filter(|_| k > 0) {
                // Not analysed and not written: a blown-up state is no result.
                runaway = Some((p.t, why));
                return Control::Stop;
            }
            let landed = match (ground, prev) {
                (Some(g), Some((t0, s0))) if state.x_lab.z >= g => {
                    let h = height.unwrap_or(0.0);
                    landing = Some(locate_landing(t0, p.t - t0, &s0, &state, g, h));
                    true
                }
                _ => false,
            };
            prev = Some((p.t, state));
            if !(landed || k.is_multiple_of(stride)) {
                k += 1;
                return Control::Continue;
            }
            let stop = match obs.as_deref_mut() {
                Some(obs) => {
                    // The air at the sample, as the evaluation there met it.
                    let (flight, stop) =
                        analyzer.push_in_air(p.t, &state, &p.aux.loads, &p.aux.air);
                    if (k / stride).is_multiple_of(every) {
                        obs.sample(&flight);
                        last_written = k;
                    }
                    if k.is_multiple_of(progress_every) {
                        obs.progress(p.t, ic.t_end);
                    }
                    last_flight = Some(flight);
                    stop
                }
                None => analyzer.push_outcome(p.t, &state),
            };
            // With a ground, a tumbling or steady seed still falls to it.
            let stop = landed || (stop && ground.is_none());
            last_analysed = k;
            k += 1;
            if stop {
                Control::Stop
            } else {
                Control::Continue
            }
        },
    );
    // The last point is always analysed (a thinned analysis skipped it).
    if runaway.is_none() && last_analysed != k - 1 {
        let state = State::from_vec(&last.y);
        if obs.is_some() {
            let (flight, _) = analyzer.push_in_air(last.t, &state, &last.aux.loads, &last.aux.air);
            last_flight = Some(flight);
        } else {
            analyzer.push_outcome(last.t, &state);
        }
        last_analysed = k - 1;
    }
    let t_final = match (&last_flight, obs) {
        (Some(f), Some(obs)) => {
            if last_written != last_analysed {
                obs.sample(f);
            }
            obs.progress(f.t, ic.t_end);
            f.t
        }
        _ => analyzer.last_time().unwrap_or(last.t),
    };
    let hint = divergence_hint(ic.method);
    let diverged = match (&runaway, end) {
        (Some((t, why)), _) => Some(format!("{why} at t = {t:.4} ({hint})")),
        (None, End::Failed(Failure::NonFinite { t })) => Some(format!(
            "the state became non-finite at t = {t:.4} ({hint})"
        )),
        (None, End::Failed(Failure::StepTooSmall { t })) => Some(format!(
            "the adaptive step shrank to nothing at t = {t:.4} ({hint})"
        )),
        _ => None,
    };
    // After a blow-up, the last state kept is the last one analysed.
    let final_state = match (&runaway, &last_flight) {
        (Some(_), Some(f)) => f.state,
        _ => State::from_vec(&last.y),
    };
    Flown {
        analyzer,
        last_flight,
        final_state,
        t_final,
        diverged,
        landing,
        stats,
        clock,
    }
}

/// Bounds no flight of a seed can reach; a state beyond one is a numerical
/// blow-up, classified `diverged`. Falling from rest, gravity alone gives
/// `|u| <= |u_0| + t` (in `sqrt(g c)`), and drag only slows the seed; a
/// seed spins at a few `sqrt(g/c)`; the integrated quaternion keeps unit
/// norm to the integrator's accuracy.
pub const MAX_SPEED: f64 = 1e3;
/// See [`MAX_SPEED`]; body rates [sqrt(g/c)].
pub const MAX_RATE: f64 = 1e4;
/// See [`MAX_SPEED`]; largest drift of the quaternion norm from 1.
pub const MAX_QUATERNION_DRIFT: f64 = 0.1;

/// What to try when a run with `method` diverged.
pub fn divergence_hint(method: MethodKind) -> &'static str {
    match method {
        MethodKind::Adaptive => "try smaller integrator.rtol and integrator.atol",
        _ => "try a smaller integrator.dt or integrator.method = \"adaptive\"",
    }
}

/// Why a state is beyond any physical flight (see [`MAX_SPEED`]).
pub fn unbounded(s: &State, t: f64) -> Option<String> {
    // Every step asks: the common answer from squares alone (NaN fails it).
    let qn2 = s.q.iter().map(|v| v * v).sum::<f64>();
    let drift = (1.0 - MAX_QUATERNION_DRIFT).powi(2)..=(1.0 + MAX_QUATERNION_DRIFT).powi(2);
    if s.u_lab.norm_squared() <= (MAX_SPEED + t).powi(2)
        && s.omega_body.norm_squared() <= MAX_RATE * MAX_RATE
        && drift.contains(&qn2)
        && (s.x_lab.x + s.x_lab.y + s.x_lab.z).is_finite()
    {
        return None;
    }
    let u = s.u_lab.norm();
    let w = s.omega_body.norm();
    let qn = s.q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(u.is_finite() && w.is_finite() && qn.is_finite() && s.x_lab.iter().all(|v| v.is_finite()))
    {
        Some("the state became non-finite".into())
    } else if u > MAX_SPEED + t {
        Some(format!("the speed grew without bound (|u| = {u:.3e})"))
    } else if w > MAX_RATE {
        Some(format!("the spin grew without bound (|omega| = {w:.3e})"))
    } else if (qn - 1.0).abs() > MAX_QUATERNION_DRIFT {
        Some(format!(
            "the attitude quaternion lost its unit norm (|q| = {qn:.3e})"
        ))
    } else {
        None
    }
}

/// Builds the seed and runs it: the whole pipeline from a configuration.
pub fn run(cfg: &Config, obs: &mut dyn Observer) -> Result<(Seed, RunResult)> {
    let seed = Seed::from_config(cfg)?;
    let result = simulate(&seed, cfg, obs)?;
    Ok((seed, result))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_from_rest_verdict_flies_twenty_spin_periods_when_t_end_is_shorter() {
        let cfg = Config::default();
        // The thesis seed (Ω = 3.54: 20 periods in 35.5) keeps its 60.
        let (same, raised) = from_rest_config(&cfg, 3.54054);
        assert_eq!((same.integrator.t_end, raised), (60.0, None));
        // A seed in water spinning at 0.314 gets 20 · 2π / 0.314.
        let (slow, raised) = from_rest_config(&cfg, -0.31421);
        let want = 20.0 * std::f64::consts::TAU / 0.31421;
        assert!((slow.integrator.t_end - want).abs() < 1e-9);
        assert_eq!(raised, Some(60.0));
        // No further than max_steps allows; no spin, no change.
        let mut few = cfg.clone();
        few.integrator.max_steps = 10_000;
        assert!((from_rest_config(&few, 0.31421).0.integrator.t_end - 100.0).abs() < 1e-9);
        assert_eq!(from_rest_config(&cfg, 0.0).1, None);
    }
}

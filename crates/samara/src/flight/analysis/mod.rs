//! Stage 6: flight quantities, steady averages and outcome (MODEL §7).
//!
//! The [`Analyzer`] consumes samples as the integrator produces them and
//! keeps only what the end-of-run judgement needs: the samples of the last
//! few revolutions (capped), so memory does not grow with `t_end`.

use crate::config::AnalysisConfig;
use crate::flight::dynamics::State;
use crate::model::aero::Loads;
use crate::model::seed::Seed;
use nalgebra::Vector3;
use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

mod results;
pub use results::*;
mod window;
use window::*;

/// The flight quantities at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Time [sqrt(c/g)].
    pub t: f64,
    /// The state.
    pub state: State,
    /// Descent speed `w_d = u_G · k_L` [sqrt(g c)].
    pub w_d: f64,
    /// Spin about the up-vertical `Ω = −(Q ω) · k_L` [sqrt(g/c)].
    pub omega: f64,
    /// `|ω|` [sqrt(g/c)].
    pub omega_abs: f64,
    /// Coning `β` [rad], positive with the tip above the root.
    pub beta: f64,
    /// Pitch `θ` [rad], positive nose up (TE below LE).
    pub theta: f64,
    /// Precession `ψ` [rad], unwrapped, increasing with `Ω > 0`.
    pub psi: f64,
    /// Tip speed ratio `λ = r_t Ω/w_d` (none while `w_d ≈ 0`).
    pub lambda: Option<f64>,
    /// Instantaneous centre of rotation relative to G, lab frame [c] (none
    /// without rotation).
    pub icr_lab: Option<Vector3<f64>>,
    /// Radius of gyration `R_g = |x_ICR|` [c].
    pub r_g: Option<f64>,
    /// Force coefficients `F/(½ w_d² S)` in B (none while `w_d ≈ 0`).
    pub cf: Option<Vector3<f64>>,
    /// Moment coefficients `M/(½ w_d² S c)` in B.
    pub cm: Option<Vector3<f64>>,
    /// Aerodynamic loads in B.
    pub loads: Loads,
    /// Wing-tip position in the lab frame [c].
    pub tip_lab: Vector3<f64>,
}

/// Unwraps the precession angle sample by sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct PsiUnwrap {
    last_raw: Option<f64>,
    value: f64,
}

impl PsiUnwrap {
    fn update(&mut self, raw: f64) -> f64 {
        match self.last_raw {
            None => self.value = raw,
            Some(prev) => {
                let mut d = raw - prev;
                if d > PI {
                    d -= TAU;
                } else if d <= -PI {
                    d += TAU;
                }
                self.value += d;
            }
        }
        self.last_raw = Some(raw);
        self.value
    }
}

impl Flight {
    /// The flight quantities of a state (MODEL §7.1).
    ///
    /// `wind_lab` is the air's velocity at the CG (zero in still air): the
    /// instantaneous centre of rotation is that of the motion relative to
    /// the air (MODEL §12), so a uniform wind changes no steady value.
    pub fn compute(
        seed: &Seed,
        t: f64,
        state: &State,
        loads: &Loads,
        wind_lab: &Vector3<f64>,
        psi: &mut PsiUnwrap,
    ) -> Flight {
        let r = state.rotation();
        // A rotor's coning, pitch and precession are wing 0's (MODEL §14).
        let wing = seed.geometry.rotor.reading_axes().map(|a| r * a);
        let (i_b, j_b, k_b) = match &wing {
            Some(m) => (m.column(0), m.column(1), m.column(2)),
            None => (r.column(0), r.column(1), r.column(2)),
        };
        let omega_lab = r * state.omega_body;
        let w_d = state.u_lab.z;
        let omega = -omega_lab.z;
        let beta = (-j_b.z).clamp(-1.0, 1.0).asin();
        // e_⊥ ∝ k_L × j_B = (−j_y, j_x, 0); atan2 needs no normalisation.
        let (ex, ey) = (-j_b.y, j_b.x);
        let theta = (ex * k_b.x + ey * k_b.y).atan2(ex * i_b.x + ey * i_b.y);
        let psi = psi.update((-j_b.y).atan2(j_b.x));
        let lambda = (w_d.abs() > 1e-9).then(|| seed.tip_radius * omega / w_d);
        let om2 = omega_lab.norm_squared();
        let u_air = state.u_lab - wind_lab;
        let icr_lab = (om2 > 1e-18).then(|| omega_lab.cross(&u_air) / om2);
        let qs = 0.5 * w_d * w_d * seed.ref_area;
        let (cf, cm) = if qs > 1e-12 {
            (Some(loads.force / qs), Some(loads.moment / qs))
        } else {
            (None, None)
        };
        let tip = seed.geometry.tip();
        let tip_lab = state.x_lab
            + r * if wing.is_some() {
                seed.geometry.rotor.tip_from_cg(tip, &seed.mass.cg_c)
            } else {
                Vector3::new(tip.0, tip.1, 0.0) - seed.mass.cg_c
            };
        Flight {
            t,
            state: *state,
            w_d,
            omega,
            omega_abs: state.omega_body.norm(),
            beta,
            theta,
            psi,
            lambda,
            r_g: icr_lab.map(|v| v.norm()),
            icr_lab,
            cf,
            cm,
            loads: *loads,
            tip_lab,
        }
    }
}

// Layout of a retained sample.
const T: usize = 0;
const PSI: usize = 1;
const WD: usize = 2;
const OM: usize = 3;
const OMABS: usize = 4;
const BETA: usize = 5;
const THETA: usize = 6;
const LAMBDA: usize = 7;
const RG: usize = 8;
const CF: usize = 9;
const CM: usize = 12;
const NK: usize = 15;
type Kept = [f64; NK];

/// Most samples kept (older ones are dropped; only a non-spinning seed over
/// a very long run reaches it).
pub const MAX_KEPT: usize = 1 << 18;

/// The coning limit of tumbling for a seed whose upright reading of `β`
/// is its own dihedral `dihedral` [rad] (MODEL §15.7): `analysis.beta_max_deg`
/// of the 90° between the horizontal and the vertical, taken out of the
/// room the dihedral leaves, `δ + β_max (90° − δ)/90°` — the key itself
/// for a flat rotor and a single wing (bit for bit), 76.7° for a dihedral
/// of 10°, 85° for 60°: a rotor steeply coned by construction is not
/// called tumbling when it flies upright.
pub fn coning_limit_deg(beta_max_deg: f64, dihedral: f64) -> f64 {
    let d = dihedral.to_degrees().abs().min(90.0);
    if d == 0.0 {
        beta_max_deg
    } else {
        d + beta_max_deg * (90.0 - d) / 90.0
    }
}

/// Streaming judge of a run.
#[derive(Debug, Clone)]
pub struct Analyzer<'a> {
    seed: &'a Seed,
    /// The settings, with `beta_max_deg` the seed's own coning limit
    /// ([`coning_limit_deg`]).
    cfg: AnalysisConfig,
    psi: PsiUnwrap,
    buf: VecDeque<Kept>,
    psi0: Option<f64>,
    t0: f64,
    revs_seen: i64,
    tumble_since: Option<f64>,
    stop: Option<String>,
}

impl<'a> Analyzer<'a> {
    /// A judge for `seed` with the given settings.
    pub fn new(seed: &'a Seed, cfg: &AnalysisConfig) -> Self {
        let mut cfg = cfg.clone();
        cfg.beta_max_deg = coning_limit_deg(cfg.beta_max_deg, seed.geometry.rotor.dihedral);
        Analyzer {
            seed,
            cfg,
            psi: PsiUnwrap::default(),
            buf: VecDeque::new(),
            psi0: None,
            t0: 0.0,
            revs_seen: 0,
            tumble_since: None,
            stop: None,
        }
    }

    /// Takes one sample; returns its flight quantities and whether the run
    /// should stop early (tumbling for certain, or steady when asked).
    pub fn push(&mut self, t: f64, state: &State, loads: &Loads) -> (Flight, bool) {
        self.push_in_air(t, state, loads, &Vector3::zeros())
    }

    /// [`Analyzer::push`] for a seed in moving air, `wind_lab` the air's
    /// velocity at its CG.
    pub fn push_in_air(
        &mut self,
        t: f64,
        state: &State,
        loads: &Loads,
        wind_lab: &Vector3<f64>,
    ) -> (Flight, bool) {
        let f = Flight::compute(self.seed, t, state, loads, wind_lab, &mut self.psi);
        let nan = f64::NAN;
        let mut k: Kept = [nan; NK];
        k[T] = t;
        k[PSI] = f.psi;
        k[WD] = f.w_d;
        k[OM] = f.omega;
        k[OMABS] = f.omega_abs;
        k[BETA] = f.beta;
        k[THETA] = f.theta;
        k[LAMBDA] = f.lambda.unwrap_or(nan);
        k[RG] = f.r_g.unwrap_or(nan);
        for i in 0..3 {
            k[CF + i] = f.cf.map_or(nan, |v| v[i]);
            k[CM + i] = f.cm.map_or(nan, |v| v[i]);
        }
        let stop = self.keep(k);
        (f, stop)
    }

    /// Takes one sample of a flight of which only the outcome is kept
    /// (an ensemble's): the quantities the outcome is judged on (MODEL
    /// §7.3: `ψ`, `β`, `w_d`, `Ω`, `λ`), each computed as
    /// [`Flight::compute`] computes it, so the outcome is the same bit for
    /// bit; the others (pitch, `R_g`, coefficients, `|ω|`) are not
    /// computed, and [`Analyzer::finish`] gives only [`Outcome`] and
    /// reason a meaning ([`Analyzer::outcome`]). Returns whether the run
    /// should stop early.
    pub fn push_outcome(&mut self, t: f64, state: &State) -> bool {
        let r = state.rotation();
        let wing = self.seed.geometry.rotor.reading_axes().map(|a| r * a);
        let j_b = match &wing {
            Some(m) => m.column(1).into_owned(),
            None => r.column(1).into_owned(),
        };
        let w_d = state.u_lab.z;
        let omega = -(r * state.omega_body).z;
        let nan = f64::NAN;
        let mut k: Kept = [nan; NK];
        k[T] = t;
        k[PSI] = self.psi.update((-j_b.y).atan2(j_b.x));
        k[WD] = w_d;
        k[OM] = omega;
        k[BETA] = (-j_b.z).clamp(-1.0, 1.0).asin();
        if w_d.abs() > 1e-9 {
            k[LAMBDA] = self.seed.tip_radius * omega / w_d;
        }
        self.keep(k)
    }

    /// The outcome of a run analysed by [`Analyzer::push_outcome`], and why.
    pub fn outcome(&self, t_final: f64, diverged: Option<String>) -> (Outcome, Option<String>) {
        let s = self.finish(t_final, diverged);
        (s.outcome, s.reason)
    }

    /// Keeps one sample and judges whether to stop.
    fn keep(&mut self, k: Kept) -> bool {
        let t = k[T];
        let f_psi = k[PSI];
        let f_beta = k[BETA];
        if self.psi0.is_none() {
            self.psi0 = Some(f_psi);
            self.t0 = t;
        }
        self.buf.push_back(k);
        let keep = TAU
            * (self
                .cfg
                .judge_revolutions
                .max(2 * self.cfg.average_revolutions.max(1))
                + 1) as f64;
        while self.buf.len() > 2
            && ((f_psi - self.buf[1][PSI]).abs() >= keep || self.buf.len() > MAX_KEPT)
        {
            self.buf.pop_front();
        }
        let mut stop = false;
        if self.cfg.stop_when_tumbling {
            if f_beta.abs().to_degrees() > self.cfg.beta_max_deg {
                let since = *self.tumble_since.get_or_insert(t);
                if t - since >= self.cfg.tumble_time {
                    self.stop = Some(format!(
                        "tumbling since t = {since:.2} (|beta| > {} deg for {} time units)",
                        self.cfg.beta_max_deg, self.cfg.tumble_time
                    ));
                    stop = true;
                }
            } else {
                self.tumble_since = None;
            }
        }
        let revs = ((f_psi - self.psi0.unwrap_or(f_psi)) / TAU).floor() as i64;
        if revs > self.revs_seen {
            self.revs_seen = revs;
            if self.cfg.stop_when_steady && !stop {
                let s = self.judge(t, false);
                if s.outcome == Outcome::Autorotating
                    && s.regime == Some(Regime::Steady)
                    && s.revolutions >= self.cfg.judge_revolutions as f64
                {
                    self.stop = Some(format!("steady at t = {t:.2}"));
                    stop = true;
                }
            }
        }
        stop
    }

    /// The time of the last sample taken.
    pub fn last_time(&self) -> Option<f64> {
        self.buf.back().map(|k| k[T])
    }

    /// Number of samples currently retained (bounded, independent of the
    /// length of the run).
    pub fn retained(&self) -> usize {
        self.buf.len()
    }

    /// The judgement at the end of the run; `diverged` is why the run was
    /// cut short as diverged, when it was.
    pub fn finish(&self, t_final: f64, diverged: Option<String>) -> Summary {
        if let Some(why) = diverged {
            return Summary {
                outcome: Outcome::Diverged,
                reason: Some(why),
                regime: None,
                t_final,
                revolutions: self.revolutions(),
                steady: None,
                window: None,
                early_stop: self.stop.clone(),
            };
        }
        let mut s = self.judge(t_final, true);
        s.early_stop = self.stop.clone();
        s
    }

    fn revolutions(&self) -> f64 {
        match (self.buf.back(), self.psi0) {
            (Some(last), Some(p0)) => (last[PSI] - p0) / TAU,
            _ => 0.0,
        }
    }

    /// Classifies the run as it stands (MODEL §7.3).
    fn judge(&self, t_final: f64, with_reason: bool) -> Summary {
        let cfg = &self.cfg;
        let revolutions = self.revolutions();
        let empty = Summary {
            outcome: Outcome::NotAutorotating,
            reason: Some("no samples".into()),
            regime: None,
            t_final,
            revolutions,
            steady: None,
            window: None,
            early_stop: None,
        };
        if self.buf.len() < 2 {
            return empty;
        }
        let buf = &self.buf;
        let start = by_psi(buf, TAU * cfg.judge_revolutions as f64).unwrap_or_else(|| {
            let t_first = self.t0;
            let t_last = buf[buf.len() - 1][T];
            by_time(buf, t_first + 0.75 * (t_last - t_first))
        });
        let window = self.window(start);
        let beta_bad = window.max_abs_beta_deg >= cfg.beta_max_deg;
        let lambda_bad = window.min_lambda.is_none_or(|l| l <= cfg.lambda_min);
        let few = revolutions < cfg.min_revolutions;
        if beta_bad || lambda_bad || few {
            let reason = if !with_reason {
                None
            } else if beta_bad {
                Some(format!(
                    "tumbling: |beta| reached {:.1} deg (limit {} deg) in the judged window t = {:.2}..{:.2}",
                    window.max_abs_beta_deg, cfg.beta_max_deg, window.t_start, window.t_end
                ))
            } else if lambda_bad {
                Some(match window.min_lambda {
                    Some(l) => format!(
                        "spin lost: tip speed ratio fell to {l:.3} (limit {}) in the judged window t = {:.2}..{:.2}",
                        cfg.lambda_min, window.t_start, window.t_end
                    ),
                    None => format!(
                        "spin lost: no descent to define the tip speed ratio in the judged window t = {:.2}..{:.2}",
                        window.t_start, window.t_end
                    ),
                })
            } else {
                Some(format!(
                    "too few revolutions: {revolutions:.2} by t = {t_final:.2} (need {})",
                    cfg.min_revolutions
                ))
            };
            return Summary {
                outcome: Outcome::NotAutorotating,
                reason,
                regime: None,
                window: Some(window),
                ..empty
            };
        }
        let k = cfg.average_revolutions.max(1);
        let avg_start = by_psi(buf, TAU * k as f64).unwrap_or(start);
        let mean = self.means(avg_start, buf.len());
        // The last two single-revolution averages.
        let last = by_psi(buf, TAU);
        let prev = by_psi(buf, 2.0 * TAU);
        let (dw, dom) = match (last, prev) {
            (Some(a), Some(b)) => {
                let ma = self.means(a, buf.len());
                let mb = self.means_between(b, a);
                (rel(ma.w_d, mb.w_d), rel(ma.omega, mb.omega))
            }
            _ => (f64::INFINITY, f64::INFINITY),
        };
        // Relative peak-to-peak over the last revolution.
        let (aw, aom) = match last {
            Some(a) => {
                let p2p = |k: usize| {
                    let first = at(buf, a, k);
                    let (lo, hi) = (a.0 + 1..buf.len())
                        .map(|i| buf[i][k])
                        .fold((first, first), |(l, h), v| (l.min(v), h.max(v)));
                    hi - lo
                };
                (
                    p2p(WD) / mean.w_d.abs().max(1e-12),
                    p2p(OM) / mean.omega.abs().max(1e-12),
                )
            }
            None => (f64::INFINITY, f64::INFINITY),
        };
        let regime = if dw < cfg.steady_tol
            && dom < cfg.steady_tol
            && aw < cfg.amplitude_tol
            && aom < cfg.amplitude_tol
        {
            Regime::Steady
        } else {
            Regime::Oscillating
        };
        Summary {
            outcome: Outcome::Autorotating,
            reason: None,
            regime: Some(regime),
            t_final,
            revolutions,
            steady: Some(Steady {
                w_d: mean.w_d,
                omega: mean.omega,
                lambda: mean.lambda,
                beta_deg: mean.beta_deg,
                theta_deg: mean.theta_deg,
                r_gyration: mean.r_gyration,
                revolutions,
                averaged_revolutions: k,
                t_start: at(buf, avg_start, T),
                t_end: buf[buf.len() - 1][T],
                omega_abs: mean.omega_abs,
                cf: mean.cf,
                cm: mean.cm,
                w_d_change: dw,
                omega_change: dom,
            }),
            window: Some(window),
            early_stop: None,
        }
    }

    fn window(&self, start: Start) -> Window {
        let buf = &self.buf;
        let end = buf.len();
        let mean = self.means(start, end);
        let range = |k: usize, scale: f64| {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            let first = at(buf, start, k);
            for v in std::iter::once(first).chain((start.0 + 1..end).map(|i| buf[i][k])) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
            (lo * scale, hi * scale)
        };
        let deg = 180.0 / PI;
        let (wl, wh) = range(WD, 1.0);
        let (ol, oh) = range(OM, 1.0);
        let (bl, bh) = range(BETA, deg);
        let (tl, th) = range(THETA, deg);
        let (ll, _) = range(LAMBDA, 1.0);
        Window {
            t_start: at(buf, start, T),
            t_end: buf[end - 1][T],
            revolutions: (buf[end - 1][PSI] - at(buf, start, PSI)) / TAU,
            mean,
            amplitude: Amplitude {
                w_d: wh - wl,
                omega: oh - ol,
                beta_deg: bh - bl,
                theta_deg: th - tl,
            },
            // NaN (undefined λ) anywhere makes min NaN-free f64::min skip it;
            // check explicitly so undefined counts as failing.
            min_lambda: if window_has_nan(buf, start, LAMBDA) {
                None
            } else {
                Some(ll)
            },
            max_abs_beta_deg: bl.abs().max(bh.abs()),
        }
    }

    fn means(&self, start: Start, end: usize) -> Means {
        self.means_range(start, (end - 1, 0.0))
    }

    fn means_between(&self, a: Start, b: Start) -> Means {
        self.means_range(a, b)
    }

    /// Trapezoidal means from the interpolated point `a` to `b`.
    fn means_range(&self, a: Start, b: Start) -> Means {
        let buf = &self.buf;
        let avg = |k: usize| trapezoid_mean(buf, a, b, k);
        let deg = 180.0 / PI;
        let (w_d, omega) = (avg(WD), avg(OM));
        let opt = |v: f64| v.is_finite().then_some(v);
        Means {
            w_d,
            omega,
            lambda: self.seed.tip_radius * omega / w_d,
            beta_deg: avg(BETA) * deg,
            theta_deg: avg(THETA) * deg,
            r_gyration: opt(avg(RG)),
            omega_abs: avg(OMABS),
            cf: [opt(avg(CF)), opt(avg(CF + 1)), opt(avg(CF + 2))],
            cm: [opt(avg(CM)), opt(avg(CM + 1)), opt(avg(CM + 2))],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn buf_of(samples: &[(f64, f64, f64)]) -> VecDeque<Kept> {
        samples
            .iter()
            .map(|&(t, psi, v)| {
                let mut k = [0.0; NK];
                k[T] = t;
                k[PSI] = psi;
                k[WD] = v;
                k
            })
            .collect()
    }

    #[test]
    fn trapezoid_mean_of_a_linear_signal_is_exact() {
        let s: Vec<(f64, f64, f64)> = (0..=100)
            .map(|i| (i as f64 * 0.1, i as f64 * 0.1, 2.0 * i as f64 * 0.1))
            .collect();
        let b = buf_of(&s);
        let a = by_time(&b, 2.55);
        let e = (b.len() - 1, 0.0);
        let m = trapezoid_mean(&b, a, e, WD);
        assert!((m - (2.55 + 10.0)).abs() < 1e-12, "{m}");
        // Window by ψ: the latest time ψ was 3 below its final value (10).
        let p = by_psi(&b, 3.0).unwrap();
        assert!((at(&b, p, T) - 7.0).abs() < 1e-12);
    }

    #[test]
    fn memory_does_not_grow_with_the_run() {
        let seed = Seed::from_config(&crate::config::Config::default()).unwrap();
        for spin in [3.5, -3.5] {
            let mut an = Analyzer::new(&seed, &AnalysisConfig::default());
            let dt = 0.01;
            let mut most = 0;
            for k in 0..200_000 {
                let t = k as f64 * dt;
                // Flat seed spinning about the vertical while it descends:
                // q = (rotation by Ω t about the up vertical) ⊗ (π about y).
                let h = 0.5 * spin * t;
                let state = State {
                    x_lab: Vector3::new(0.0, 0.0, 2.8 * t),
                    u_lab: Vector3::new(0.0, 0.0, 2.8),
                    q: [0.0, h.sin(), h.cos(), 0.0],
                    omega_body: Vector3::new(0.0, 0.0, spin),
                };
                let (f, _) = an.push(t, &state, &Loads::default());
                assert!((f.omega - spin).abs() < 1e-9);
                most = most.max(an.retained());
            }
            // Six revolutions of samples at most, whatever the length of the run.
            let per_rev = (TAU / spin.abs() / dt).ceil() as usize;
            assert!(most <= 6 * per_rev + 2, "{most} samples retained");
            let s = an.finish(2000.0, None);
            if spin > 0.0 {
                assert_eq!(s.outcome, Outcome::Autorotating);
                assert!((s.steady.unwrap().omega - spin).abs() < 1e-9);
            } else {
                assert_eq!(s.outcome, Outcome::NotAutorotating);
            }
        }
    }

    #[test]
    fn psi_unwraps_through_the_cut() {
        let mut u = PsiUnwrap::default();
        let mut last = 0.0;
        for k in 0..1000 {
            let a = k as f64 * 0.05;
            last = u.update((a.sin()).atan2(a.cos()));
        }
        assert!((last - 999.0 * 0.05).abs() < 1e-9);
    }
}

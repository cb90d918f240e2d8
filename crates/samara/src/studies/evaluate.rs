//! What one grid point of a sweep computes: the standard evaluator
//! simulates the point and reports the flight, the mass properties and the
//! outcome; with `steady`, also the equilibrium and its stability.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::sim::{simulate, NoObserver};
use crate::model::seed::Seed;
use crate::studies::engine::Evaluator;
use crate::table::{fmt_f64, fmt_opt};

/// The standard evaluator: simulate the point and report the flight, the
/// mass properties and the outcome; with `steady`, also the equilibrium
/// found from the point's end state and its stability.
#[derive(Debug, Clone, Copy, Default)]
pub struct Simulate {
    /// Add the steady-solver columns ([`STEADY_COLUMNS`]).
    pub steady: bool,
}

/// Columns added by `--steady`.
pub const STEADY_COLUMNS: &[&str] = &[
    "eq_status",
    "eq_w_d",
    "eq_omega",
    "eq_lambda",
    "eq_beta_deg",
    "eq_theta_deg",
    "eq_residual",
    "eq_stable",
    "eq_lead_re",
    "eq_lead_im",
];

/// The steady-solver cells of a point: Newton from the end state of its
/// simulation, then from the default guess.
pub fn steady_cells(seed: &Seed, end: Option<&crate::flight::dynamics::State>) -> Vec<String> {
    use crate::stability::steady;
    let opts = steady::Newton::default();
    let first = end.map(|s| steady::solve(seed, &steady::x_of_state(s), &opts));
    let eq = match first {
        Some(Ok(eq)) => Ok(eq),
        _ => steady::solve(seed, &steady::default_guess(), &opts),
    };
    match eq {
        Ok(eq) => {
            let q = eq.quantities(seed);
            let st = steady::stability(seed, &eq);
            let lead = st
                .eigenvalues
                .first()
                .copied()
                .unwrap_or([f64::NAN, f64::NAN]);
            vec![
                "converged".into(),
                fmt_f64(q.w_d),
                fmt_f64(q.omega),
                fmt_f64(q.lambda),
                fmt_f64(q.beta_deg),
                fmt_f64(q.theta_deg),
                fmt_f64(eq.residual),
                st.stable.to_string(),
                fmt_f64(lead[0]),
                fmt_f64(lead[1]),
            ]
        }
        Err(e) => {
            let mut v = vec![format!("not found: {e}")];
            v.extend((1..STEADY_COLUMNS.len()).map(|_| String::new()));
            v
        }
    }
}

/// Columns of [`Simulate`].
pub const SIM_COLUMNS: &[&str] = &[
    "outcome",
    "regime",
    "reason",
    "w_d",
    "omega",
    "lambda",
    "beta_deg",
    "theta_deg",
    "r_gyration",
    "revolutions",
    "t_final",
    "cf_x",
    "cf_y",
    "cf_z",
    "cm_x",
    "cm_y",
    "cm_z",
    "cg_x",
    "cg_y",
    "ixx_c",
    "iyy_c",
    "izz_c",
    "ixy_c",
    "ixz_c",
    "iyz_c",
    "ixx_b",
    "iyy_b",
    "izz_b",
    "ixy_b",
    "ixz_b",
    "iyz_b",
    "I_px",
    "I_py",
    "I_pz",
    "gamma_deg",
    "norberg",
    "m_total",
    "m_rod",
    // The length-free groups and SI of the steady flight (MODEL §11.2,
    // §13.5): SI only when the case has [units] (a measured seed always).
    "w_d_omega",
    "descent_factor",
    "w_m_s",
    "omega_rad_s",
];

impl Simulate {
    /// The cells of one point, given its seed and configuration.
    pub fn row(&self, cfg: &Config, seed: &Seed) -> Vec<String> {
        let mut out = Vec::with_capacity(SIM_COLUMNS.len() + STEADY_COLUMNS.len());
        let mut end_state = None;
        let mut steady_wo = None;
        match simulate(seed, cfg, &mut NoObserver) {
            Err(e) => {
                out.push("invalid".into());
                out.push(String::new());
                out.push(e.to_string());
                out.extend((0..14).map(|_| String::new()));
            }
            Ok(r) => {
                end_state = Some(r.final_state);
                let s = &r.summary;
                out.push(s.outcome.as_str().into());
                out.push(s.regime.map_or("", |g| g.as_str()).into());
                out.push(s.reason.clone().unwrap_or_default());
                match (&s.steady, s.outcome == Outcome::Autorotating) {
                    (Some(st), true) => {
                        steady_wo = Some((st.w_d, st.omega));
                        for v in [st.w_d, st.omega, st.lambda, st.beta_deg, st.theta_deg] {
                            out.push(fmt_f64(v));
                        }
                        out.push(fmt_opt(st.r_gyration));
                        out.push(fmt_f64(s.revolutions));
                        out.push(fmt_f64(s.t_final));
                        out.extend(st.cf.iter().map(|&v| fmt_opt(v)));
                        out.extend(st.cm.iter().map(|&v| fmt_opt(v)));
                    }
                    _ => {
                        out.extend((0..6).map(|_| String::new()));
                        out.push(fmt_f64(s.revolutions));
                        out.push(fmt_f64(s.t_final));
                        out.extend((0..6).map(|_| String::new()));
                    }
                }
            }
        }
        let m = &seed.mass;
        out.push(fmt_f64(m.cg_c.x));
        out.push(fmt_f64(m.cg_c.y));
        for t in [&m.inertia_c, &m.inertia_b] {
            for (i, j) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
                out.push(fmt_f64(t[(i, j)]));
            }
        }
        out.push(fmt_f64(m.principal.i_px));
        out.push(fmt_f64(m.principal.i_py));
        out.push(fmt_f64(m.principal.i_pz));
        out.push(fmt_f64(m.principal.gamma_deg));
        out.push(fmt_f64(m.cg_c.x + seed.geometry.r_n));
        out.push(fmt_f64(m.m_total));
        out.push(fmt_f64(m.m_rod));
        let si = cfg.units.as_ref();
        match steady_wo {
            Some((w, o)) => {
                out.push(fmt_f64(w * o));
                out.push(fmt_f64(seed.descent_factor(w)));
                out.push(fmt_opt(si.map(|u| w * u.velocity_m_s())));
                out.push(fmt_opt(si.map(|u| o * u.rate_rad_s())));
            }
            None => out.extend((0..4).map(|_| String::new())),
        }
        if self.steady {
            out.extend(steady_cells(seed, end_state.as_ref()));
        }
        out
    }

    /// The cells of a point that has no valid configuration or seed.
    pub fn invalid(&self, e: &Error) -> Vec<String> {
        let mut out = vec!["invalid".to_string(), String::new(), e.to_string()];
        let n = SIM_COLUMNS.len() + if self.steady { STEADY_COLUMNS.len() } else { 0 };
        out.extend((3..n).map(|_| String::new()));
        out
    }
}

impl Evaluator for Simulate {
    fn name(&self) -> String {
        if self.steady {
            "simulate+steady"
        } else {
            "simulate"
        }
        .into()
    }
    fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = SIM_COLUMNS.iter().map(|s| s.to_string()).collect();
        if self.steady {
            c.extend(STEADY_COLUMNS.iter().map(|s| s.to_string()));
        }
        c
    }
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String> {
        match cfg.and_then(|c| Seed::from_config(&c).map(|s| (c, s))) {
            Ok((c, s)) => self.row(&c, &s),
            Err(e) => self.invalid(&e),
        }
    }
}

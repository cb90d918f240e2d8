//! `summary.json` of a run: the steady values beside the thesis's, the SI
//! and length-free values, the landing, the inflow and the work done.

use super::*;

/// Work and wall time.
#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    /// Wall time of integration and analysis [s].
    pub wall_s: f64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive).
    pub rejected: u64,
    /// Method.
    pub method: &'static str,
}

/// One comparison row: ours, theirs, difference.
#[derive(Debug, Clone, Serialize)]
pub struct Compare {
    /// samara's value.
    pub samara: f64,
    /// The reference value.
    pub reference: f64,
    /// `samara − reference`.
    pub difference: f64,
}

fn cmp(ours: f64, theirs: f64) -> Compare {
    Compare {
        samara: ours,
        reference: theirs,
        difference: ours - theirs,
    }
}

/// Steady values beside a reference (thesis Table 3.1 or MODEL §8).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Where the reference values come from.
    pub source: &'static str,
    /// Descent speed.
    pub w_d: Compare,
    /// Spin rate.
    pub omega: Compare,
    /// Tip speed ratio.
    pub lambda: Compare,
    /// Coning [deg].
    pub beta_deg: Compare,
    /// Pitch [deg].
    pub theta_deg: Compare,
    /// Radius of gyration [c] (thesis only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_gyration: Option<Compare>,
}

impl Comparison {
    /// Against thesis Table 3.1 (pitch in this project's sign convention).
    pub fn thesis_table_3_1(s: &Steady) -> Comparison {
        use thesis::table_3_1 as t;
        Comparison {
            source:
                "thesis Table 3.1 (present simulation with LER; theta as -20.4 deg, MODEL §10.7)",
            w_d: cmp(s.w_d, t::W_D),
            omega: cmp(s.omega, t::OMEGA),
            lambda: cmp(s.lambda, t::LAMBDA),
            beta_deg: cmp(s.beta_deg, t::BETA_DEG),
            theta_deg: cmp(s.theta_deg, t::THETA_DEG),
            r_gyration: s.r_gyration.map(|r| cmp(r, t::R_G)),
        }
    }

    /// Against the specification's reference steady state of `thesis`.
    pub fn model_8(s: &Steady) -> Comparison {
        use thesis::model_8 as m;
        Comparison {
            source: "MODEL §8 (independent implementations of the specification)",
            w_d: cmp(s.w_d, m::W_D),
            omega: cmp(s.omega, m::OMEGA),
            lambda: cmp(s.lambda, m::LAMBDA),
            beta_deg: cmp(s.beta_deg, m::BETA_DEG),
            theta_deg: cmp(s.theta_deg, m::THETA_DEG),
            r_gyration: None,
        }
    }
}

/// Steady values in SI units.
#[derive(Debug, Clone, Serialize)]
pub struct SiSteady {
    /// Descent speed [m/s].
    pub w_d_m_s: f64,
    /// Spin [rad/s].
    pub omega_rad_s: f64,
    /// Spin [rev/s].
    pub omega_rev_s: f64,
    /// Radius of gyration [m].
    pub r_gyration_m: Option<f64>,
}

/// SI view of a run.
#[derive(Debug, Clone, Serialize)]
pub struct SiReport {
    /// The scales used.
    pub scales: Scales,
    /// Seed mass [kg].
    pub mass_kg: f64,
    /// Span [m].
    pub span_m: f64,
    /// Steady values, when autorotating.
    pub steady: Option<SiSteady>,
    /// Simulated time [s].
    pub t_final_s: f64,
}

/// A steady state on groups free of the reference length (MODEL §11.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LengthFree {
    /// Tip speed ratio `λ = r_t Ω / w_d`.
    pub lambda: f64,
    /// Coning `β` [deg].
    pub beta_deg: f64,
    /// Pitch magnitude `|θ|` [deg].
    pub theta_abs_deg: f64,
    /// Descent factor `F = w_d / sqrt(2 W / (ρ_f π L²))`.
    pub descent_factor: f64,
    /// The length `L` that `F` uses: the seed's overall length, nut end to
    /// tip [c].
    pub length: f64,
    /// `w_d Ω` over `g` (a source's consistency check).
    pub w_d_omega: f64,
}

impl LengthFree {
    /// The groups of a steady state of `seed`.
    pub fn of(seed: &Seed, w_d: f64, omega: f64, lambda: f64, beta: f64, theta: f64) -> Self {
        LengthFree {
            lambda,
            beta_deg: beta,
            theta_abs_deg: theta.abs(),
            descent_factor: seed.descent_factor(w_d),
            length: seed.overall_length(),
            w_d_omega: w_d * omega,
        }
    }
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    /// Case name.
    pub case: String,
    /// Preset the case is built on.
    pub preset: String,
    /// `"autorotating"`, `"not_autorotating"` or `"diverged"`.
    pub outcome: Outcome,
    /// Why not autorotating, or why diverged.
    pub reason: Option<String>,
    /// `"steady"` or `"oscillating"` when autorotating.
    pub regime: Option<Regime>,
    /// Peak-to-peak of `w_d`, `omega`, `beta_deg`, `theta_deg` over the judged window.
    pub amplitude: Option<Amplitude>,
    /// Steady values (averages over the last K revolutions), when autorotating.
    pub steady: Option<Steady>,
    /// The judged window; its means are window means, not steady values.
    pub window: Option<Window>,
    /// Revolutions completed.
    pub revolutions: f64,
    /// Time reached.
    pub t_final: f64,
    /// Why the run ended before `t_end`, if it did.
    pub early_stop: Option<String>,
    /// Mass properties, as `samara inertia --json`.
    pub mass: MassReport,
    /// Work and wall time.
    pub timing: Timing,
    /// Comparisons with published values when the seed is the thesis's.
    pub comparisons: Vec<Comparison>,
    /// SI view, when `[units]` is given (always for a measured seed).
    pub si: Option<SiReport>,
    /// The steady state on groups that need no reference length (MODEL
    /// §11.2), when autorotating.
    pub groups: Option<LengthFree>,
    /// The induced inflow at the last state, when `aero.inflow` is on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inflow: Option<InflowReport>,
    /// The ground contact, when the case has a release height.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<LandingReport>,
}

/// Where the seed landed (MODEL §12.3).
#[derive(Debug, Clone, Serialize)]
pub struct LandingReport {
    /// Release height [c].
    pub release_height: f64,
    /// Whether G reached the ground before `t_end`.
    pub landed: bool,
    /// Lab `x`, `y` of the contact [c].
    pub x: Option<f64>,
    /// See `x`.
    pub y: Option<f64>,
    /// Distance from the release point [c].
    pub distance: Option<f64>,
    /// Flight time [sqrt(c/g)].
    pub time: Option<f64>,
    /// Mean descent speed, height over flight time [sqrt(g c)].
    pub mean_descent: Option<f64>,
    /// The same in SI, with `[units]`: `x_m`, `y_m`, `distance_m`,
    /// `time_s`, `mean_descent_m_s`, `release_height_m`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub si: Option<serde_json::Value>,
}

/// The momentum disk at the last state of a run (MODEL §11.4).
#[derive(Debug, Clone, Serialize)]
pub struct InflowReport {
    /// Induced speed `v_i` [sqrt(g c)].
    pub v_i: f64,
    /// Disk radius `R_d` [c].
    pub disk_radius: f64,
    /// Thrust of the wing strips along the spin axis [rho_f g c³].
    pub thrust: f64,
    /// `C_T = T / (A_d (Ω R_d)²)`.
    pub thrust_coefficient: f64,
    /// Axial speed of the disk relative to the far air `V`.
    pub axial_speed: f64,
    /// `v_i / w_d` with the steady `w_d` (or `V` when not autorotating).
    pub v_i_over_w_d: f64,
}

/// Whether the case is the thesis's nominal seed in the thesis's fluid.
pub fn is_thesis_seed(cfg: &Config) -> bool {
    cfg.measured.is_none()
        && cfg.geometry == GeometryConfig::default()
        && cfg.fluid == crate::config::FluidConfig::default()
}

impl RunReport {
    /// Assembles the report of a finished run.
    pub fn new(cfg: &Config, seed: &Seed, r: &RunResult) -> Result<RunReport> {
        let s = &r.summary;
        let mut comparisons = Vec::new();
        if let (true, Some(st)) = (is_thesis_seed(cfg), &s.steady) {
            comparisons.push(Comparison::thesis_table_3_1(st));
            if cfg.preset == "thesis"
                && cfg.mass == Config::preset("thesis").expect("preset").mass
                && cfg.aero == crate::config::AeroConfig::default()
            {
                comparisons.push(Comparison::model_8(st));
            }
        }
        let si = match &cfg.units {
            Some(u) => {
                let sc = Scales::new(u, seed.density_ratio)?;
                Some(SiReport {
                    mass_kg: seed.mass.m_total * sc.seed_density * sc.length_m.powi(3),
                    span_m: seed.geometry.b * sc.length_m,
                    steady: s.steady.as_ref().map(|st| SiSteady {
                        w_d_m_s: st.w_d * sc.velocity_m_s,
                        omega_rad_s: st.omega * sc.rate_rad_s,
                        omega_rev_s: st.omega * sc.rate_rad_s / std::f64::consts::TAU,
                        r_gyration_m: st.r_gyration.map(|g| g * sc.length_m),
                    }),
                    t_final_s: s.t_final * sc.time_s,
                    scales: sc,
                })
            }
            None => None,
        };
        let inflow = r.inflow.map(|st| InflowReport {
            v_i: st.v_i,
            disk_radius: st.r_d,
            thrust: st.thrust,
            thrust_coefficient: st.thrust_coefficient(),
            axial_speed: st.axial,
            v_i_over_w_d: st.v_i / s.steady.as_ref().map_or(st.axial, |x| x.w_d),
        });
        let landing = cfg.release_height().map(|h| {
            let l = r.landing;
            let si = cfg
                .units
                .as_ref()
                .and_then(|u| Scales::new(u, seed.density_ratio).ok())
                .map(|sc| {
                    serde_json::json!({
                        "release_height_m": h * sc.length_m,
                        "x_m": l.map(|l| l.x * sc.length_m),
                        "y_m": l.map(|l| l.y * sc.length_m),
                        "distance_m": l.map(|l| l.distance * sc.length_m),
                        "time_s": l.map(|l| l.time * sc.time_s),
                        "mean_descent_m_s": l.map(|l| l.mean_descent * sc.velocity_m_s),
                    })
                });
            LandingReport {
                release_height: h,
                landed: l.is_some(),
                x: l.map(|l| l.x),
                y: l.map(|l| l.y),
                distance: l.map(|l| l.distance),
                time: l.map(|l| l.time),
                mean_descent: l.map(|l| l.mean_descent),
                si,
            }
        });
        Ok(RunReport {
            inflow,
            landing,
            case: cfg.case_name().to_string(),
            preset: cfg.preset.clone(),
            outcome: s.outcome,
            reason: s.reason.clone(),
            regime: s.regime,
            amplitude: s.window.map(|w| w.amplitude),
            steady: s.steady,
            window: s.window,
            revolutions: s.revolutions,
            t_final: s.t_final,
            early_stop: s.early_stop.clone(),
            mass: seed.mass.report(seed.geometry.r_n),
            timing: Timing {
                wall_s: r.wall_s,
                rhs_evals: r.stats.rhs_evals,
                steps: r.stats.steps,
                rejected: r.stats.rejected,
                method: r.method.name(),
            },
            comparisons,
            groups: s.steady.as_ref().map(|st| {
                LengthFree::of(seed, st.w_d, st.omega, st.lambda, st.beta_deg, st.theta_deg)
            }),
            si,
        })
    }
}

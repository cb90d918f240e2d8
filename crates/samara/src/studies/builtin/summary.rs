//! The text summaries of the studies: outcome counts, optima, stability,
//! one- and two-key sweeps, and strip convergence.

use super::*;
use crate::flight::analysis::Outcome;
use crate::studies::engine::Sweep;
use crate::table::Table;

pub(crate) fn is_auto(t: &Table, r: usize) -> bool {
    t.text(r, "outcome") == Some(Outcome::Autorotating.as_str())
}

/// Counts of outcomes, one line.
pub fn summarize_counts(t: &Table) -> String {
    counts(t) + "\n"
}

/// A row's equilibrium in one word: `stable`, `unstable` or `none`.
pub(crate) fn equilibrium(t: &Table, r: usize) -> &'static str {
    match t.text(r, "eq_status").unwrap_or("") {
        "converged" if t.text(r, "eq_stable") == Some("true") => "stable",
        "converged" => "unstable",
        _ => "none",
    }
}

pub(crate) fn counts(t: &Table) -> String {
    let n = t.rows.len();
    let count = |o: &str| (0..n).filter(|&r| t.text(r, "outcome") == Some(o)).count();
    format!(
        "{n} points: {} autorotating, {} not autorotating, {} diverged, {} invalid",
        count("autorotating"),
        count("not_autorotating"),
        count("diverged"),
        count("invalid")
    )
}

/// Minimum `w_d` and maximum `λ` among autorotating rows, described by `at`.
pub(crate) fn optima(t: &Table, at: &dyn Fn(usize) -> String) -> String {
    let auto: Vec<usize> = (0..t.rows.len()).filter(|&r| is_auto(t, r)).collect();
    let best = |key: &str, min: bool| {
        auto.iter()
            .filter_map(|&r| t.num(r, key).map(|v| (r, v)))
            .min_by(|a, b| {
                if min {
                    a.1.total_cmp(&b.1)
                } else {
                    b.1.total_cmp(&a.1)
                }
            })
    };
    // A quantity the same at every point (a sweep of `measured.scale`
    // leaves every length-free result as it is) has no best point: say so,
    // and compare in SI where the table has it.
    let same = |key: &str| {
        let v: Vec<f64> = auto.iter().filter_map(|&r| t.num(r, key)).collect();
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        v.len() > 1 && hi - lo <= 1e-9 * hi.abs().max(lo.abs())
    };
    let mut s = String::new();
    if let Some((r, v)) = best("w_d", true) {
        if same("w_d") {
            let _ = writeln!(
                s,
                "  descent: w_d = {v:.4} at every point (the axis does not change the length-free \
                 descent)"
            );
            if let Some((r, w)) = best("w_m_s", true).filter(|_| !same("w_m_s")) {
                let _ = writeln!(s, "  slowest descent in SI: {w:.4} m/s at {}", at(r));
            }
        } else {
            let _ = writeln!(s, "  slowest descent: w_d = {v:.4} at {}", at(r));
        }
    }
    if let Some((r, v)) = best("lambda", false) {
        if same("lambda") {
            let _ = writeln!(s, "  tip speed ratio: lambda = {v:.4} at every point");
        } else {
            let _ = writeln!(s, "  highest tip speed ratio: lambda = {v:.4} at {}", at(r));
        }
    }
    s
}

/// With `--steady`: how many autorotating points have a stable equilibrium,
/// and which do not.
pub(crate) fn summarize_stability(t: &Table, at: &dyn Fn(usize) -> String) -> String {
    if t.col("eq_stable").is_none() {
        return String::new();
    }
    let auto: Vec<usize> = (0..t.rows.len()).filter(|&r| is_auto(t, r)).collect();
    let stable = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_stable") == Some("true"))
        .count();
    let unstable: Vec<String> = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_stable") == Some("false"))
        .map(|&r| at(r))
        .collect();
    let missing = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_status").is_some_and(|s| s != "converged"))
        .count();
    let mut s = format!(
        "  steady solver: of {} autorotating points, {stable} have a stable equilibrium, {} an unstable one, {missing} none found\n",
        auto.len(),
        unstable.len()
    );
    if !unstable.is_empty() {
        let shown: Vec<String> = unstable.iter().take(12).cloned().collect();
        s += &format!(
            "    unstable equilibrium although the simulation autorotates (a wobble or a slow divergence): {}{}\n",
            shown.join("; "),
            if unstable.len() > 12 { " …" } else { "" }
        );
    }
    s
}

/// Summary of a 1-D sweep: counts, the autorotating intervals, the optima.
pub fn summarize_1d(t: &Table, key: &str, label: &str) -> String {
    let mut s = counts(t) + "\n";
    let x = |r: usize| t.num(r, key).unwrap_or(f64::NAN);
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for r in 0..t.rows.len() {
        if is_auto(t, r) {
            match intervals.last_mut() {
                Some(last) if r > 0 && is_auto(t, r - 1) => last.1 = x(r),
                _ => intervals.push((x(r), x(r))),
            }
        }
    }
    if intervals.is_empty() {
        let _ = writeln!(s, "  no autorotation anywhere in the sweep");
    } else {
        let list: Vec<String> = intervals
            .iter()
            .map(|(a, b)| format!("[{a}, {b}]"))
            .collect();
        let _ = writeln!(s, "  autorotating for {label} in {}", list.join(" ∪ "));
    }
    s + &optima(t, &|r| format!("{label} = {}", x(r)))
        + &summarize_stability(t, &|r| format!("{}", x(r)))
}

/// Summary of the rod-position grid: counts, the rearmost autorotating rod
/// position per spanwise row (the frontier), the Norberg line, the optima.
pub(crate) fn summarize_2d(sweep: &Sweep, t: &Table) -> String {
    let (kx, ky) = (&sweep.axes[0].key, &sweep.axes[1].key);
    let mut s = counts(t) + "\n";
    let ys: Vec<f64> = sweep.axes[1]
        .values
        .iter()
        .filter_map(|v| v.as_float())
        .collect();
    let mut any = false;
    let _ = writeln!(
        s,
        "  rearmost autorotating rod position (dx) for each spanwise shift dy:"
    );
    let mut line = String::new();
    for (j, y) in ys.iter().enumerate() {
        let rows: Vec<usize> = (0..t.rows.len())
            .filter(|&r| t.num(r, ky) == Some(*y))
            .collect();
        let auto: Vec<f64> = rows
            .iter()
            .filter(|&&r| is_auto(t, r))
            .filter_map(|&r| t.num(r, kx))
            .collect();
        let cellv = match auto.iter().copied().reduce(f64::max) {
            Some(m) => {
                any = true;
                format!("{m:.3}")
            }
            None => "none".into(),
        };
        let _ = write!(line, "    dy={y:.3}: {cellv}");
        if j % 3 == 2 {
            let _ = writeln!(s, "{line}");
            line.clear();
        }
    }
    if !line.is_empty() {
        let _ = writeln!(s, "{line}");
    }
    if !any {
        let _ = writeln!(s, "  no autorotation anywhere in the grid");
    }
    // Norberg (1973): stable autorotation needs the CG within 30 % of the
    // chord behind the leading edge, x_G + r_n <= 0.30 c.
    let all: Vec<f64> = (0..t.rows.len())
        .filter_map(|r| t.num(r, "norberg"))
        .collect();
    let constant = all.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-12);
    if constant && !all.is_empty() {
        let _ = writeln!(
            s,
            "  CG fixed: Norberg ratio (x_G + r_n)/c = {:.4} at every point",
            all[0]
        );
        return s + &optima(t, &|r| {
            format!(
                "dx = {}, dy = {}",
                t.num(r, kx).unwrap_or(f64::NAN),
                t.num(r, ky).unwrap_or(f64::NAN)
            )
        });
    }
    let norberg: Vec<f64> = (0..t.rows.len())
        .filter(|&r| t.num(r, ky) == Some(0.0))
        .filter_map(|r| Some((t.num(r, kx)?, t.num(r, "norberg")?)))
        .filter(|&(_, n)| n <= 0.30)
        .map(|(x, _)| x)
        .collect();
    if let Some(m) = norberg.iter().copied().reduce(f64::max) {
        let _ = writeln!(
            s,
            "  Norberg line (x_G + r_n = 0.30 c) at dy = 0: CG ahead of it up to dx = {m:.3}"
        );
    }
    s + &optima(t, &|r| {
        format!(
            "dx = {}, dy = {}",
            t.num(r, kx).unwrap_or(f64::NAN),
            t.num(r, ky).unwrap_or(f64::NAN)
        )
    })
}

pub(crate) fn summarize_strips(t: &Table) -> String {
    let mut s = counts(t) + "\n";
    let n = t.rows.len();
    let Some(reference) = (0..n).rev().find(|&r| is_auto(t, r)) else {
        return s + "  no autorotating point to compare\n";
    };
    let (rw, ro, rl) = (
        t.num(reference, "w_d").unwrap_or(f64::NAN),
        t.num(reference, "omega").unwrap_or(f64::NAN),
        t.num(reference, "lambda").unwrap_or(f64::NAN),
    );
    let _ = writeln!(
        s,
        "  reference N = {}: w_d = {rw:.6}, Omega = {ro:.6}, lambda = {rl:.6}",
        t.text(reference, "aero.strips").unwrap_or("?")
    );
    let _ = writeln!(
        s,
        "  {:>6} {:>10} {:>10} {:>10} {:>11} {:>11} {:>11}",
        "N", "w_d", "Omega", "lambda", "err w_d", "err Omega", "err lambda"
    );
    for r in 0..reference {
        if !is_auto(t, r) {
            let _ = writeln!(
                s,
                "  {:>6} {}",
                t.text(r, "aero.strips").unwrap_or("?"),
                t.text(r, "outcome").unwrap_or("")
            );
            continue;
        }
        let (w, o, l) = (
            t.num(r, "w_d").unwrap_or(f64::NAN),
            t.num(r, "omega").unwrap_or(f64::NAN),
            t.num(r, "lambda").unwrap_or(f64::NAN),
        );
        let _ = writeln!(
            s,
            "  {:>6} {w:>10.6} {o:>10.6} {l:>10.6} {:>11.2e} {:>11.2e} {:>11.2e}",
            t.text(r, "aero.strips").unwrap_or("?"),
            (w - rw).abs() / rw,
            (o - ro).abs() / ro,
            (l - rl).abs() / rl
        );
    }
    s
}

/// Summary of the physics study: one line per valid combination, with the
/// flight's steady values marked against the maple envelope (`+` above,
/// `-` below) and the equilibrium's stability.
pub fn summarize_physics(t: &Table) -> String {
    use crate::model::measured::Envelope;
    let env = Envelope::maples();
    let mut s = counts(t) + "\n";
    let term_switches = crate::config::term_switches();
    // One column per declared term switch, then tip loss (on when the
    // inflow is, in the study's tip-loss half).
    let term_header: String = term_switches
        .iter()
        .map(|t| format!(" {:>w$}", t.column.0, w = t.column.1))
        .collect();
    let _ = writeln!(
        s,
        "  {:<16}{term_header} {:>4}  {:<17} {:>6} {:>6} {:>6} {:>6} {:>7} {:>7}  equilibrium",
        "preset", "tip", "outcome", "w_d", "Omega", "lambda", "beta", "|theta|", "w_d*Om"
    );
    let mut inside = 0;
    for r in 0..t.rows.len() {
        let text = |k: &str| t.text(r, k).unwrap_or("").to_string();
        if text("outcome") == "invalid" {
            continue;
        }
        let yes = |k: &str| if text(k) == "true" { "on" } else { "-" };
        let vals = [
            t.num(r, "w_d"),
            t.num(r, "omega"),
            t.num(r, "lambda"),
            t.num(r, "beta_deg"),
            t.num(r, "theta_deg").map(f64::abs),
        ];
        let auto = is_auto(t, r);
        // Judged on the length-free groups only (MODEL §11.2); w_d and Ω
        // are shown unmarked.
        let groups = crate::model::measured::groups_of(&vals);
        let miss = env.misses(&groups);
        if auto && miss.iter().all(|m| m == &Some(0.0)) {
            inside += 1;
        }
        let shown = [vals[0], vals[1], groups[0], groups[1], groups[2], groups[3]];
        let marks = [None, None, miss[0], miss[1], miss[2], miss[3]];
        let cells: Vec<String> = (0..6)
            .map(|k| match (auto, shown[k], marks[k]) {
                (true, Some(v), Some(m)) if m > 0.0 => format!("{v:.2}+"),
                (true, Some(v), Some(m)) if m < 0.0 => format!("{v:.2}-"),
                (true, Some(v), _) => format!("{v:.2} "),
                _ => "- ".into(),
            })
            .collect();
        let eq = equilibrium(t, r);
        // A switch reads `on` or `-`, a choice its word; a key the row
        // does not vary (the tip-loss half fixes the inflow on) its `on`.
        let terms: String = term_switches
            .iter()
            .map(|t| {
                let switch = t.is_flag();
                let cell = match text(t.key) {
                    v if v.is_empty() && switch => "on".to_string(),
                    v if v.is_empty() => t.on.trim_matches('"').to_string(),
                    _ if switch => yes(t.key).to_string(),
                    v => v,
                };
                format!(" {cell:>w$}", w = t.column.1)
            })
            .collect();
        let _ = writeln!(
            s,
            "  {:<16}{terms} {:>4}  {:<17} {:>6} {:>6} {:>6} {:>6} {:>7} {:>7}  {eq}",
            text("preset"),
            if text("aero.inflow").is_empty() {
                "on"
            } else {
                "-"
            },
            text("outcome"),
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            cells[4],
            cells[5]
        );
    }
    let _ = writeln!(
        s,
        "  (+ above, - below the maples of Table 3.1 on the length-free groups; w_d and Omega \
         unjudged: the sources' reference lengths differ) {inside} combination(s) inside on all four"
    );
    s
}

/// Summary of one perturbation of the robustness study: per value, the
/// outcome from rest, the descent speed and spin in SI and as a ratio to
/// the unperturbed seed, coning, pitch and the equilibrium's stability.
pub fn summarize_robustness(t: &Table, key: &str, base: &Config) -> String {
    // Each row's SI, as results.csv has it (its own chord when scaled).
    let si = |r: usize| {
        (
            t.num(r, "w_m_s"),
            t.num(r, "omega_rad_s").map(|o| o / std::f64::consts::TAU),
        )
    };
    // The unperturbed row: the base's own value of the key.
    // An unset nut mass or added mass: its base value.
    let own = base.get_number(key).or(Some(0.0));
    let r0 = (0..t.rows.len()).find(|&r| {
        own.is_some_and(|v| {
            t.num(r, key)
                .is_some_and(|x| (x - v).abs() <= 1e-9 * v.abs().max(1.0))
        })
    });
    let (w0, f0) = r0.map_or((None, None), si);
    let mut s = counts(t) + "\n";
    let _ = writeln!(
        s,
        "  {:>10}  {:<17} {:>7} {:>6} {:>7} {:>6} {:>6} {:>7}  equilibrium",
        "value", "outcome", "w m/s", "w/w0", "rev/s", "f/f0", "beta", "|theta|"
    );
    let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) if b != 0.0 => format!("{:.3}", a / b),
        _ => "-".into(),
    };
    for r in 0..t.rows.len() {
        let auto = is_auto(t, r);
        let (w, f) = if auto { si(r) } else { (None, None) };
        let fmt = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.2}"));
        let ang = |k: &str| {
            if auto {
                fmt(t.num(r, k).map(f64::abs))
            } else {
                "-".into()
            }
        };
        let eq = equilibrium(t, r);
        let _ = writeln!(
            s,
            "  {:>10}  {:<17} {:>7} {:>6} {:>7} {:>6} {:>6} {:>7}  {eq}",
            t.num(r, key).map_or("?".into(), |v| format!("{v:.4}")),
            t.text(r, "outcome").unwrap_or(""),
            fmt(w),
            ratio(w, w0),
            fmt(f),
            ratio(f, f0),
            ang("beta_deg"),
            ang("theta_deg"),
        );
    }
    s
}

/// One rotor sweep: every point's flight and equilibrium, then the
/// autorotating range, optima and stability of [`summarize_1d`].
pub fn summarize_rotor(t: &Table, key: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>8}  {:<17} {:>8} {:>8} {:>7} {:>7} {:>7}  equilibrium",
        "value", "outcome", "w_d", "Omega", "lambda", "beta", "|theta|"
    );
    for r in 0..t.rows.len() {
        let auto = is_auto(t, r);
        let v = |k: &str, d: usize| match t.num(r, k) {
            Some(x) if auto => format!("{x:.d$}"),
            _ => "-".into(),
        };
        let eq = equilibrium(t, r);
        let _ = writeln!(
            s,
            "  {:>8}  {:<17} {:>8} {:>8} {:>7} {:>7} {:>7}  {eq}",
            t.num(r, key)
                .map_or("?".into(), |x| if crate::config::is_integer_key(key) {
                    format!("{x:.0}")
                } else {
                    crate::table::fmt_f64(x)
                }),
            t.text(r, "outcome").unwrap_or(""),
            v("w_d", 4),
            v("omega", 4),
            v("lambda", 3),
            v("beta_deg", 2),
            match t.num(r, "theta_deg") {
                Some(x) if auto => format!("{:.2}", x.abs()),
                _ => "-".into(),
            },
        );
    }
    s + &summarize_1d(t, key, key)
}

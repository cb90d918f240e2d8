//! `samara inertia`.

use crate::commands::{typed, CommandSpec, COMMANDS};
use crate::CaseArgs;
use linkme::distributed_slice;
use samara::config::GeometryConfig;
use samara::model::thesis::{table_2_1, table_2_2};
use samara::Seed;

/// Prints the mass properties of the resolved case.
pub fn run(case: &CaseArgs, json: bool) -> anyhow::Result<()> {
    let (cfg, seed) = case.resolve()?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&seed.inertia_json(&cfg))?
        );
        return Ok(());
    }
    // A measured seed's mass properties in SI too.
    let si = seed.geometry.specimen().map(|sp| {
        let u = cfg.units.clone().unwrap_or_default();
        sp.morphology(u.fluid_density, u.g)
    });
    print!("{}", table(&cfg, &seed));
    let rotor = &seed.geometry.rotor;
    if let (Some(sp), false) = (seed.geometry.specimen(), rotor.is_single()) {
        // [measured] weighs one wing and the nut; the rotor has the nut and
        // every wing.
        let (rho, c) = (sp.density(), sp.chord_m);
        let p = &seed.mass.principal;
        let i = rho * c.powi(5);
        println!(
            "\n  in SI, the rotor (the nut once, {} wings as weighed): mass {:.3} mg, CG {:.3} mm \
             above the nut centre on its axis, principal moments {:.4e}, {:.4e}, {:.4e} kg m² (c = {:.3} mm)",
            rotor.wings,
            seed.mass.m_total * rho * c.powi(3) * 1e6,
            seed.mass.cg_c.z * c * 1e3,
            p.i_px * i,
            p.i_py * i,
            p.i_pz * i,
            c * 1e3
        );
        return Ok(());
    }
    if let Some(m) = si {
        let p = m.principal_kg_m2;
        println!(
            "\n  in SI: mass {:.3} mg, CG {:.3} mm from the nut end, principal moments {:.4e}, \
             {:.4e}, {:.4e} kg m² (c = {:.3} mm)",
            m.mass_mg, m.cg_mm[0], p[0], p[1], p[2], m.chord_mm
        );
    }
    Ok(())
}

/// The readable table; the thesis's Tables 2.1/2.2 beside ours when the
/// geometry is the thesis's.
pub fn table(cfg: &samara::Config, seed: &Seed) -> String {
    use std::fmt::Write;
    let m = &seed.mass;
    let rotor = &seed.geometry.rotor;
    let thesis =
        cfg.geometry == GeometryConfig::default() && cfg.measured.is_none() && rotor.is_single();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Mass properties of `{}` (masses in rho_s c^3, inertia in rho_s c^5, lengths in c{})",
        cfg.case_name(),
        if seed.geometry.specimen().is_some() {
            ", rho_s the seed's mean density"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "inertia: {}   cg: {}",
        source_name(m.inertia_source),
        source_name(m.cg_source)
    );
    if !rotor.is_single() {
        let _ = writeln!(
            s,
            "rotor: {} wing(s), dihedral {} deg{} (MODEL §14): the nut once, the rest of the seed once per wing",
            rotor.wings,
            samara::table::fmt_sig(rotor.dihedral.to_degrees(), 12),
            match (rotor.fold(), rotor.hinges.len()) {
                (Some(f), _) => format!(
                    ", folded by {} deg at y = {} c",
                    samara::table::fmt_sig(f.angle.to_degrees(), 12),
                    samara::table::fmt_f64(f.y)
                ),
                (None, 0) => String::new(),
                (None, n) => format!(", its spine bent at {n} hinges"),
            }
        );
    }
    let _ = writeln!(s);
    let row = |s: &mut String, name: &str, ours: f64, theirs: Option<f64>| {
        let ours = samara::table::zero_at(ours, 7);
        let _ = match theirs {
            Some(t) if thesis => {
                writeln!(s, "  {name:<22} {ours:>12.7} {t:>12.4} {:>+12.7}", ours - t)
            }
            _ => writeln!(s, "  {name:<22} {ours:>12.7}"),
        };
    };
    if thesis {
        let _ = writeln!(
            s,
            "  {:<22} {:>12} {:>12} {:>12}",
            "quantity", "samara", "thesis", "difference"
        );
    } else {
        let _ = writeln!(s, "  {:<22} {:>12}", "quantity", "samara");
    }
    if seed.geometry.specimen().is_some() {
        row(&mut s, "m_w (wing lamina)", m.m_wing_quarter, None);
        row(&mut s, "m_nut", m.m_nut, None);
        row(&mut s, "m_vein", m.m_rod, None);
    } else {
        row(
            &mut s,
            "m_w1 (quarter circle)",
            m.m_wing_quarter,
            Some(table_2_1::M_W1),
        );
        row(
            &mut s,
            "m_w2 (trapezium)",
            m.m_wing_trapezium,
            Some(table_2_1::M_W2),
        );
        row(&mut s, "m_nut", m.m_nut, Some(table_2_1::M_NUT));
        row(&mut s, "m_LER (rod)", m.m_rod, Some(table_2_1::M_LER));
    }
    row(&mut s, "m_s (total)", m.m_total, Some(table_2_1::M_S));
    row(&mut s, "V_s (volume)", m.volume, None);
    row(&mut s, "x_G", m.cg_c.x, Some(table_2_1::CG[0]));
    row(&mut s, "y_G", m.cg_c.y, Some(table_2_1::CG[1]));
    if m.cg_c.z != 0.0 {
        row(&mut s, "z_G", m.cg_c.z, None);
    }
    row(
        &mut s,
        "I_px (chordwise)",
        m.principal.i_px,
        Some(table_2_2::I_PX),
    );
    row(
        &mut s,
        "I_py (spanwise)",
        m.principal.i_py,
        Some(table_2_2::I_PY),
    );
    row(
        &mut s,
        "I_pz (normal)",
        m.principal.i_pz,
        Some(table_2_2::I_PZ),
    );
    row(
        &mut s,
        "gamma [deg]",
        m.principal.gamma_deg,
        Some(table_2_2::GAMMA_DEG),
    );
    if seed.geometry.specimen().is_none() && rotor.is_single() {
        row(
            &mut s,
            "Norberg (x_G + r_n)/c",
            m.cg_c.x + seed.geometry.r_n,
            None,
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  inertia tensor about G, B axes (I_xy = -integral of x y dm):"
    );
    let z = |v: f64| samara::table::zero_at(v, 8);
    for i in 0..3 {
        let _ = writeln!(
            s,
            "    [{:>12.8} {:>12.8} {:>12.8}]",
            z(m.inertia_b[(i, 0)]),
            z(m.inertia_b[(i, 1)]),
            z(m.inertia_b[(i, 2)])
        );
    }
    if thesis {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "  The thesis's Table 2.2 inertia does not follow from its own geometry (MODEL §10.3);"
        );
        let _ = writeln!(
            s,
            "  preset `thesis` imposes it, preset `thesis-geometry` uses the exact values."
        );
    }
    s
}

fn source_name(s: samara::model::mass::Source) -> &'static str {
    match s {
        samara::model::mass::Source::Geometry => "computed from the geometry",
        samara::model::mass::Source::Override => "imposed (override)",
    }
}

/// Options of `samara inertia`.
#[derive(clap::Args)]
pub struct InertiaArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

#[distributed_slice(COMMANDS)]
static INERTIA: CommandSpec = CommandSpec {
    name: "inertia",
    place: 180,
    about: "Mass properties, CG, inertia tensor, principal axes",
    args: <InertiaArgs as clap::Args>::augment_args,
    run: |m| {
        let a: InertiaArgs = typed(m)?;
        run(&a.case, a.print.json)
    },
};

//! `samara seed`: a seed built from its measurements (an outline CSV or a
//! photograph, and the weighings), its morphology in SI, its figure, and
//! the configuration every other command flies.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::CaseArgs;
use samara::config::MeasuredConfig;
use samara::folder::{FolderKind, Staged};
use samara::model::specimen::Specimen;
use samara::model::trace::{self, ImageScale};
use samara::Error;
use std::path::PathBuf;

/// Options of `samara seed`.
#[derive(clap::Args)]
pub struct SeedArgs {
    /// The seed's outline: a CSV with columns x_mm,y_mm (y along the span from
    /// the nut end to the tip, x from the leading to the trailing edge), or
    /// an image's X,Y as ImageJ writes them (with --outline-unit). Commas,
    /// tabs or semicolons.
    #[arg(long, value_name = "FILE", conflicts_with = "image")]
    pub outline: Option<PathBuf>,
    /// The unit of an outline with columns X,Y (ImageJ's "Save XY
    /// Coordinates"): mm if the image's scale was set, px with
    /// --mm-per-pixel or --length-mm.
    #[arg(long, value_name = "UNIT", requires = "outline")]
    pub outline_unit: Option<OutlineUnit>,
    /// A photograph or scan (PNG or JPEG) of the seed on a contrasting background.
    #[arg(long, value_name = "FILE")]
    pub image: Option<PathBuf>,
    /// The scale of the image, or of an outline in pixels [mm per pixel].
    #[arg(long, value_name = "MM", conflicts_with = "length_mm")]
    pub mm_per_pixel: Option<f64>,
    /// The seed's overall length (nut end to tip) [mm], as the scale of the
    /// image or of an outline in pixels.
    #[arg(long, value_name = "MM")]
    pub length_mm: Option<f64>,
    /// Put the nut at the other end of the span from where it was found
    /// (an image, an X,Y outline) or given (y = 0 of an x_mm,y_mm outline).
    #[arg(long)]
    pub flip_span: bool,
    /// Put the leading edge on the other side of the span axis (mirror).
    #[arg(long)]
    pub flip_chord: bool,
    /// Total mass [mg].
    #[arg(long, value_name = "MG")]
    pub mass_mg: Option<f64>,
    /// Nut length along the span [mm].
    #[arg(long, value_name = "MM")]
    pub nut_length_mm: Option<f64>,
    /// Nut width along the chord [mm].
    #[arg(long, value_name = "MM")]
    pub nut_width_mm: Option<f64>,
    /// Nut thickness [mm].
    #[arg(long, value_name = "MM")]
    pub nut_thickness_mm: Option<f64>,
    /// Nut mass [mg] (or give --cg-mm).
    #[arg(long, value_name = "MG")]
    pub nut_mass_mg: Option<f64>,
    /// The seed's balance point along the span, from the nut end [mm].
    #[arg(long, value_name = "MM")]
    pub cg_mm: Option<f64>,
    /// Leading-edge vein diameter [mm] (default: no vein).
    #[arg(long, value_name = "MM")]
    pub vein_diameter_mm: Option<f64>,
    /// The vein's share of the wing's mass.
    #[arg(long, value_name = "FRACTION")]
    pub vein_share: Option<f64>,
    /// Mean wing thickness, for the volume [mm] (default 0.1).
    #[arg(long, value_name = "MM")]
    pub wing_thickness_mm: Option<f64>,
    /// Where the measurements come from (kept in the configuration).
    #[arg(long, value_name = "TEXT")]
    pub source: Option<String>,
    /// Case name (default: the outline or image file's name).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Without --outline or --image: describe the measured seed of a
    /// configuration (--config FILE with a [measured] section).
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// The unit of an outline table in an image's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutlineUnit {
    /// Millimetres (ImageJ's coordinates after Analyze > Set Scale).
    Mm,
    /// Pixels, with --mm-per-pixel or --length-mm.
    Px,
}

/// How far the shape must lean against a given reading before a note
/// says so: the nut end's ratio of distances from the centroid below
/// `1/1.05`, or a chordwise skewness below `-0.05` (a flat plate's 0).
const CONTRARY_RATIO: f64 = 1.05;
const CONTRARY_SKEW: f64 = 0.05;

/// The outline of `--outline FILE` in the seed's frame [mm], with a note
/// of how it was read.
fn outline_from_table(
    args: &SeedArgs,
    path: &std::path::Path,
) -> samara::Result<(Vec<[f64; 2]>, String)> {
    use samara::plane::{self, OutlineFrame};
    let name = path.display().to_string();
    let t = plane::read_outline_table_file(path)?;
    let how = t.describe();
    let scale_flag = match (args.mm_per_pixel, args.length_mm) {
        (Some(_), _) => Some("--mm-per-pixel"),
        (_, Some(_)) => Some("--length-mm"),
        _ => None,
    };
    let flips = match (args.flip_span, args.flip_chord) {
        (true, true) => " (--flip-span, --flip-chord)",
        (true, false) => " (--flip-span)",
        (false, true) => " (--flip-chord)",
        _ => "",
    };
    match t.frame {
        OutlineFrame::Seed => {
            if args.outline_unit == Some(OutlineUnit::Px) {
                return Err(Error::Request(format!(
                    "--outline-unit px: {name} has columns x_mm,y_mm, millimetres in the \
                     seed's frame; give --outline-unit px only for an X,Y outline in pixels"
                )));
            }
            if let Some(flag) = scale_flag {
                return Err(Error::Request(format!(
                    "{flag} is for an image or an X,Y outline in pixels (--outline-unit px): \
                     {name} has columns x_mm,y_mm, already in mm in the seed's frame"
                )));
            }
            let mut p = t.points;
            let (lo, hi) = p
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                    (a.min(q[1]), b.max(q[1]))
                });
            for q in &mut p {
                if args.flip_span {
                    q[1] = lo + hi - q[1];
                }
                if args.flip_chord {
                    q[0] = -q[0];
                }
            }
            let lines = t.lines;
            let p = plane::validate(&name, p, &|k| format!("line {}", lines[k]))?;
            let (ratio, skew) = plane::hints(&p);
            let mut note = format!(
                "read {name} ({}) in the seed's frame{flips}: nut end at the least y, leading \
                 edge at the least x",
                how
            );
            if ratio < 1.0 / CONTRARY_RATIO {
                note += &format!(
                    "; its shape suggests the nut is at the other end (the end read as the \
                     nut's is {ratio:.2} times as far from the area's centroid as the tip, and a \
                     samara's area gathers towards its tip): {} turns it",
                    if args.flip_span {
                        "leave out --flip-span"
                    } else {
                        "--flip-span"
                    }
                );
            }
            if skew < -CONTRARY_SKEW {
                note += &format!(
                    "; its shape suggests the leading edge is on the other side (the area \
                     leans towards it, chordwise skewness {skew:.2}, where a trailing edge \
                     bulges): {} mirrors it",
                    if args.flip_chord {
                        "leave out --flip-chord"
                    } else {
                        "--flip-chord"
                    }
                );
            }
            Ok((p, note))
        }
        OutlineFrame::Image => {
            let Some(unit) = args.outline_unit else {
                return Err(Error::Request(format!(
                    "{name} has columns X,Y (an image's coordinates, as ImageJ writes them) and \
                     does not say their unit: give --outline-unit mm if the image's scale was \
                     set (ImageJ: Analyze > Set Scale), or --outline-unit px with \
                     --mm-per-pixel MM or --length-mm MM"
                )));
            };
            let scale = match (unit, args.mm_per_pixel, args.length_mm) {
                (OutlineUnit::Mm, None, None) => ImageScale::MmPerPixel(1.0),
                (OutlineUnit::Mm, _, _) => {
                    return Err(Error::Request(format!(
                        "{} is for --outline-unit px: with --outline-unit mm the outline is \
                         already in mm",
                        scale_flag.unwrap_or("--mm-per-pixel")
                    )))
                }
                (OutlineUnit::Px, Some(s), None) => ImageScale::MmPerPixel(s),
                (OutlineUnit::Px, None, Some(l)) => ImageScale::LengthMm(l),
                (OutlineUnit::Px, _, _) => {
                    return Err(Error::Request(
                        "--outline-unit px: give the pixels' scale, --mm-per-pixel MM or \
                         --length-mm MM (the seed's length, nut end to tip)"
                            .into(),
                    ))
                }
            };
            let lines = t.lines;
            let p = plane::validate(&name, t.points, &|k| format!("line {}", lines[k]))?;
            let (p, r) = plane::to_seed_frame(&p, args.flip_span, args.flip_chord);
            let (p, per_unit) = scale
                .apply(
                    &p,
                    if unit == OutlineUnit::Px {
                        "pixel"
                    } else {
                        "unit"
                    },
                    scale_flag.unwrap_or("--outline-unit"),
                )
                .map_err(|e| Error::Request(format!("{name}: {e}")))?;
            let p = plane::validate(&name, p, &|k| format!("point {}", k + 1))?;
            let unsure = |nearly_even: bool| {
                if nearly_even {
                    " (nearly even: check the figure)"
                } else {
                    ""
                }
            };
            let note = format!(
                "read {name} ({}, {}) in the image's frame{flips}: span axis at {:.1} deg from \
                 X towards Y; nut end the end {:.2} times as far from the area's centroid as \
                 the tip{}; trailing edge on the side the area leans to (chordwise skewness \
                 {:.2}){}; --flip-span or --flip-chord turns either",
                how,
                match unit {
                    OutlineUnit::Mm => "mm".to_string(),
                    OutlineUnit::Px =>
                        format!("{} mm per pixel", samara::table::fmt_sig(per_unit, 4)),
                },
                r.axis_deg,
                r.nut_end_ratio,
                unsure(r.nut_end_ratio.max(1.0 / r.nut_end_ratio) < CONTRARY_RATIO),
                r.chord_skewness,
                unsure(r.chord_skewness.abs() < CONTRARY_SKEW),
            );
            Ok((p, note))
        }
    }
}

fn need(v: Option<f64>, flag: &str) -> samara::Result<f64> {
    v.ok_or_else(|| {
        Error::Request(format!(
            "samara seed needs {flag} with --outline or --image"
        ))
    })
}

/// The measurements the flags give, with the outline read from its file.
fn measured_from_flags(args: &SeedArgs) -> samara::Result<Option<(MeasuredConfig, String)>> {
    let (outline, file, note) = match (&args.outline, &args.image) {
        (Some(csv), None) => {
            let (outline, note) = outline_from_table(args, csv)?;
            (outline, csv, note)
        }
        (None, Some(img)) => {
            let scale = match (args.mm_per_pixel, args.length_mm) {
                (Some(s), None) => ImageScale::MmPerPixel(s),
                (None, Some(l)) => ImageScale::LengthMm(l),
                _ => {
                    return Err(Error::Request(format!(
                        "{}: give the image's scale, --mm-per-pixel MM or --length-mm MM",
                        img.display()
                    )))
                }
            };
            let t = trace::outline_from_image(img, scale, args.flip_span, args.flip_chord)?;
            let note = format!(
                "traced from {}: threshold {} (Otsu), {} pixels, span axis at {:.1} deg in the \
                 image, {:.4} mm per pixel, {} boundary points simplified to {}",
                img.display(),
                t.threshold,
                t.pixels,
                t.axis_deg,
                t.mm_per_pixel,
                t.traced_points,
                t.outline_mm.len()
            );
            (t.outline_mm, img, note)
        }
        _ => {
            let given = [
                ("--mm-per-pixel", args.mm_per_pixel.is_some()),
                ("--length-mm", args.length_mm.is_some()),
                ("--flip-span", args.flip_span),
                ("--flip-chord", args.flip_chord),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
                return Err(Error::Request(format!(
                    "{flag} is for a seed made from --image FILE or --outline FILE"
                )));
            }
            return Ok(None);
        }
    };
    let d = MeasuredConfig::default();
    let m = MeasuredConfig {
        source: args.source.clone(),
        outline_mm: outline,
        mass_mg: need(args.mass_mg, "--mass-mg")?,
        nut_length_mm: need(args.nut_length_mm, "--nut-length-mm")?,
        nut_width_mm: need(args.nut_width_mm, "--nut-width-mm")?,
        nut_thickness_mm: need(args.nut_thickness_mm, "--nut-thickness-mm")?,
        nut_mass_mg: args.nut_mass_mg,
        cg_mm: args.cg_mm,
        vein_diameter_mm: args.vein_diameter_mm.unwrap_or(d.vein_diameter_mm),
        vein_share: args.vein_share.unwrap_or(d.vein_share),
        wing_thickness_mm: args.wing_thickness_mm.unwrap_or(d.wing_thickness_mm),
        ..d
    };
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "seed".into());
    let stem: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    Ok(Some((
        m,
        if note.is_empty() {
            stem
        } else {
            format!("{stem}\u{0}{note}")
        },
    )))
}

/// The `[measured]` keys `samara seed` fills from its flags, by flag.
const FLAG_KEYS: [(&str, &str); 9] = [
    ("--mass-mg", "mass_mg"),
    ("--nut-length-mm", "nut_length_mm"),
    ("--nut-width-mm", "nut_width_mm"),
    ("--nut-thickness-mm", "nut_thickness_mm"),
    ("--nut-mass-mg", "nut_mass_mg"),
    ("--cg-mm", "cg_mm"),
    ("--vein-diameter-mm", "vein_diameter_mm"),
    ("--vein-share", "vein_share"),
    ("--wing-thickness-mm", "wing_thickness_mm"),
];

/// `e` with each `measured.*` key the flags filled named by the flag the
/// user typed first (`--outline FILE (measured.outline_mm)`), so that a
/// message points at the command line rather than at a key of a file not
/// yet written.
fn flags_named(e: Error, args: &SeedArgs) -> Error {
    let source = match (&args.outline, &args.image) {
        (Some(p), _) => format!("--outline {}", p.display()),
        (_, Some(p)) => format!("--image {}", p.display()),
        _ => return e,
    };
    let flag_of = |key: &str| -> Option<String> {
        let leaf = key.strip_prefix("measured.")?;
        if leaf == "outline_mm" {
            return Some(source.clone());
        }
        FLAG_KEYS
            .iter()
            .find(|(_, k)| *k == leaf)
            .map(|(f, _)| f.to_string())
    };
    let in_text = |text: String| {
        let mut t = text;
        let keys = std::iter::once("outline_mm").chain(FLAG_KEYS.iter().map(|(_, k)| *k));
        for leaf in keys {
            let key = format!("measured.{leaf}");
            if t.contains(&key) && !t.contains(&format!("({key})")) {
                let flag = flag_of(&key).expect("a key of the list");
                t = t.replacen(&key, &format!("{flag} ({key})"), 1);
            }
        }
        t
    };
    match e {
        Error::Invalid { key, value, rule } => match flag_of(&key) {
            Some(flag) => Error::Invalid {
                key: format!("{flag} ({key})"),
                value,
                rule,
            },
            None => Error::Invalid { key, value, rule },
        },
        Error::Config(t) => Error::Config(in_text(t)),
        Error::Request(t) => Error::Request(in_text(t)),
        other => other,
    }
}

/// Most outline points `seed.toml` holds itself; a longer outline is
/// written to `outline.csv` beside it.
pub const INLINE_OUTLINE_POINTS: usize = 2000;

/// Runs `samara seed`.
pub fn seed(args: &SeedArgs) -> anyhow::Result<()> {
    let spin = crate::progress::Spinner::new("building the seed", args.output.print.quiet);
    let from_flags = args.outline.is_some() || args.image.is_some();
    let named = |e: Error| if from_flags { flags_named(e, args) } else { e };
    let (cfg, note, doc) = match measured_from_flags(args).map_err(named)? {
        Some((m, stem_note)) => {
            let (stem, note) = stem_note.split_once('\u{0}').unwrap_or((&stem_note, ""));
            if let Some(c) = &args.case.config {
                return Err(Error::Request(format!(
                    "--config {} with --outline or --image: give the seed one way, by its \
                     measurements on the command line or by the [measured] section of a file",
                    c.display()
                ))
                .into());
            }
            let mut t = toml::Table::new();
            t.insert(
                "name".into(),
                toml::Value::String(args.name.clone().unwrap_or_else(|| stem.to_string())),
            );
            if let Some(p) = &args.case.preset {
                t.insert("preset".into(), toml::Value::String(p.clone()));
            }
            t.insert("measured".into(), toml::Value::try_from(&m)?);
            let cfg = samara::Config::from_table(&t, None)
                .and_then(|c| c.with_overrides(&args.case.sets))
                .map_err(named)?;
            (cfg, note.to_string(), t)
        }
        None => {
            let (cfg, _) = args.case.resolve()?;
            if cfg.measured.is_none() {
                return Err(Error::Request(
                    "samara seed needs --outline FILE or --image FILE with the weighings, or \
                     --config FILE with a [measured] section"
                        .into(),
                )
                .into());
            }
            let mut t = toml::Table::new();
            t.insert(
                "name".into(),
                toml::Value::String(cfg.case_name().to_string()),
            );
            t.insert("measured".into(), toml::Value::try_from(&cfg.measured)?);
            (cfg, String::new(), t)
        }
    };
    // Every check of the seed before anything is written.
    let seed = samara::Seed::from_config(&cfg).map_err(named)?;
    let m = cfg.measured.as_ref().expect("a measured seed");
    let sp = Specimen::new(m).map_err(named)?;
    let units = cfg.units.clone().unwrap_or_default();
    let morph = sp.morphology(units.fluid_density, units.g);
    let dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("seed-{}", cfg.case_name())));
    // Locked and checked before the work, swapped in whole after it.
    let staged = Staged::folder(&dir, FolderKind::Seed)?;
    let c = sp.chord_m * 1e3;
    let strips: Vec<[f64; 3]> = seed
        .aero
        .strips
        .y_c
        .iter()
        .zip(&seed.aero.strips.chord)
        .zip(&seed.aero.strips.x_le)
        .map(|((&y, &ch), &x)| [y * c, x * c, ch * c])
        .collect();
    let cg = seed.mass.cg_c;
    let v = serde_json::json!({
        "name": cfg.case_name(),
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "source": m.source,
        "trace": if note.is_empty() { serde_json::Value::Null } else { serde_json::json!(note) },
        "morphology": morph,
        "mass": seed.mass.report(seed.geometry.r_n),
        "units": units,
        "drawing": {
            "outline_mm": sp.outline.iter().map(|q| [q[0] * c, q[1] * c]).collect::<Vec<_>>(),
            "nut_axes_mm": sp.nut_axes.map(|a| a * c),
            "vein_mm": sp.vein.map(|v| vec![[v.x * c, (v.y - 0.5 * v.length) * c], [v.x * c, (v.y + 0.5 * v.length) * c]]),
            "cg_mm": [cg.x * c, cg.y * c],
            "gamma_deg": seed.mass.principal.gamma_deg,
            "strips_mm": strips,
        },
    });
    // A long outline goes into its own file beside seed.toml (read
    // relative to it), so that seed.toml stays a file one reads and every
    // command accepts (100 000 points inline were 4 MB, over the limit
    // samara reads a configuration to).
    let mut doc = doc;
    let long = m.outline_mm.len() > INLINE_OUTLINE_POINTS;
    if long {
        if let Some(toml::Value::Table(t)) = doc.get_mut("measured") {
            t.remove("outline_mm");
            t.insert(
                "outline_csv".into(),
                toml::Value::String("outline.csv".into()),
            );
        }
        let mut text = String::from("x_mm,y_mm\n");
        for q in &m.outline_mm {
            text += &format!(
                "{},{}\n",
                samara::table::fmt_f64(q[0]),
                samara::table::fmt_f64(q[1])
            );
        }
        samara::folder::write_file(&staged.dir().join("outline.csv"), text)?;
    }
    let toml_text = format!(
        "# A measured seed, written by `samara seed`; fly it with\n#   samara run --config {}\n{}",
        dir.join("seed.toml").display(),
        toml::to_string(&doc)?
    );
    samara::folder::write_file(&staged.dir().join("seed.toml"), toml_text)?;
    samara::folder::write_file(
        &staged.dir().join("seed.json"),
        serde_json::to_string_pretty(&v)? + "\n",
    )?;
    if !args.output.no_plots {
        samara::present::report::plot_and_report(staged.dir())?;
    }
    staged.commit()?;
    // Cleared before anything is printed.
    spin.finish();
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("samara seed: `{}`", cfg.case_name());
    if !note.is_empty() {
        println!("  {note}");
    }
    let p = morph.principal_kg_m2;
    let lines = [
        format!("length (nut end to tip) {:.2} mm; largest chord c {:.2} mm", morph.length_mm, morph.chord_mm),
        format!(
            "area {:.1} mm² (wing {:.1} mm²); aspect ratio L²/A {:.2}",
            morph.outline_area_mm2, morph.wing_area_mm2, morph.aspect_ratio
        ),
        format!(
            "mass {:.2} mg: nut {:.2} mg{}, vein {:.2} mg",
            morph.mass_mg,
            morph.nut_mass_mg,
            if morph.nut_mass_from_cg { " (from the balance point)" } else { "" },
            morph.vein_mass_mg
        ),
        format!(
            "wing loading {:.3} N/m²; disk loading {:.3} N/m²; disk-loading speed {:.3} m/s",
            morph.wing_loading_n_m2, morph.disk_loading_n_m2, morph.disk_speed_m_s
        ),
        format!(
            "CG {:.2} mm from the nut end, {:.2} mm {} the nut centre",
            morph.cg_mm[0],
            morph.cg_mm[1].abs(),
            if morph.cg_mm[1] < 0.0 { "ahead of" } else { "behind" }
        ),
        format!(
            "principal moments {:.4e}, {:.4e}, {:.4e} kg m² (chordwise, spanwise, normal); gamma {:.2} deg",
            p[0], p[1], p[2], morph.gamma_deg
        ),
        format!(
            "volume {:.1} mm³ (nut, and the wing at {} mm), mean density {:.0} kg/m³",
            morph.volume_mm3, m.wing_thickness_mm, morph.density_kg_m3
        ),
    ];
    for l in lines {
        println!("  {l}");
    }
    println!(
        "output: {} (seed.toml{}, seed.json{}); fly it: samara run --config {}",
        dir.display(),
        if long { ", outline.csv" } else { "" },
        if args.output.no_plots {
            ""
        } else {
            ", outline.svg/png, report.html"
        },
        dir.join("seed.toml").display()
    );
    Ok(())
}

#[distributed_slice(COMMANDS)]
static SEED: CommandSpec = CommandSpec {
    name: "seed",
    place: 170,
    about: "Build a seed from its measurements (outline CSV or photograph, weighings) in SI",
    args: <SeedArgs as clap::Args>::augment_args,
    run: |m| seed(&typed(m)?),
};

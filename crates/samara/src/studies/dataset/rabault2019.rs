//! Rabault, Fauli & Carlson (2019): 3-D-printed two-winged "whirling
//! fruits" with wings curved along their length, dropped in water.
//!
//! Sources of every number below (read, unless said otherwise, from the
//! authors' public repository `jerabaul29/EffectFoldAngleAutorotatingSeeds`:
//! its CAD spreadsheet `CAD/alpha_0_kappa___mm_kappam_20mm.fcstd` and its
//! model scripts `model/figure_2D_maps.py`, `model/generate_seed_profile.py`,
//! `model/compute_force_on_seed.py`; cite J. Rabault, R. A. Fauli,
//! A. Carlson, Phys. Rev. Lett. 122, 024501 (2019), and R. A. Fauli,
//! J. Rabault, A. Carlson, Phys. Rev. E 100, 013108 (2019)):
//!
//! - two wings on opposite sides of a hollow spherical pod of outer radius
//!   10 mm, wall 1 mm, two filling holes of radius 1.5 mm; the pod floods;
//! - each wing a plate of chord 15 mm and thickness 1 mm, its spine a
//!   straight root of 15 mm leaving the pod at the base angle ψ from the
//!   vertical, starting 2.5 mm off the spin axis (the model scripts'
//!   `radial_offset`), then a circular arc of 60 mm and radius `R`
//!   bending outward and down (`total_length = 0.075`, `L = 0.06`);
//! - a pitch of 15° of every section about its own span line, which the
//!   model scripts subtract from the inflow angle (`AOA = wind angle −
//!   wing_pitch`): the leading edge turned *down* from the local plate
//!   normal, `rotor.incidence_deg = −15` in samara's sign;
//! - water: ρ = 1000 kg/m³, ν = 1.0·10⁻⁶ m²/s, g = 9.81 m/s²;
//! - the loading label is the lead's mass in grams (ASSUMED: the labels
//!   are multiples of 0.54 g up to 2.16, as lead shot would be; the
//!   repository does not say). The model scripts' net weight of 1.2 g for
//!   the standard label 2.16 (`seed_loading_kilograms = 0.0012`) is not
//!   used: 2.16 g of lead alone weighs 1.97 g in water, more than that.
//!   The net weight is computed from the parts instead (lead, flooded
//!   shell and plates, each less the water it displaces), with the resin's
//!   density calibrated (`resin_density_g_cm3`, below). Before, the map
//!   `1.2 g (label + b)/(2.16 + b)` was fitted, and `b` came out at
//!   0.63 ± 0.28 g: the resin's net weight over lead's, 0.63 g at
//!   1.18 g/cm³ — the loading trend of the flights is that of the parts;
//! - the section: in the CAD file a circular arc of radius 20 mm across
//!   the 15 mm chord (`wing_radius_curvature`), a camber `h/c = 0.0973`
//!   that thin-aerofoil theory turns into a zero-lift angle and a pitching
//!   moment (`aero.camber`, MODEL §15.4); the authors' scripts stand for it
//!   by a +2.5° shift instead, which is not used;
//! - the polar: the Dickinson et al. (1999) fit, its drag scale calibrated
//!   (`drag_scale`, below; the authors halve it);
//! - the rotor's induced inflow by momentum theory (MODEL §15.6).
//!
//! Lead's density is 11.34 g/cm³ (CRC Handbook). The resin's density is
//! not stated: calibrated, starting from 1.18 g/cm³ (a typical cured
//! photopolymer).

use super::{Calibration, DataSet};
use crate::config::Config;
use crate::error::Result;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// The data set.
pub const DATASET: DataSet = DataSet {
    name: "rabault2019",
    title: "3-D-printed curved two-winged seeds in water (Rabault, Fauli & Carlson, PRL 2019)",
    columns: &["base_angle_deg", "radius_of_curvature_mm", "loading_key_g"],
    flights_csv: include_str!("../../../data/rabault2019/flights.csv"),
    build,
    calibration,
    check,
    along: 1,
    series: 2,
    curve_x: |v| ARC_MM / v[1],
    curve_x_label: "KL = 60 mm / R, arc length over radius of curvature [-]",
};

/// Pod outer radius [mm].
const POD_RADIUS_MM: f64 = 10.0;
/// Pod wall [mm].
const POD_WALL_MM: f64 = 1.0;
/// Filling holes' radius [mm] (two).
const HOLE_RADIUS_MM: f64 = 1.5;
/// Wing chord [mm].
const CHORD_MM: f64 = 15.0;
/// Plate thickness [mm].
const THICKNESS_MM: f64 = 1.0;
/// Spine offset from the spin axis [mm].
const ROOT_OFFSET_MM: f64 = 2.5;
/// Straight root [mm].
const ROOT_MM: f64 = 15.0;
/// Arc [mm].
const ARC_MM: f64 = 60.0;
/// Section pitch about the span line, samara's sign [deg].
const INCIDENCE_DEG: f64 = -15.0;
/// Lead density [mg/mm³].
const LEAD_MG_MM3: f64 = 11.34;
/// The drag coefficient of the pod, a sphere at `Re = w d/ν ≈ 10³–10⁴`
/// (0.47 on the standard drag curve, e.g. F. M. White, Fluid Mechanics,
/// Fig. 7.16): MODEL §11's nut drag.
const POD_CD: f64 = 0.47;
/// The radius of the plate's cross-section, a circular arc across the
/// chord (the CAD's `wing_radius_curvature`) [mm].
const SECTION_RADIUS_MM: f64 = 20.0;
/// Segments of the pod's outline circle.
const CIRCLE_SEGMENTS: usize = 96;

/// The calibration samara ships: fitted by `samara predict --calibrate`
/// on `flights.csv` (28 cases; docs/MODEL.md §15 gives the fit and its
/// leave-one-radius-out errors). Names: `drag_scale` (`aero.drag_scale`)
/// and `resin_density_g_cm3` (the printing resin's density, which sets the
/// net weight of shell and plates). Nothing else is fitted: the camber
/// comes from the CAD's section.
pub fn calibration() -> Calibration {
    Calibration {
        // CALIBRATED on flights.csv (28 case means, 56 residuals,
        // `samara predict --dataset rabault2019 --calibrate`, started from
        // 0.37 and 1.19 g/cm³): χ² = 73.3 for 54 degrees of freedom at
        // σ = 5 %; standard errors scaled by χ²/dof.
        params: vec![
            ("drag_scale".into(), 0.3687, 0.0112),
            ("resin_density_g_cm3".into(), 1.1904, 0.0105),
        ],
    }
}

/// The pod's shell: a sphere less its hollow and the two holes [mm³].
fn shell_mm3() -> f64 {
    let r = POD_RADIUS_MM;
    4.0 / 3.0 * PI * (r.powi(3) - (r - POD_WALL_MM).powi(3))
        - 2.0 * PI * HOLE_RADIUS_MM.powi(2) * POD_WALL_MM
}

/// The net weight in water (weight less buoyancy) of a seed with the lead
/// `label` [g] and resin of density `resin` [g/cm³] [g]: the lead, the
/// flooded shell and the two plates, each less the water it displaces.
pub fn net_weight_g(label: f64, resin: f64) -> f64 {
    let resin_mm3 = shell_mm3() + 2.0 * plate_area_mm2() * THICKNESS_MM;
    label * (1.0 - 1.0 / LEAD_MG_MM3) + (resin - 1.0) * resin_mm3 * 1e-3
}

fn check(v: &[f64]) -> super::RowCheck {
    if !(0.0..=90.0).contains(&v[0]) {
        return Err((
            0,
            "must be a base angle from the vertical in 0..=90 deg".into(),
        ));
    }
    if !(v[1] >= 5.0 && v[1] <= 1e7) {
        return Err((
            1,
            "must be a radius of curvature in 5..=1e7 mm (10000 is the straight wing; below 5 mm \
             the 60 mm arc would wind round more than once)"
                .into(),
        ));
    }
    if !(v[2] > 0.0 && v[2] <= 100.0) {
        return Err((
            2,
            "must be a loading label in grams, > 0 and at most 100".into(),
        ));
    }
    Ok(())
}

/// The section's relative camber `h/c`: the sagitta of the CAD's arc of
/// radius 20 mm over the 15 mm chord, 1.459 mm, so 0.0973 (thin-aerofoil
/// theory then gives the zero-lift angle −2h/c = −11.1° and
/// `C_m,c/4 = −π h/c = −0.306`, MODEL §15.4).
pub fn camber() -> f64 {
    let (r, h) = (SECTION_RADIUS_MM, 0.5 * CHORD_MM);
    (r - (r * r - h * h).sqrt()) / CHORD_MM
}

/// Area of one flat wing outside the pod's footprint circle [mm²].
fn plate_area_mm2() -> f64 {
    let (r, h) = (POD_RADIUS_MM, 0.5 * CHORD_MM);
    // ∫_{−h}^{h} (√(r² − x²) − offset) dx: the plate from the offset up to
    // the circle, which lies above the offset all across the chord.
    let half_disk = h * (r * r - h * h).sqrt() + r * r * (h / r).asin();
    CHORD_MM * (ROOT_MM + ARC_MM) - (half_disk - 2.0 * h * ROOT_OFFSET_MM)
}

/// The configuration of the seed at base angle `v[0]`, radius `v[1]` and
/// loading label `v[2]`.
fn build(v: &[f64], cal: &Calibration) -> Result<Config> {
    Config::from_toml_str(&config_text(v, cal), Some("thesis-geometry"))
}

/// [`build`]'s configuration as the text of a configuration file
/// (`examples/seeds/rabault2019.toml` is the standard case's).
pub fn config_text(v: &[f64], cal: &Calibration) -> String {
    let (psi, radius, label) = (v[0], v[1], v[2]);
    let (r, h, yc) = (POD_RADIUS_MM, 0.5 * CHORD_MM, POD_RADIUS_MM);
    // The silhouette (nut end at y = 0): the pod's circle, then the plate
    // from where it leaves the circle to its tip, flat along the span.
    let a0 = ((r * r - h * h).sqrt()).atan2(h);
    let (start, end) = (a0, PI - a0 - 2.0 * PI);
    let mut pts: Vec<[f64; 2]> = (0..=CIRCLE_SEGMENTS)
        .map(|i| {
            let t = start + (end - start) * i as f64 / CIRCLE_SEGMENTS as f64;
            [r * t.cos(), yc + r * t.sin()]
        })
        .collect();
    let tip = yc + ROOT_OFFSET_MM + ROOT_MM + ARC_MM;
    pts.push([-h, tip]);
    pts.push([h, tip]);
    // Volumes and masses: the flooded shell and the lead make the nut,
    // each plate is its area times its thickness (water: 1 mg/mm³).
    let shell = shell_mm3();
    let lead = label * 1e3 / LEAD_MG_MM3;
    let plate_v = plate_area_mm2() * THICKNESS_MM;
    let resin = cal.get("resin_density_g_cm3");
    let plate_m = resin * plate_v;
    let nut_m = resin * shell + label * 1e3;
    let mut t = String::new();
    let _ = writeln!(t, "name = \"rabault2019-psi{psi}-R{radius}-L{label}\"");
    let _ = writeln!(t, "[measured]");
    let _ = writeln!(
        t,
        "source = \"Rabault, Fauli & Carlson 2019 (PRL 122, 024501): geometry from the authors' CAD and model scripts\""
    );
    let _ = write!(t, "outline_mm = [");
    for (i, p) in pts.iter().enumerate() {
        let _ = write!(
            t,
            "{}[{:?}, {:?}]",
            if i > 0 { ", " } else { "" },
            p[0],
            p[1]
        );
    }
    let _ = writeln!(t, "]");
    let d = 2.0 * r;
    let _ = writeln!(t, "mass_mg = {:?}", nut_m + plate_m);
    let _ = writeln!(t, "nut_mass_mg = {nut_m:?}");
    let _ = writeln!(
        t,
        "nut_length_mm = {d:?}\nnut_width_mm = {d:?}\nnut_thickness_mm = {d:?}"
    );
    let _ = writeln!(t, "wing_thickness_mm = {THICKNESS_MM:?}");
    let _ = writeln!(t, "volume_mm3 = {:?}", shell + lead + plate_v);
    let _ = writeln!(t, "[rotor]\nwings = 2\nincidence_deg = {INCIDENCE_DEG:?}");
    let _ = writeln!(
        t,
        "[rotor.spine]\nroot_offset_mm = {ROOT_OFFSET_MM:?}\nbase_angle_deg = {psi:?}\n\
         root_length_mm = {ROOT_MM:?}\narc_length_mm = {ARC_MM:?}\narc_radius_mm = {radius:?}\n\
         arc_hinges = 32"
    );
    let _ = writeln!(t, "[units]\nfluid_density = 1000.0\ng = 9.81");
    let _ = writeln!(
        t,
        "[aero]\nkinematics = \"three-quarter-chord\"\ninflow = \"momentum\"\nnut_drag = true\n\
         nut_cd = {POD_CD:?}\ncamber = {:?}\ndrag_scale = {:?}",
        camber(),
        cal.get("drag_scale"),
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plate_outside_the_pod_matches_a_sum_over_thin_slices() {
        let (r, h) = (POD_RADIUS_MM, 0.5 * CHORD_MM);
        let n = 200_000;
        let inside: f64 = (0..n)
            .map(|i| {
                let x = -h + (i as f64 + 0.5) * 2.0 * h / n as f64;
                ((r * r - x * x).sqrt() - ROOT_OFFSET_MM).max(0.0) * 2.0 * h / n as f64
            })
            .sum();
        let want = CHORD_MM * (ROOT_MM + ARC_MM) - inside;
        assert!(
            (plate_area_mm2() - want).abs() < 1e-6,
            "{} vs {want}",
            plate_area_mm2()
        );
    }

    /// The configuration's mass less its displaced water is the net
    /// weight of the parts: 2.16 g of lead (1.9695 g in water) and, at
    /// 1.18 g/cm³, the shell of 1121.02 mm³ (a sphere of 10 mm less one of
    /// 9 mm and two holes of 1.5 mm through 1 mm) and two plates of
    /// 1028.09 mm³ each (3177.20 mm³ of resin, 0.5719 g in water), by hand.
    #[test]
    fn the_net_weight_is_that_of_the_parts() {
        let by_hand = 2.16 * (1.0 - 1.0 / 11.34) + 0.18 * 3.177_20;
        assert!(
            (net_weight_g(2.16, 1.18) - by_hand).abs() < 2e-5,
            "{}",
            net_weight_g(2.16, 1.18)
        );
        for (label, resin) in [(0.54, 1.1), (2.16, 1.18), (4.0, 1.4)] {
            let cal = calibration().with(&[0.5, resin]);
            let cfg = build(&[0.0, 26.0, label], &cal).unwrap();
            let m = cfg.measured.as_ref().unwrap();
            let plate = plate_area_mm2() * THICKNESS_MM;
            // The file's volume counts one plate; the rotor adds the other.
            let net = (m.mass_mg + resin * plate - (m.volume_mm3.unwrap() + plate)) * 1e-3;
            assert!((net - net_weight_g(label, resin)).abs() < 1e-12, "{net}");
        }
    }
}

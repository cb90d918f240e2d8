//! The columns of `timeseries.csv`, each declared once: its name, how its
//! value is read from an output sample, whether it needs `[units]`, and
//! whether the 3-D viewer plays it. The file's header, its rows, the
//! columns kept in memory (for the figures and Python), the size estimate
//! and the viewer all read this one list.
//!
//! Columns are declared in groups, entries of the `linkme` distributed
//! slice [`TIMESERIES`], and stand in the file in the order of the groups'
//! places, then of their order in the group; so a new column is one entry
//! in the file that computes it (as `tests/column_example.rs` does).

use super::Scales;
use crate::flight::analysis::Flight;
use linkme::distributed_slice;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

/// How a column's value is read from an output sample: `None` is an
/// empty cell (a value the sample does not have).
#[derive(Clone, Copy)]
pub enum Value {
    /// Non-dimensional, from the sample alone.
    Plain(fn(&Flight) -> Option<f64>),
    /// In SI units, from the sample and the scales of `[units]`: written
    /// only when `[units]` is given.
    Si(fn(&Flight, &Scales) -> Option<f64>),
}

/// One column of `timeseries.csv`.
#[derive(Clone, Copy)]
pub struct Column {
    /// Its name in the header.
    pub name: &'static str,
    /// Its value.
    pub value: Value,
    /// Whether the 3-D viewer (`flight.html`) plays it.
    pub viewer: bool,
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Column").field("name", &self.name).finish()
    }
}

impl Column {
    /// Whether a run with (`units`) or without `[units]` writes it.
    pub fn written(&self, units: bool) -> bool {
        units || matches!(self.value, Value::Plain(_))
    }

    /// Its value at the sample `f` (`scales` given when `[units]` is).
    #[inline]
    pub fn at(&self, f: &Flight, scales: Option<&Scales>) -> Option<f64> {
        match (self.value, scales) {
            (Value::Plain(v), _) => v(f),
            (Value::Si(v), Some(s)) => v(f, s),
            (Value::Si(_), None) => None,
        }
    }
}

/// Columns declared together, standing in the file at `place`.
#[derive(Debug, Clone, Copy)]
pub struct ColumnGroup {
    /// Where the group stands: groups are sorted on it (the state and
    /// observables at 0, the SI columns at 1000).
    pub place: u16,
    /// Its columns, in their order.
    pub columns: &'static [Column],
}

/// Every group of columns of `timeseries.csv`, wherever declared.
#[distributed_slice]
pub static TIMESERIES: [ColumnGroup];

const DEG: f64 = 180.0 / PI;

/// A plain column.
const fn plain(name: &'static str, viewer: bool, v: fn(&Flight) -> Option<f64>) -> Column {
    Column {
        name,
        value: Value::Plain(v),
        viewer,
    }
}

/// An SI column.
const fn si(name: &'static str, v: fn(&Flight, &Scales) -> Option<f64>) -> Column {
    Column {
        name,
        value: Value::Si(v),
        viewer: false,
    }
}

/// The state, the observables and the loads of a sample (MODEL §7, §8),
/// non-dimensional.
#[distributed_slice(TIMESERIES)]
static STATE: ColumnGroup = ColumnGroup {
    place: 0,
    columns: &[
        plain("t", true, |f| Some(f.t)),
        plain("x", true, |f| Some(f.state.x_lab[0])),
        plain("y", true, |f| Some(f.state.x_lab[1])),
        plain("z", true, |f| Some(f.state.x_lab[2])),
        plain("u", false, |f| Some(f.state.u_lab[0])),
        plain("v", false, |f| Some(f.state.u_lab[1])),
        plain("w", false, |f| Some(f.state.u_lab[2])),
        plain("qw", true, |f| Some(f.state.q[0])),
        plain("qx", true, |f| Some(f.state.q[1])),
        plain("qy", true, |f| Some(f.state.q[2])),
        plain("qz", true, |f| Some(f.state.q[3])),
        plain("p", true, |f| Some(f.state.omega_body[0])),
        plain("q", true, |f| Some(f.state.omega_body[1])),
        plain("r", true, |f| Some(f.state.omega_body[2])),
        plain("w_d", true, |f| Some(f.w_d)),
        plain("omega", true, |f| Some(f.omega)),
        plain("omega_abs", false, |f| Some(f.omega_abs)),
        plain("beta_deg", true, |f| Some(f.beta * DEG)),
        plain("theta_deg", true, |f| Some(f.theta * DEG)),
        plain("psi_deg", false, |f| Some(f.psi * DEG)),
        plain("lambda", false, |f| f.lambda),
        plain("icr_x", false, |f| f.icr_lab.map(|v| v[0])),
        plain("icr_y", false, |f| f.icr_lab.map(|v| v[1])),
        plain("icr_z", false, |f| f.icr_lab.map(|v| v[2])),
        plain("r_gyration", false, |f| f.r_g),
        plain("cf_x", false, |f| f.cf.map(|v| v[0])),
        plain("cf_y", false, |f| f.cf.map(|v| v[1])),
        plain("cf_z", false, |f| f.cf.map(|v| v[2])),
        plain("cm_x", false, |f| f.cm.map(|v| v[0])),
        plain("cm_y", false, |f| f.cm.map(|v| v[1])),
        plain("cm_z", false, |f| f.cm.map(|v| v[2])),
        plain("fx", false, |f| Some(f.loads.force[0])),
        plain("fy", false, |f| Some(f.loads.force[1])),
        plain("fz", false, |f| Some(f.loads.force[2])),
        plain("mx", false, |f| Some(f.loads.moment[0])),
        plain("my", false, |f| Some(f.loads.moment[1])),
        plain("mz", false, |f| Some(f.loads.moment[2])),
        plain("tip_x", true, |f| Some(f.tip_lab[0])),
        plain("tip_y", true, |f| Some(f.tip_lab[1])),
        plain("tip_z", true, |f| Some(f.tip_lab[2])),
    ],
};

/// The same in SI units, when `[units]` is given.
#[distributed_slice(TIMESERIES)]
static SI: ColumnGroup = ColumnGroup {
    place: 1000,
    columns: &[
        si("t_s", |f, s| Some(f.t * s.time_s)),
        si("x_m", |f, s| Some(f.state.x_lab[0] * s.length_m)),
        si("y_m", |f, s| Some(f.state.x_lab[1] * s.length_m)),
        si("z_m", |f, s| Some(f.state.x_lab[2] * s.length_m)),
        si("w_d_m_s", |f, s| Some(f.w_d * s.velocity_m_s)),
        si("omega_rad_s", |f, s| Some(f.omega * s.rate_rad_s)),
        si("omega_rev_s", |f, s| Some(f.omega * s.rate_rad_s / TAU)),
        si("r_gyration_m", |f, s| f.r_g.map(|r| r * s.length_m)),
    ],
};

/// Every column of `timeseries.csv` in its order (groups by place; the
/// same order whatever the link order).
pub fn timeseries_columns() -> &'static [Column] {
    static SORTED: OnceLock<Vec<Column>> = OnceLock::new();
    SORTED.get_or_init(|| {
        let mut groups: Vec<&ColumnGroup> = TIMESERIES.iter().collect();
        groups.sort_by_key(|g| (g.place, g.columns.first().map(|c| c.name)));
        groups
            .iter()
            .flat_map(|g| g.columns.iter().copied())
            .collect()
    })
}

/// The columns a run with (`units`) or without `[units]` writes.
pub fn written_columns(units: bool) -> impl Iterator<Item = &'static Column> {
    timeseries_columns()
        .iter()
        .filter(move |c| c.written(units))
}

/// Their names.
pub fn column_names(units: bool) -> Vec<&'static str> {
    written_columns(units).map(|c| c.name).collect()
}

/// The values of one `timeseries.csv` row (the columns written with
/// `scales` or without) into `cells`, which is cleared first. A missing
/// value is `None` (an empty cell).
pub fn timeseries_values(f: &Flight, scales: Option<&Scales>, cells: &mut Vec<Option<f64>>) {
    cells.clear();
    cells.extend(written_columns(scales.is_some()).map(|c| c.at(f, scales)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_the_si_columns_follow_the_others() {
        let all = column_names(true);
        let mut sorted = all.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), all.len(), "a name stands twice: {all:?}");
        let plain = column_names(false);
        assert_eq!(&all[..plain.len()], &plain[..]);
        assert_eq!(all.len(), plain.len() + 8);
    }
}

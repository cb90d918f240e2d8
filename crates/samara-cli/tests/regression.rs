//! With every optional term of MODEL §11 off, the thesis presets give
//! exactly the numbers samara gave before those terms existed (stored in
//! `tests/data/regression/`, recorded at commit d798bf3): the new physics
//! must cost the thesis cases nothing, not even a last bit. That holds
//! where the build fuses multiply-adds as the recording's did; elsewhere
//! the numbers are compared to 1e-12 of their size (not yet run on such a
//! host: a tumbling flight may amplify the last bits beyond that).

mod common;
use common::samara;
use serde_json::Value;

/// Whether this build fuses multiply-adds as the recording's did (x86-64
/// since Haswell with `target-cpu=native`, every ARM64): then the strip
/// loop (`model/lanes.rs`) rounds as it did, to the last bit. A build
/// without them rounds each product apart, and agrees to the last few bits
/// only.
const SAME_ROUNDING: bool = cfg!(any(target_feature = "fma", target_arch = "aarch64"));

/// `now` equals `then`: to the last bit where [`SAME_ROUNDING`], else each
/// number to 1e-12 of its size (a flight of 6000 steps accumulates a few
/// hundred roundings of 1e-16).
fn same_value(now: &Value, then: &Value) -> bool {
    if SAME_ROUNDING {
        return now == then;
    }
    match (now, then) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
        }
        (Value::Array(a), Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same_value(x, y))
        }
        (Value::Object(a), Value::Object(b)) => {
            a.len() == b.len()
                && a.iter()
                    .all(|(k, x)| b.get(k).is_some_and(|y| same_value(x, y)))
        }
        _ => now == then,
    }
}

/// Every recorded key is there with the recorded value (see
/// [`same_value`]); keys the output gained since the recording (such as
/// `groups`) are not part of it.
fn same_as_recorded(now: &Value, then: &Value, what: &str) {
    let then = then.as_object().expect("a recorded object");
    for (k, v) in then {
        assert!(
            now.get(k).is_some_and(|n| same_value(n, v)),
            "{what}: `{k}` changed: {:?} against {v}",
            now.get(k)
        );
    }
}

fn data(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/regression")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn thesis_runs_are_bit_for_bit_what_they_were() {
    for preset in ["thesis", "thesis-geometry"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r");
        let (code, text, err) = samara(&[
            "run",
            "--json",
            "--no-plots",
            "--preset",
            preset,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let mut now: Value = serde_json::from_str(&text).unwrap();
        now.as_object_mut().unwrap().remove("timing");
        let then: Value = serde_json::from_str(&data(&format!("run-{preset}.json"))).unwrap();
        same_as_recorded(&now, &then, &format!("{preset}: run --json"));
        let series = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        let cells = |line: &str| -> Value {
            Value::Array(
                line.split(',')
                    .map(|c| {
                        c.parse::<f64>()
                            .map_or(Value::String(c.into()), Value::from)
                    })
                    .collect(),
            )
        };
        let (last, recorded) = (
            series.lines().last().unwrap(),
            data(&format!("timeseries-last-{preset}.csv")),
        );
        assert!(
            if SAME_ROUNDING {
                last == recorded.trim_end()
            } else {
                same_value(&cells(last), &cells(recorded.trim_end()))
            },
            "{preset}: the last sample changed: {last}"
        );
    }
}

#[test]
fn thesis_equilibrium_is_bit_for_bit_what_it_was() {
    let (code, text, err) = samara(&["steady", "--json"]);
    assert_eq!(code, 0, "{err}");
    let mut now: Value = serde_json::from_str(&text).unwrap();
    now.as_object_mut().unwrap().remove("iterations");
    let then: Value = serde_json::from_str(&data("steady-thesis.json")).unwrap();
    same_as_recorded(&now, &then, "steady --json");
}

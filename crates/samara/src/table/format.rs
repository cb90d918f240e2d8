//! How samara writes a number: the shortest decimals that read back to
//! the same bits (empty for a missing value), a value to so many
//! significant figures, a count with its noun.

/// A value as it appears in a CSV cell.
pub fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        // Whole numbers (strip counts, densities) without a trailing `.0`.
        toml::Value::Float(f) if f.fract() == 0.0 && f.abs() < 1e15 => format!("{}", *f as i64),
        toml::Value::Float(f) => fmt_f64(*f),
        other => other.to_string(),
    }
}

/// Shortest round-trip form of a finite number; empty for non-finite.
pub fn fmt_f64(x: f64) -> String {
    let mut s = String::new();
    if x.is_finite() {
        push_shortest(&mut s, &mut zmij::Buffer::new(), x);
    }
    s
}

/// Appends the shortest round-trip form of the finite `x`, written as
/// samara has always written it (`1e16`, `2.5e-7`: no `+` in an exponent).
/// `zmij` gives the same digits as `ryu`, which samara used before, about
/// twice as fast; the time series of a run is 240 000 of them.
pub fn push_shortest(out: &mut String, buf: &mut zmij::Buffer, x: f64) {
    let s = buf.format_finite(x);
    // Below 1e16 both write plain decimals or negative exponents.
    if x.abs() < 1e16 {
        out.push_str(s);
        return;
    }
    match s.split_once("e+") {
        Some((m, e)) => {
            out.push_str(m);
            out.push('e');
            out.push_str(e);
        }
        None => out.push_str(s),
    }
}

/// `x` rounded to `digits` significant digits and written shortest: a
/// derived value (an angle turned from radians) without the round-off of
/// its last digits (`29.999999999999996` prints `30.0`).
pub fn fmt_sig(x: f64, digits: usize) -> String {
    if !x.is_finite() || x == 0.0 {
        return fmt_f64(x);
    }
    let rounded: f64 = format!("{:.*e}", digits.saturating_sub(1), x)
        .parse()
        .unwrap_or(x);
    fmt_f64(rounded)
}

/// `v`, or 0 when it prints as zero at `decimals` places: a value zero to
/// rounding (a symmetric rotor's sideways speed) prints as 0, not -0.
pub fn zero_at(v: f64, decimals: i32) -> f64 {
    if v.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        v
    }
}

/// `n` with its noun, singular for one (`1 point`, `3 points`; nouns
/// whose plural is `+s`).
pub fn counted(n: usize, one: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {one}s")
    }
}

/// [`fmt_f64`] of a value that may be missing.
pub fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, fmt_f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_shortest_and_read_back_to_the_bit() {
        for (x, text) in [
            (1.0, "1.0"),
            (0.1, "0.1"),
            (-2.5e-7, "-2.5e-7"),
            (1e16, "1e16"),
            (9.999999999999998e15, "9999999999999998.0"),
            (-1.5e15, "-1500000000000000.0"),
            (-3.25e300, "-3.25e300"),
            (2.9475082100892724e16, "2.9475082100892724e16"),
        ] {
            assert_eq!(fmt_f64(x), text);
        }
        assert_eq!(fmt_f64(f64::NAN), "");
        assert_eq!(fmt_sig(30f64.to_radians().to_degrees(), 12), "30.0");
        assert_eq!(fmt_sig(-0.1234567890123456, 12), "-0.123456789012");
        assert_eq!(fmt_sig(2.5e-7, 12), "2.5e-7");
        let check = |x: f64| {
            let t = fmt_f64(x);
            assert!(!t.contains('+'), "{t}");
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{t}");
        };
        // Bits spread over the whole range of finite numbers (a fixed
        // xorshift stream): each one's text parses back to the same bits.
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = f64::from_bits(s);
            if x.is_finite() {
                check(x);
            }
        }
        // Densely about 1e16, where the exponent form starts.
        for k in 0..=4000 {
            let x = 10f64.powf(15.0 + k as f64 / 2000.0);
            check(x);
            check(-x.next_up());
        }
    }
}

//! Outline tables as the tools that trace seeds write them (MODEL §13.1):
//! samara's own `x_mm,y_mm` in the seed's frame, and an image's `X,Y`
//! as ImageJ's "Save XY Coordinates" or its Results table writes them
//! (with or without an index column, or no header at all), separated by
//! commas, tabs or semicolons (a semicolon file may use decimal commas).
//! Read with the `csv` crate; every bad line is named by the file's own
//! line number.

use super::{validate, MAX_CSV_BYTES, MAX_OUTLINE_POINTS};
use crate::error::{Error, Result};

/// The frame an outline table's points are in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutlineFrame {
    /// `x_mm,y_mm`: the seed's frame in millimetres, `y` along the span
    /// from the nut end, `x` from the leading to the trailing edge.
    Seed,
    /// `X,Y` (or two unnamed columns): an image's frame, `X` to the right
    /// and `Y` down, in pixels or calibrated units the file does not say.
    Image,
}

/// The points of an outline table, unchecked, as the file gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlineTable {
    /// The points in the file's order.
    pub points: Vec<[f64; 2]>,
    /// Each point's line in the file (1-based).
    pub lines: Vec<usize>,
    /// The frame the columns name.
    pub frame: OutlineFrame,
    /// The separator found: `,`, `\t` or `;`.
    pub delimiter: char,
}

impl OutlineTable {
    /// How the table was read, for a note: "columns X,Y, tab-separated".
    pub fn describe(&self) -> String {
        let cols = match self.frame {
            OutlineFrame::Seed => "columns x_mm,y_mm",
            OutlineFrame::Image => "columns X,Y",
        };
        let sep = match self.delimiter {
            '\t' => "tab-separated",
            ';' => "semicolon-separated",
            _ => "comma-separated",
        };
        format!("{cols}, {sep}")
    }
}

/// Reads an outline CSV in the seed's frame (`x_mm,y_mm`, a header line
/// first; `#` lines are comments), checked: every bad line is named. A
/// table in an image's frame (`X,Y`) is refused with the command that
/// reads it.
pub fn outline_from_csv(path: &std::path::Path) -> Result<Vec<[f64; 2]>> {
    let name = path.display().to_string();
    let text = crate::config::read_input_file(path, MAX_CSV_BYTES)
        .map_err(|e| Error::Request(format!("{name}: {e}")))?;
    outline_from_csv_text(&name, &text)
}

/// Reads the file `path` as [`read_outline_table`] does.
pub fn read_outline_table_file(path: &std::path::Path) -> Result<OutlineTable> {
    let name = path.display().to_string();
    let text = crate::config::read_input_file(path, MAX_CSV_BYTES)
        .map_err(|e| Error::Request(format!("{name}: {e}")))?;
    read_outline_table(&name, &text)
}

/// [`outline_from_csv`] on text already read; `name` names it in errors.
pub fn outline_from_csv_text(name: &str, text: &str) -> Result<Vec<[f64; 2]>> {
    let t = read_outline_table(name, text)?;
    if t.frame == OutlineFrame::Image {
        return Err(Error::Request(format!(
            "{name}: its columns are X,Y, an image's coordinates (as ImageJ writes them), \
             not the seed's frame x_mm,y_mm; make the seed from it with `samara seed \
             --outline {name} --outline-unit mm` (or `--outline-unit px --mm-per-pixel MM`), \
             which turns it into the seed's frame and writes x_mm,y_mm"
        )));
    }
    let lines = t.lines;
    validate(name, t.points, &|k| format!("line {}", lines[k]))
}

/// Reads the points of an outline table in any of the forms of the module
/// doc, without checking the outline itself.
pub fn read_outline_table(name: &str, text: &str) -> Result<OutlineTable> {
    use crate::table::records::{records, Comments};
    let (rows, delimiter) = records(text, Comments::WholeLines, None)
        .map_err(|e| Error::Request(format!("{name}: not a table of x_mm,y_mm or X,Y ({e})")))?;
    let mut records = rows.into_iter();
    // A semicolon table may write decimal commas (spreadsheets in much of
    // Europe do).
    let number = |c: &str| -> Option<f64> {
        let v = if delimiter == b';' {
            c.replace(',', ".").parse::<f64>()
        } else {
            c.parse::<f64>()
        };
        v.ok().filter(|v| v.is_finite())
    };
    let Some((header_line, header)) = records.next() else {
        return Err(Error::Request(format!(
            "{name}: empty; expected a header x_mm,y_mm (or ImageJ's X,Y)"
        )));
    };
    let cols: Vec<String> = header.iter().map(str::to_lowercase).collect();
    let find = |n: &str| cols.iter().position(|c| c == n);
    let mut points = Vec::new();
    let mut lines = Vec::new();
    let (frame, ix, iy) = match (find("x_mm"), find("y_mm"), find("x"), find("y")) {
        (Some(ix), Some(iy), _, _) => (OutlineFrame::Seed, ix, iy),
        (_, _, Some(ix), Some(iy)) => (OutlineFrame::Image, ix, iy),
        _ => {
            // No header: two numbers a line, as ImageJ's XY writer gives
            // them (image coordinates).
            let nums: Vec<Option<f64>> = header.iter().map(number).collect();
            if nums.len() == 2 && nums.iter().all(Option::is_some) {
                points.push([nums[0].unwrap_or(0.0), nums[1].unwrap_or(0.0)]);
                lines.push(header_line);
                (OutlineFrame::Image, 0, 1)
            } else {
                return Err(Error::Request(format!(
                    "{name}: the header `{}` has neither columns x_mm,y_mm (the seed's frame, \
                     mm) nor X,Y (an image's, as ImageJ writes them); separate the columns \
                     by commas, tabs or semicolons",
                    header
                        .iter()
                        .collect::<Vec<_>>()
                        .join(&(delimiter as char).to_string())
                        .chars()
                        .take(80)
                        .collect::<String>()
                )));
            }
        }
    };
    let expected = match frame {
        OutlineFrame::Seed => "x_mm,y_mm",
        OutlineFrame::Image => "X,Y",
    };
    for (line, r) in records {
        if points.len() >= MAX_OUTLINE_POINTS {
            return Err(Error::Request(format!(
                "{name}: more than {MAX_OUTLINE_POINTS} points; simplify the trace"
            )));
        }
        let num = |k: usize| -> Result<f64> {
            let c = r.get(k).unwrap_or("");
            number(c).ok_or_else(|| {
                Error::Request(format!(
                    "{name}: line {line}: `{}` is not a number (expected {expected})",
                    c.chars().take(40).collect::<String>()
                ))
            })
        };
        points.push([num(ix)?, num(iy)?]);
        lines.push(line);
    }
    Ok(OutlineTable {
        points,
        lines,
        frame,
        delimiter: delimiter as char,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plane::PlaneMoments;

    #[test]
    fn an_outline_csv_may_quote_its_fields_and_errors_name_the_file_line() {
        let text = "\u{feff}# traced in a spreadsheet\n\"X_mm\",\"y_mm\",\"note\"\n\n\
                    0,0,\"a, quoted note\"\n4,0,\n4,3,x\n0,3,\n";
        let p = outline_from_csv_text("o.csv", text).unwrap();
        assert_eq!(p.len(), 4);
        assert!((PlaneMoments::of_polygon(&p).a - 12.0).abs() < 1e-12);
        let bad = "x_mm,y_mm\n0,0\n# a comment\n4,zero\n4,3\n";
        let e = outline_from_csv_text("o.csv", bad).unwrap_err().to_string();
        assert!(e.contains("o.csv: line 4: `zero` is not a number"), "{e}");
    }

    /// ImageJ's forms: `X,Y`; ` ,X,Y` with an index column (its Results
    /// table); tab-separated; no header; and a semicolon table with
    /// decimal commas. Each gives the same four points in the image frame.
    #[test]
    fn imagej_tables_in_every_common_form_give_the_same_points() {
        let want = vec![[10.5, 20.0], [40.0, 20.0], [40.0, 50.25], [10.5, 50.25]];
        let forms = [
            ("X,Y\n10.5,20\n40,20\n40,50.25\n10.5,50.25\n", ','),
            (" ,X,Y\n1,10.5,20\n2,40,20\n3,40,50.25\n4,10.5,50.25\n", ','),
            ("X\tY\n10.5\t20\n40\t20\n40\t50.25\n10.5\t50.25\n", '\t'),
            ("10.5\t20\n40\t20\n40\t50.25\n10.5\t50.25\n", '\t'),
            ("X;Y\n10,5;20\n40;20\n40;50,25\n10,5;50,25\n", ';'),
        ];
        for (text, sep) in forms {
            let t = read_outline_table("xy.csv", text).unwrap();
            assert_eq!(t.frame, OutlineFrame::Image, "{text}");
            assert_eq!(t.delimiter, sep, "{text}");
            assert_eq!(t.points, want, "{text}");
        }
        // The seed's own frame, tab-separated, and its line numbers.
        let t = read_outline_table("o.tsv", "x_mm\ty_mm\n0\t0\n\n4\t0\n4\t3\n").unwrap();
        assert_eq!(t.frame, OutlineFrame::Seed);
        assert_eq!(t.lines, vec![2, 4, 5]);
        // An image table is not a seed outline: the message says how to
        // make one.
        let e = outline_from_csv_text("xy.csv", forms[0].0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--outline-unit"), "{e}");
        let e = read_outline_table("xy.csv", "a,b,c\n1,2,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("neither columns x_mm,y_mm"), "{e}");
        let e = read_outline_table("xy.csv", "X\tY\n1\t2\n3\tfoo\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3: `foo` is not a number (expected X,Y)"),
            "{e}"
        );
    }
}

//! Input tables as people write them, read with the `csv` crate: a
//! byte-order mark dropped, `#` comments (whole lines, or from the `#` to
//! the end of the line where the table allows it) and blank lines skipped,
//! quoted fields, cells trimmed, and every record with its line in the
//! file, for errors that name it. Outline tables and polar tables use it.

/// How comments are marked in a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comments {
    /// Only lines that start with `#` (a quoted cell may hold a `#`).
    WholeLines,
    /// Everything from a `#` to the end of its line.
    ToEndOfLine,
}

/// The separator of a table: a tab or a semicolon if its first line with
/// content has one, a comma otherwise.
pub fn delimiter_of(text: &str) -> u8 {
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if first.contains('\t') {
        b'\t'
    } else if first.contains(';') {
        b';'
    } else {
        b','
    }
}

/// The non-blank records of `text` with the 1-based line each starts on.
/// `delimiter`: `None` to detect it by [`delimiter_of`]; the one used is
/// returned.
pub fn records(
    text: &str,
    comments: Comments,
    delimiter: Option<u8>,
) -> Result<(Vec<(usize, csv::StringRecord)>, u8), csv::Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Comments are blanked, not dropped, so that the line numbers stay the
    // file's.
    let text: String = text
        .lines()
        .map(|l| match comments {
            Comments::WholeLines if l.trim_start().starts_with('#') => "",
            Comments::ToEndOfLine => l.split('#').next().unwrap_or(""),
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n");
    let delimiter = delimiter.unwrap_or_else(|| delimiter_of(&text));
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .delimiter(delimiter)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let bytes = text.as_bytes();
    // One more than the line breaks before the record's first byte (the
    // reader's position is where it began to read, before the blank lines
    // it skipped).
    let line_of = |r: &csv::StringRecord| {
        r.position().map_or(0, |p| {
            let mut at = (p.byte() as usize).min(bytes.len());
            while at < bytes.len() && (bytes[at] == b'\n' || bytes[at] == b'\r') {
                at += 1;
            }
            1 + bytes[..at].iter().filter(|&&b| b == b'\n').count()
        })
    };
    let mut out = Vec::new();
    for r in rdr.records() {
        let r = r?;
        if r.iter().any(|c| !c.is_empty()) {
            out.push((line_of(&r), r));
        }
    }
    Ok((out, delimiter))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_keep_the_file_line_numbers_through_comments_and_blanks() {
        let text = "\u{feff}# a comment\na,b\n\n1,\"x, y\"  # tail\n\t\n2,3\n";
        let (r, d) = records(text, Comments::ToEndOfLine, None).unwrap();
        assert_eq!(d, b',');
        let lines: Vec<usize> = r.iter().map(|(l, _)| *l).collect();
        assert_eq!(lines, vec![2, 4, 6]);
        assert_eq!(&r[1].1[1], "x, y");
        // Whole-line comments only: a `#` inside a cell stays.
        let (r, _) = records("a\tb\n1\tx#2\n", Comments::WholeLines, None).unwrap();
        assert_eq!(&r[1].1[1], "x#2");
        assert_eq!(delimiter_of("\n\nx;y\n"), b';');
    }
}

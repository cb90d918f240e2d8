//! Joining the shard folders of one sweep into the folder the unsharded
//! sweep would have written.

use super::axis::{Axis, Values};
use super::rows::{each_row, RowIndex};
use super::{point_of, Shard};
use crate::error::{Error, Result};
use crate::folder::{FolderKind, FolderLock};
use crate::table::{cell, BoundedLines};
use std::path::{Path, PathBuf};

/// What [`merge`] made.
#[derive(Debug, Clone)]
pub struct MergeOutcome {
    /// Rows of the merged `results.csv`, in point order (as the unsharded
    /// sweep writes them).
    pub rows: usize,
    /// That file.
    pub results: PathBuf,
    /// The merged folder.
    pub dir: PathBuf,
    /// How many shard folders went in.
    pub shards: usize,
    /// The merged `sweep.json` (with the shards' `request`, if any).
    pub record: serde_json::Value,
}

/// Joins the complete shard folders of one sweep into `out`, which then
/// holds what the unsharded sweep would have written: `results.csv` the
/// same byte for byte (but for the `wall_s` timings) and `sweep.json`
/// without a shard. Every shard must be there once and finished; a shard
/// still being written (its folder locked) is refused.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeOutcome> {
    let Some(first) = dirs.first() else {
        return Err(Error::Request(
            "samara merge needs the shard folders to merge".into(),
        ));
    };
    let mut locks = Vec::with_capacity(dirs.len() + 1);
    let mut records = Vec::with_capacity(dirs.len());
    let mut canonical = Vec::with_capacity(dirs.len());
    for d in dirs {
        let c = d
            .canonicalize()
            .map_err(|e| Error::Request(format!("{}: not a shard folder ({e})", d.display())))?;
        if canonical.contains(&c) {
            return Err(Error::Request(format!(
                "{}: given twice; give every shard folder once",
                d.display()
            )));
        }
        canonical.push(c);
        if d.canonicalize()
            .ok()
            .is_some_and(|c| out.canonicalize().ok() == Some(c))
        {
            return Err(Error::Request(format!(
                "{}: is both a shard and the output; choose another --out",
                d.display()
            )));
        }
        let path = d.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::Request(format!(
                "{}: not a sweep folder ({}: {e})",
                d.display(),
                path.display()
            ))
        })?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| Error::Request(format!("{}: corrupt ({e})", path.display())))?;
        locks.push(FolderLock::take(d)?);
        records.push(v);
    }
    let field = |v: &serde_json::Value, d: &Path, k: &str| -> Result<String> {
        v.get(k)
            .and_then(|x| x.as_str().map(str::to_string))
            .ok_or_else(|| {
                Error::Request(format!(
                    "{}: sweep.json has no `{k}` (written by an older samara?)",
                    d.display()
                ))
            })
    };
    let sweep_fp = field(&records[0], first, "sweep_fingerprint")?;
    let total = records[0]["points"].as_u64().unwrap_or(0) as usize;
    let shard_of = |v: &serde_json::Value| -> Shard {
        serde_json::from_value(v["shard"].clone()).unwrap_or(Shard { index: 0, count: 1 })
    };
    let count = shard_of(&records[0]).count;
    let mut seen: Vec<Option<&PathBuf>> = vec![None; count];
    for (d, v) in dirs.iter().zip(&records) {
        if field(v, d, "sweep_fingerprint")? != sweep_fp {
            return Err(Error::Request(format!(
                "{} is a shard of another sweep than {} (configuration, axes or columns \
                 differ); merge only the shards of one sweep",
                d.display(),
                first.display()
            )));
        }
        let sh = shard_of(v);
        if sh.count != count {
            return Err(Error::Request(format!(
                "{} is shard {}/{} but {} is one of {count}; merge the shards of one --shard K/N run",
                d.display(),
                sh.index,
                sh.count,
                first.display()
            )));
        }
        if let Some(other) = seen[sh.index].replace(d) {
            return Err(Error::Request(format!(
                "{} and {} are both shard {}/{count}",
                other.display(),
                d.display(),
                sh.index
            )));
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| seen[k].is_none())
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(Error::Request(format!(
            "{} {} {} missing: give every shard folder of the sweep",
            if missing.len() == 1 {
                "shard"
            } else {
                "shards"
            },
            missing.join(", "),
            if missing.len() == 1 { "is" } else { "are" },
        )));
    }
    let header: Vec<String> = serde_json::from_value(records[0]["columns"].clone())
        .map_err(|e| Error::Request(format!("{}: sweep.json columns: {e}", first.display())))?;
    // The axes as recorded, to check every row's axis values as a resume
    // does (a shard whose rows were edited is not merged).
    let axes: Vec<Axis> = records[0]["axes"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| Axis {
                    key: x["key"].as_str().unwrap_or_default().to_string(),
                    values: Values::from_json(&x["values"]),
                })
                .collect()
        })
        .unwrap_or_default();
    let naxes = axes.len();
    // Where every point's row lies in its shard's results.csv.
    let mut rows = RowIndex::new(total);
    let mut file_of: Vec<PathBuf> = vec![PathBuf::new(); count];
    for (d, v) in dirs.iter().zip(&records) {
        let sh = shard_of(v);
        let path = d.join("results.csv");
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(BoundedLines::open(&path)?);
        let got: Vec<String> = rdr
            .headers()
            .map_err(|e| Error::Request(format!("{}: {e}", path.display())))?
            .iter()
            .map(str::to_string)
            .collect();
        if got != header {
            return Err(Error::Request(format!(
                "{}: results.csv columns differ from its sweep.json; rerun the shard with --fresh",
                d.display()
            )));
        }
        let mut n = 0;
        // A truncated last line of a killed shard: it is not finished.
        each_row(&mut rdr, &path, header.len(), false, |rec, start, len| {
            match rec[0].parse::<usize>() {
                Ok(i) if i < total && sh.owns(i) => {
                    if !axes.is_empty() {
                        let want: Vec<String> = point_of(&axes, i).iter().map(cell).collect();
                        let have: Vec<&str> = rec.iter().skip(1).take(naxes).collect();
                        if have != want {
                            return Err(Error::Request(format!(
                                "{}: results.csv row of point {i} has axis values {have:?}, but \
                                 point {i} is {want:?}: the file was edited or mixed with another \
                                 sweep; rerun the shard with --fresh",
                                d.display(),
                            )));
                        }
                    }
                    // A number samara writes is finite (or the cell is empty).
                    if let Some((c, x)) = rec.iter().enumerate().skip(1 + naxes).find(|(_, x)| {
                        matches!(
                            x.to_ascii_lowercase().as_str(),
                            "nan" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity"
                        )
                    }) {
                        return Err(Error::Request(format!(
                            "{}: results.csv row of point {i}: {} = {x} is not a value samara \
                             writes: the file was edited; rerun the shard with --fresh",
                            d.display(),
                            header.get(c).map_or("?", String::as_str)
                        )));
                    }
                    if !rows.has(i) {
                        n += 1;
                    }
                    rows.set(i, start, len);
                    Ok(())
                }
                _ => Err(Error::Request(format!(
                    "{}: results.csv has a row `{}` that is not a point of shard {}/{count}",
                    d.display(),
                    &rec[0],
                    sh.index
                ))),
            }
        })?;
        let owned = sh.len(total);
        if n < owned {
            return Err(Error::Request(format!(
                "{}: shard {}/{count} has {n} of its {owned} points; run its command again to \
                 finish it (it resumes), then merge",
                d.display(),
                sh.index
            )));
        }
        file_of[sh.index] = path;
    }
    FolderKind::Sweep.check_target(out)?;
    locks.push(FolderLock::take(out)?);
    // Again under the lock: what came in since the first look is not merged over.
    FolderKind::Sweep.check_target(out)?;
    FolderKind::Sweep.mark(out)?;
    // Never overwrite the results of another sweep.
    if let Ok(text) = std::fs::read_to_string(out.join("sweep.json")) {
        let old = serde_json::from_str::<serde_json::Value>(&text).ok();
        let old_fp = old.as_ref().and_then(|v| v["sweep_fingerprint"].as_str());
        if old_fp != Some(sweep_fp.as_str()) {
            return Err(Error::Request(format!(
                "{} holds the results of another sweep; choose another --out",
                out.display()
            )));
        }
    }
    let merged = rows.merge_shards(&file_of, &out.join("results.csv"), &header)?;
    let mut record = records[0].clone();
    if let Some(m) = record.as_object_mut() {
        m.remove("shard");
        m.insert("fingerprint".into(), serde_json::json!(sweep_fp));
        m.insert(
            "merged_from".into(),
            serde_json::json!(dirs
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()),
        );
    }
    let path = out.join("sweep.json");
    crate::folder::write_file(
        &path,
        serde_json::to_string_pretty(&record).expect("record serialises") + "\n",
    )?;
    Ok(MergeOutcome {
        rows: merged,
        results: out.join("results.csv"),
        dir: out.to_path_buf(),
        shards: dirs.len(),
        record,
    })
}

//! Result folders on disk: what kind a folder is, writing a run folder so
//! that it is always either the old complete run or the new complete run,
//! and an exclusive lock on a sweep folder.
//!
//! Foundation: used by the layers that write folders; uses only
//! [`crate::error`].

use crate::error::{Error, Result};
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// What a result folder holds. Every folder samara writes carries a
/// hidden marker, `.samara-folder`, naming its kind; a command writes only
/// into a new or empty folder or one of its own kind, so a user's files
/// are never replaced. Run and sweep folders of earlier versions (no
/// marker) are still known by their record files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FolderKind {
    /// Not there, or empty.
    Empty,
    /// A run (`samara run`).
    Run,
    /// A sweep, study or dispersal ensemble (resumable: `results.csv`).
    Sweep,
    /// A continuation branch (`samara continue`).
    Branch,
    /// A two-parameter frontier (`samara frontier`).
    Frontier,
    /// An optimisation (`samara optimize`).
    Optimize,
    /// A calibration (`samara fit`).
    Fit,
    /// A validation against measured seeds (`samara validate`).
    Validate,
    /// A seed built from measurements (`samara seed`).
    Seed,
    /// Predictions of a data set's rows (`samara predict`).
    Predict,
    /// Anything else: files samara did not write, or a folder of an
    /// earlier version whose kind it cannot tell.
    Other,
}

/// The marker file that names a folder's kind.
pub const MARKER: &str = ".samara-folder";

const NAMED: [(FolderKind, &str); 9] = [
    (FolderKind::Run, "run"),
    (FolderKind::Sweep, "sweep"),
    (FolderKind::Branch, "continuation"),
    (FolderKind::Frontier, "frontier"),
    (FolderKind::Optimize, "optimization"),
    (FolderKind::Fit, "fit"),
    (FolderKind::Validate, "validation"),
    (FolderKind::Seed, "seed"),
    (FolderKind::Predict, "prediction"),
];

impl FolderKind {
    /// Looks at `dir`.
    pub fn of(dir: &Path) -> FolderKind {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return FolderKind::Empty;
        };
        // A sweep's lock alone is what a writer killed at its start leaves.
        if entries.flatten().all(|e| e.file_name() == ".lock") {
            return FolderKind::Empty;
        }
        let marker = dir.join(MARKER);
        if marker.is_file() {
            let word = std::fs::read(&marker).unwrap_or_default();
            let word = String::from_utf8_lossy(&word[..word.len().min(64)])
                .trim()
                .to_string();
            return NAMED
                .iter()
                .find(|(_, w)| *w == word)
                .map_or(FolderKind::Other, |(k, _)| *k);
        }
        let has = |f: &str| dir.join(f).exists();
        if has("sweep.json") || has("results.csv") {
            FolderKind::Sweep
        } else if has("summary.json")
            || (has("config.toml") && (has("span.csv") || has("timeseries.csv")))
        {
            FolderKind::Run
        } else {
            FolderKind::Other
        }
    }

    /// The word in the marker file (`run`), for a kind samara writes.
    pub fn word(self) -> Option<&'static str> {
        NAMED.iter().find(|(k, _)| *k == self).map(|(_, w)| *w)
    }

    /// What the folder is, in words (`a run folder`).
    pub fn describe(self) -> &'static str {
        match self {
            FolderKind::Empty => "empty",
            FolderKind::Run => "a run folder",
            FolderKind::Sweep => "a sweep folder",
            FolderKind::Branch => "a continuation folder",
            FolderKind::Frontier => "a frontier folder",
            FolderKind::Optimize => "an optimization folder",
            FolderKind::Fit => "a fit folder",
            FolderKind::Validate => "a validation folder",
            FolderKind::Seed => "a seed folder",
            FolderKind::Predict => "a prediction folder",
            FolderKind::Other => "a folder of files samara did not write",
        }
    }

    /// Refuses `dir` unless it is new, empty or of this kind: the one rule
    /// every command applies before it computes anything.
    pub fn check_target(self, dir: &Path) -> Result<()> {
        if dir.exists() && !dir.is_dir() {
            return Err(Error::Request(format!(
                "{}: is a file, not a folder (choose another --out)",
                dir.display()
            )));
        }
        let found = FolderKind::of(dir);
        if found == FolderKind::Empty || found == self {
            return Ok(());
        }
        let what = match self {
            FolderKind::Optimize => "an optimization",
            FolderKind::Validate => "a validation",
            FolderKind::Branch => "a continuation",
            _ => self.describe().trim_end_matches(" folder"),
        };
        Err(Error::Request(format!(
            "{}: is {}; samara writes {what} only into a new or empty folder or {}, and \
             replaces nothing else (choose another --out)",
            dir.display(),
            found.describe(),
            self.describe()
        )))
    }

    /// Marks `dir` (a folder being written) as of this kind.
    pub fn mark(self, dir: &Path) -> Result<()> {
        let word = self.word().expect("only kinds samara writes are marked");
        write_file(&dir.join(MARKER), format!("{word}\n"))
    }
}

/// Writes `bytes` to `path` so that `path` is always either the old file
/// or the new one whole: through a hidden temporary file beside it, renamed
/// into place, and removed if anything fails.
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes.as_ref())
        .map_err(|e| Error::io(path, e))?;
    f.commit()
}

/// A file written beside its final name and renamed into place by
/// [`AtomicFile::commit`]; dropped uncommitted, it leaves no trace.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<File>>,
}

impl AtomicFile {
    /// Opens the temporary file for `path`.
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| Error::Request(format!("{}: not a file name", path.display())))?;
        let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let file = File::create(&tmp).map_err(|e| Error::io(path, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            file: Some(std::io::BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// Flushes and renames the file into place.
    pub fn commit(mut self) -> Result<()> {
        use std::io::Write;
        let mut w = self.file.take().expect("not yet committed");
        let done = w
            .flush()
            .and_then(|_| {
                drop(w);
                std::fs::rename(&self.tmp, &self.path)
            })
            .map_err(|e| Error::io(&self.path, e));
        if done.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        done
    }
}

impl std::io::Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.as_mut().expect("not yet committed").write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// `text` (an error message) with every hidden staging folder named as
/// the folder it stands for: `out/.fit-a.staging-4121/fit.json` becomes
/// `out/fit-a/fit.json`, so that a failure while writing names the folder
/// the user asked for rather than a name they never typed (and which is
/// gone by the time they read it). The old run's name during a swap
/// (`….staging-4121.old`) is named the same way.
pub fn public_paths(text: &str) -> String {
    const TAG: &str = ".staging-";
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(TAG) {
        let (before, after) = rest.split_at(at);
        let digits = after[TAG.len()..]
            .find(|c: char| !c.is_ascii_digit())
            .unwrap_or(after.len() - TAG.len());
        // The component's start: after the last separator before the tag.
        let start = before
            .rfind(|c: char| c == '/' || c == '\\' || c.is_whitespace() || c == '`')
            .map_or(0, |i| i + 1);
        let component = &before[start..];
        if digits == 0 || !component.starts_with('.') || component.len() < 2 {
            out.push_str(before);
            out.push_str(TAG);
            rest = &after[TAG.len()..];
            continue;
        }
        out.push_str(&before[..start]);
        out.push_str(&component[1..]);
        let mut tail = &after[TAG.len() + digits..];
        if let Some(t) = tail.strip_prefix(".old") {
            tail = t;
        }
        rest = tail;
    }
    out.push_str(rest);
    out
}

/// A run folder being written: everything goes into a hidden staging
/// folder beside the target, which [`Staged::commit`] swaps into place in
/// one rename. A run that is killed or fails leaves the target as it was.
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    kind: FolderKind,
    committed: bool,
    /// The target's lock, held from the check to the swap.
    lock: Option<FolderLock>,
    /// Whether the target was made here (and is removed again when the
    /// write fails, so that a failed command leaves nothing behind).
    created: bool,
}

impl Staged {
    /// Prepares to write the run folder `target`.
    pub fn run_folder(target: &Path) -> Result<Staged> {
        Staged::folder(target, FolderKind::Run)
    }

    /// Prepares to write the folder `target` of `kind`. Refuses a target
    /// of another kind or with files samara did not write, rather than
    /// replace them; clears staging folders that killed runs left behind.
    /// The target's lock is taken first and held until the swap, so that
    /// two commands writing one folder never both succeed: the second is
    /// told the folder is in use.
    pub fn folder(target: &Path, kind: FolderKind) -> Result<Staged> {
        if target.exists() && !target.is_dir() {
            kind.check_target(target)?;
        }
        let created = !target.exists();
        let lock = FolderLock::take(target)?;
        if let Err(e) = kind.check_target(target) {
            lock.remove_with(target, created);
            return Err(e);
        }
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| Error::Request(format!("{}: not a folder name", target.display())))?
            .to_string();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        let prefix = format!(".{name}.staging-");
        if let Ok(rd) = std::fs::read_dir(&parent) {
            for e in rd.flatten() {
                let n = e.file_name();
                let n = n.to_string_lossy();
                if let Some(pid) = n.strip_prefix(&prefix) {
                    if pid.parse::<u32>().is_ok_and(|p| !process_alive(p)) {
                        let _ = std::fs::remove_dir_all(e.path());
                    }
                }
            }
        }
        let staging = parent.join(format!("{prefix}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| Error::io(&staging, e))?;
        let staged = Staged {
            target: target.to_path_buf(),
            staging,
            kind,
            committed: false,
            lock: Some(lock),
            created,
        };
        kind.mark(&staged.staging)?;
        Ok(staged)
    }

    /// Where the files are written until the commit.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// The folder the run will be in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Puts the staged folder in place of the target (atomically where the
    /// system can exchange two names, else by two renames that never leave
    /// a mix) and removes the old run.
    pub fn commit(mut self) -> Result<PathBuf> {
        let io = |p: &Path, e| Error::io(p, e);
        // Checked again under the lock: whatever came into the folder since
        // the start (a user's files) is not swapped away.
        self.kind.check_target(&self.target)?;
        if self.target.exists() {
            if !exchange(&self.staging, &self.target) {
                let old = self.staging.with_extension("old");
                let _ = std::fs::remove_dir_all(&old);
                std::fs::rename(&self.target, &old).map_err(|e| io(&self.target, e))?;
                std::fs::rename(&self.staging, &self.target).map_err(|e| io(&self.target, e))?;
                let _ = std::fs::remove_dir_all(&old);
                self.committed = true;
                return Ok(self.target.clone());
            }
            // The staging name now holds the old run.
            let _ = std::fs::remove_dir_all(&self.staging);
        } else {
            std::fs::rename(&self.staging, &self.target).map_err(|e| io(&self.target, e))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
            if let Some(lock) = self.lock.take() {
                lock.remove_with(&self.target, self.created);
            }
        }
    }
}

#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let (Ok(ca), Ok(cb)) = (
        CString::new(a.as_os_str().as_bytes()),
        CString::new(b.as_os_str().as_bytes()),
    ) else {
        return false;
    };
    // SAFETY: two valid NUL-terminated paths; renameat2 only reads them.
    unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        ) == 0
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> bool {
    false
}

#[cfg(unix)]
fn process_alive(pid: u32) -> bool {
    // SAFETY: signal 0 only checks that the process exists.
    pid == std::process::id() || unsafe { libc::kill(pid as libc::pid_t, 0) == 0 }
}

#[cfg(not(unix))]
fn process_alive(pid: u32) -> bool {
    pid == std::process::id()
}

/// An exclusive advisory lock on a folder, held until dropped; the system
/// releases it when the process ends, however it ends. On Unix the lock is
/// on the folder itself (`flock` of the directory), so a command killed
/// while holding it leaves no file behind; elsewhere on a `.lock` file in it.
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

impl FolderLock {
    /// Takes the lock on `dir` (creating the folder), or says that another
    /// samara command holds it.
    pub fn take(dir: &Path) -> Result<FolderLock> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        // A folder swapped away by its holder between our open and our lock
        // (a run's commit) is not the one the name now holds: lock that.
        for _ in 0..16 {
            let (file, path) = open_lockable(dir)?;
            match file.try_lock() {
                Ok(()) if same_file(&file, &path) => return Ok(FolderLock { _file: file }),
                Ok(()) => continue,
                Err(std::fs::TryLockError::WouldBlock) => {
                    return Err(Error::Request(format!(
                        "{}: in use by another samara command (another samara is writing this \
                         folder); wait for it to finish or choose another --out",
                        dir.display()
                    )))
                }
                Err(std::fs::TryLockError::Error(e)) => return Err(Error::io(&path, e)),
            }
        }
        Err(Error::Request(format!(
            "{}: it keeps being replaced; another samara command is using the folder",
            dir.display()
        )))
    }

    /// Releases the lock, and removes `dir` too when `made_dir` and it holds
    /// nothing: what a command that did not write leaves is what was there.
    fn remove_with(self, dir: &Path, made_dir: bool) {
        if made_dir {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// What the lock is taken on: the folder itself.
#[cfg(unix)]
fn open_lockable(dir: &Path) -> Result<(File, PathBuf)> {
    let file = File::open(dir).map_err(|e| Error::io(dir, e))?;
    Ok((file, dir.to_path_buf()))
}

/// What the lock is taken on: a `.lock` file in the folder.
#[cfg(not(unix))]
fn open_lockable(dir: &Path) -> Result<(File, PathBuf)> {
    let path = dir.join(".lock");
    let file = File::options()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .map_err(|e| Error::io(&path, e))?;
    Ok((file, path))
}

/// Whether the open `file` is what `path` names now.
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    #[test]
    fn staging_names_are_reported_as_the_folder_they_stand_for() {
        let pid = std::process::id();
        let cases = [
            (
                format!("out/.fit-a.staging-{pid}/fit.json: File too large"),
                "out/fit-a/fit.json: File too large".to_string(),
            ),
            (
                "cannot write `.r.staging-7.old` or /t/.x.y.staging-12".to_string(),
                "cannot write `r` or /t/x.y".to_string(),
            ),
            // Not a staging folder: left alone.
            (
                "a.staging-12 and .b.staging-x".to_string(),
                "a.staging-12 and .b.staging-x".to_string(),
            ),
        ];
        for (text, want) in cases {
            assert_eq!(public_paths(&text), want, "{text}");
        }
        // The name `Staged` really uses is the one recognised.
        let root = std::env::temp_dir().join(format!("samara-public-{pid}"));
        let target = root.join("fit-a");
        let staged = Staged::folder(&target, FolderKind::Fit).unwrap();
        let shown = public_paths(&staged.dir().join("fit.json").display().to_string());
        assert_eq!(shown, target.join("fit.json").display().to_string());
        drop(staged);
        let _ = std::fs::remove_dir_all(&root);
    }

    use super::*;

    #[test]
    fn a_second_lock_on_a_folder_is_refused_until_the_first_is_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path().to_path_buf();
        let a = FolderLock::take(&d).unwrap();
        let e = FolderLock::take(&d).unwrap_err().to_string();
        assert!(e.contains("another samara"), "{e}");
        drop(a);
        FolderLock::take(&d).unwrap();
    }

    #[test]
    fn a_commit_replaces_the_old_run_whole_and_a_drop_leaves_it() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path().to_path_buf();
        let target = root.join("run");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("summary.json"), "old").unwrap();
        std::fs::write(target.join("report.html"), "old").unwrap();
        {
            let s = Staged::run_folder(&target).unwrap();
            std::fs::write(s.dir().join("summary.json"), "half").unwrap();
            // dropped without commit: a failed run
        }
        assert_eq!(
            std::fs::read_to_string(target.join("summary.json")).unwrap(),
            "old"
        );
        let s = Staged::run_folder(&target).unwrap();
        std::fs::write(s.dir().join("summary.json"), "new").unwrap();
        s.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("summary.json")).unwrap(),
            "new"
        );
        assert!(
            !target.join("report.html").exists(),
            "nothing of the old run stays"
        );
        let left: Vec<_> = std::fs::read_dir(&root).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "no staging folder left: {left:?}");
    }
}

//! Result folders on disk: what kind a folder is, writing a run folder so
//! that it is always either the old complete run or the new complete run,
//! and an exclusive lock on a sweep folder.
//!
//! Foundation: used by the layers that write folders; uses only
//! [`crate::error`].

use crate::error::{Error, Result};
use std::fs::File;
use std::path::{Path, PathBuf};

/// What a result folder holds, judged by its marker files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FolderKind {
    /// Not there, or empty.
    Empty,
    /// A run (`summary.json` or `config.toml` with `span.csv`/`timeseries.csv`).
    Run,
    /// A sweep or study (`sweep.json` or `results.csv`).
    Sweep,
    /// A continuation, frontier or anything else samara did not write.
    Other,
}

impl FolderKind {
    /// Looks at `dir`.
    pub fn of(dir: &Path) -> FolderKind {
        let Ok(mut entries) = std::fs::read_dir(dir) else {
            return FolderKind::Empty;
        };
        if entries.next().is_none() {
            return FolderKind::Empty;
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

    /// What the folder is, in words (`a run folder`).
    pub fn describe(self) -> &'static str {
        match self {
            FolderKind::Empty => "empty",
            FolderKind::Run => "a run folder",
            FolderKind::Sweep => "a sweep folder",
            FolderKind::Other => "a folder samara did not write as a run",
        }
    }
}

/// A run folder being written: everything goes into a hidden staging
/// folder beside the target, which [`Staged::commit`] swaps into place in
/// one rename. A run that is killed or fails leaves the target as it was.
#[derive(Debug)]
pub struct Staged {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl Staged {
    /// Prepares to write the run folder `target`. Refuses a target that
    /// holds a sweep or files samara did not write, rather than replace
    /// them; clears staging folders that killed runs left behind.
    pub fn run_folder(target: &Path) -> Result<Staged> {
        match FolderKind::of(target) {
            FolderKind::Empty | FolderKind::Run => {}
            kind => {
                return Err(Error::Request(format!(
                    "{}: is {}; a run writes only into a new, an empty or a run folder \
                     (choose another --out)",
                    target.display(),
                    kind.describe()
                )))
            }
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
        Ok(Staged {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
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

/// An exclusive advisory lock on a folder (its `.lock` file), held until
/// dropped; the system releases it when the process ends, however it ends.
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

impl FolderLock {
    /// Takes the lock on `dir` (creating the folder), or says who holds it.
    pub fn take(dir: &Path) -> Result<FolderLock> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let path = dir.join(".lock");
        let file = File::options()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => Ok(FolderLock { _file: file }),
            Err(std::fs::TryLockError::WouldBlock) => Err(Error::Request(format!(
                "{}: another samara is writing this folder; wait for it to finish or choose \
                 another --out",
                dir.display()
            ))),
            Err(std::fs::TryLockError::Error(e)) => Err(Error::io(&path, e)),
        }
    }
}

#[cfg(test)]
mod tests {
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

//! Staged output folders: nothing half-written.
//!
//! A command writes every output into a hidden staging folder next to the
//! target (`.<name>.partial-<pid>`); only [`OutDir::commit`] moves the files
//! into the target folder, each by an atomic `rename`. If the command fails
//! (the `OutDir` is dropped without commit) the staging folder is removed and
//! the target folder is left exactly as it was.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Staging folders of this process not yet committed or dropped, removed
/// by [`remove_all_staging`] when the process is interrupted.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Remove every live staging folder of this process (the Ctrl-C handler
/// of the CLI calls it before exiting).
pub fn remove_all_staging() {
    if let Ok(mut live) = LIVE.lock() {
        for p in live.drain(..) {
            let _ = std::fs::remove_dir_all(p);
        }
    }
}

/// Remove staging folders `.<name>.partial-<pid>` next to a target whose
/// process no longer runs (left by a kill): on Linux a process `pid` runs
/// while `/proc/<pid>` exists; elsewhere nothing is removed.
fn remove_stale(parent: &Path, name: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let prefix = format!(".{name}.partial-");
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    for e in rd.flatten() {
        let file = e.file_name();
        let Some(f) = file.to_str() else { continue };
        let Some(pid) = f.strip_prefix(&prefix) else {
            continue;
        };
        if pid.parse::<u32>().is_ok() && !Path::new("/proc").join(pid).exists() {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Check an output folder before any work: an existing file, or a file
/// where one of its parent folders should be, is refused now, not after a
/// long run.
pub fn check_target(target: &Path) -> Result<()> {
    if target.exists() && !target.is_dir() {
        return Err(Error::Argument {
            name: "--out".into(),
            value: target.display().to_string(),
            reason: "is an existing file; give a folder (new or existing) for the outputs".into(),
        });
    }
    if let Some(file) = target.ancestors().skip(1).find(|a| a.is_file()) {
        return Err(Error::Argument {
            name: "--out".into(),
            value: target.display().to_string(),
            reason: format!(
                "cannot create the output folder: {} is a file",
                file.display()
            ),
        });
    }
    Ok(())
}

/// A staged output folder.
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutDir {
    /// Prepare staging for `target` (which need not exist yet).
    pub fn new(target: &Path) -> Result<Self> {
        let target = target.to_path_buf();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        check_target(&target)?;
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        remove_stale(&parent, &name);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| Error::io(&staging, e))?;
        }
        std::fs::create_dir_all(&staging).map_err(|e| Error::io(&staging, e))?;
        if let Ok(mut live) = LIVE.lock() {
            live.push(staging.clone());
        }
        Ok(OutDir {
            target,
            staging,
            committed: false,
        })
    }

    /// Path of a file inside the staging folder (creates sub-folders).
    pub fn path(&self, rel: &str) -> Result<PathBuf> {
        let p = self.staging.join(rel);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        Ok(p)
    }

    /// The final folder (for messages).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Write bytes to a staged file.
    pub fn write(&self, rel: &str, bytes: impl AsRef<[u8]>) -> Result<PathBuf> {
        let p = self.path(rel)?;
        std::fs::write(&p, bytes).map_err(|e| Error::io(&p, e))?;
        Ok(p)
    }

    /// Write a value as pretty JSON.
    pub fn write_json<T: serde::Serialize>(&self, rel: &str, value: &T) -> Result<PathBuf> {
        let s = serde_json::to_string_pretty(value).map_err(|e| Error::Encode {
            what: rel.into(),
            reason: e.to_string(),
        })?;
        self.write(rel, s + "\n")
    }

    /// Move every staged file into the target folder.
    pub fn commit(mut self) -> Result<PathBuf> {
        std::fs::create_dir_all(&self.target).map_err(|e| Error::io(&self.target, e))?;
        move_tree(&self.staging, &self.target)?;
        let _ = std::fs::remove_dir_all(&self.staging);
        self.committed = true;
        Ok(self.target.clone())
    }
}

fn move_tree(from: &Path, to: &Path) -> Result<()> {
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let src = entry.path();
        let dst = to.join(entry.file_name());
        if src.is_dir() {
            std::fs::create_dir_all(&dst).map_err(|e| Error::io(&dst, e))?;
            move_tree(&src, &dst)?;
        } else {
            std::fs::rename(&src, &dst).map_err(|e| Error::io(&dst, e))?;
        }
    }
    Ok(())
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if let Ok(mut live) = LIVE.lock() {
            live.retain(|p| p != &self.staging);
        }
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_output_leaves_nothing() {
        let base = std::env::temp_dir().join(format!("tw-outdir-{}", std::process::id()));
        let target = base.join("run");
        {
            let o = OutDir::new(&target).unwrap();
            o.write("a.txt", "x").unwrap();
        }
        assert!(!target.exists());
        let o = OutDir::new(&target).unwrap();
        o.write("sub/b.txt", "y").unwrap();
        o.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("sub/b.txt")).unwrap(),
            "y"
        );
        assert_eq!(std::fs::read_dir(&base).unwrap().count(), 1);
        std::fs::remove_dir_all(&base).unwrap();
    }
}

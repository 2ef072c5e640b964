//! Staged output folders: nothing half-written, nothing left over.
//!
//! A command writes every output into a hidden staging folder next to the
//! target (`.<name>.partial-<pid>`); only [`OutDir::commit`] puts it in
//! place, replacing the target folder whole: the old folder is renamed away
//! (`.<name>.old-<pid>`), the staging folder renamed to the target, and the
//! old folder removed. So no file of an earlier run (an old `frame_0040.vtu`
//! beside a new `frames.pvd` of 30 frames) stays beside the new outputs. If
//! the command fails (the `OutDir` is dropped without commit) the staging
//! folder is removed and the target folder is left exactly as it was.
//!
//! Every committed folder holds the marker file [`MARKER`]. An existing
//! target is replaced only when it is empty or holds the marker (an earlier
//! output of this program); any other folder (the photos' own folder, a home
//! folder) is refused before anything is written, since replacing it would
//! delete files this program did not write.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Name of the marker file of a committed output folder.
pub const MARKER: &str = ".treadwear-output";

/// Text of the marker file.
const MARKER_TEXT: &str =
    "This folder was written by treadwear. The next command with --out here replaces it whole.\n";

/// A staging folder (`.<name>.partial-<pid>`) or an old folder being
/// removed (`.<name>.old-<pid>`) -> the final path: each such component
/// is replaced by `<name>`, so messages and recorded paths name where the
/// file is after the commit, not where it was written.
pub fn final_path(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        let s = c.as_os_str().to_string_lossy();
        let name = s.strip_prefix('.').and_then(|rest| {
            ["partial-", "old-"].iter().find_map(|tag| {
                let (name, pid) = rest.rsplit_once(&format!(".{tag}"))?;
                (!name.is_empty() && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
                    .then(|| name.to_string())
            })
        });
        match name {
            Some(n) => out.push(n),
            None => out.push(c.as_os_str()),
        }
    }
    out
}

/// Write `bytes` to `path`; a failure says that writing failed (a full
/// disk is "cannot write FILE: No space left on device", not a read error).
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| write_error(path, e))
}

/// An [`Error::Io`] for a failed write of `path`, saying so.
pub fn write_error(path: &Path, e: std::io::Error) -> Error {
    let shown = final_path(path);
    Error::io(
        &shown,
        std::io::Error::new(e.kind(), format!("cannot write {}: {e}", shown.display())),
    )
}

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
    let prefixes = [format!(".{name}.partial-"), format!(".{name}.old-")];
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    for e in rd.flatten() {
        let file = e.file_name();
        let Some(f) = file.to_str() else { continue };
        let Some(pid) = prefixes.iter().find_map(|p| f.strip_prefix(p.as_str())) else {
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

/// Refuse an existing target folder that [`OutDir::commit`] must not
/// replace: one that is neither empty nor an earlier output (no [`MARKER`]).
fn check_replaceable(target: &Path) -> Result<()> {
    if !target.is_dir() || target.join(MARKER).is_file() {
        return Ok(());
    }
    let mut entries = std::fs::read_dir(target).map_err(|e| Error::io(target, e))?;
    if entries.next().is_none() {
        return Ok(());
    }
    Err(Error::Argument {
        name: "--out".into(),
        value: target.display().to_string(),
        reason: format!(
            "is a folder with files that treadwear did not write (no {MARKER} in it); \
             an output folder is replaced whole, so give a new folder or an earlier output folder"
        ),
    })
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
        check_replaceable(&target)?;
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
        std::fs::create_dir_all(&staging).map_err(|e| write_error(&staging, e))?;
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
            std::fs::create_dir_all(parent).map_err(|e| write_error(parent, e))?;
        }
        Ok(p)
    }

    /// The final folder (for messages).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a staged file `rel` will be after the commit (the path to
    /// record in an output: the staging folder is gone after the run).
    pub fn final_path(&self, rel: &str) -> PathBuf {
        final_path(&self.target.join(rel))
    }

    /// Write bytes to a staged file.
    pub fn write(&self, rel: &str, bytes: impl AsRef<[u8]>) -> Result<PathBuf> {
        let p = self.path(rel)?;
        write_file(&p, bytes)?;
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

    /// Put the staged folder in place of the target folder, replacing it
    /// whole (module doc); returns the target.
    pub fn commit(mut self) -> Result<PathBuf> {
        write_file(&self.staging.join(MARKER), MARKER_TEXT)?;
        check_replaceable(&self.target)?;
        if self.target.exists() {
            let name = self
                .target
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "out".into());
            let old = self
                .staging
                .with_file_name(format!(".{name}.old-{}", std::process::id()));
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
            }
            std::fs::rename(&self.target, &old).map_err(|e| {
                Error::io(
                    &self.target,
                    std::io::Error::new(
                        e.kind(),
                        format!("cannot move the earlier output folder aside: {e}"),
                    ),
                )
            })?;
            if let Err(e) = std::fs::rename(&self.staging, &self.target) {
                let _ = std::fs::rename(&old, &self.target);
                return Err(write_error(&self.target, e));
            }
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&self.staging, &self.target)
                .map_err(|e| write_error(&self.target, e))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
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

    #[test]
    fn commit_replaces_an_earlier_output_whole() {
        let base = std::env::temp_dir().join(format!("tw-outdir-replace-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let target = base.join("sim");
        let o = OutDir::new(&target).unwrap();
        o.write("frames/frame_0040.vtu", "old").unwrap();
        o.write("frames.pvd", "old").unwrap();
        o.commit().unwrap();
        let o = OutDir::new(&target).unwrap();
        o.write("frames/frame_0000.vtu", "new").unwrap();
        o.write("frames.pvd", "new").unwrap();
        o.commit().unwrap();
        assert!(!target.join("frames/frame_0040.vtu").exists());
        assert_eq!(
            std::fs::read_to_string(target.join("frames.pvd")).unwrap(),
            "new"
        );
        assert!(target.join("frames/frame_0000.vtu").exists());
        assert!(target.join(MARKER).is_file());
        // Nothing but the target is left beside it (no old or staging folder).
        let names: Vec<String> = std::fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["sim".to_string()]);
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn a_folder_not_written_by_the_program_is_refused() {
        let base = std::env::temp_dir().join(format!("tw-outdir-foreign-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        std::fs::create_dir_all(&base).unwrap();
        std::fs::write(base.join("before.png"), "photo").unwrap();
        let e = OutDir::new(&base).unwrap_err().to_string();
        assert!(e.contains("did not write") && e.contains(MARKER), "{e}");
        assert!(base.join("before.png").exists());
        // An empty folder is used.
        let empty = base.join("empty");
        std::fs::create_dir_all(&empty).unwrap();
        let o = OutDir::new(&empty).unwrap();
        o.write("a.txt", "x").unwrap();
        o.commit().unwrap();
        assert!(empty.join("a.txt").exists());
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn final_path_drops_the_staging_components() {
        assert_eq!(
            final_path(Path::new("out/.demo.partial-25114/mesh/mesh.inp")),
            PathBuf::from("out/demo/mesh/mesh.inp")
        );
        assert_eq!(
            final_path(Path::new(
                "/tmp/.p1.2-v100.partial-7/wear/.wear.old-7/x.csv"
            )),
            PathBuf::from("/tmp/p1.2-v100/wear/wear/x.csv")
        );
        // Names that only look alike are kept.
        assert_eq!(
            final_path(Path::new("out/.partial-3/a.partial-x")),
            PathBuf::from("out/.partial-3/a.partial-x")
        );
    }

    #[test]
    fn a_failed_write_says_writing() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        let e = write_file(Path::new("/dev/full"), [0u8; 64]).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("cannot write /dev/full"), "{msg}");
        assert!(!msg.contains("read"), "{msg}");
    }
}

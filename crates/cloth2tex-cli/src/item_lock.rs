//! A lock per batch item, so that runs sharing an output folder (two runs
//! started by mistake, or shards on one machine) share the work instead of
//! doing it twice.

use std::io::Write;
use std::path::{Path, PathBuf};

use cloth2tex::staging::process_gone;

/// A held lock: the file `.ID.lock` in the output folder, holding the host
/// name and the process id; removed when dropped.
pub struct ItemLock {
    path: Option<PathBuf>,
}

/// This machine's name, as lock files record it (empty where unknown).
fn host() -> String {
    std::fs::read_to_string("/etc/hostname").map(|h| h.trim().to_string()).unwrap_or_default()
}

/// Whether the lock file at `path` was left by a process of this host that
/// is gone (see [`process_gone`]), or
/// names this very process (a dead run whose pid came back to us: this
/// process takes each item's lock once).
fn stale(path: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else { return false };
    let mut words = text.split_whitespace();
    let (Some(h), Some(pid)) = (words.next(), words.next().and_then(|p| p.parse::<u32>().ok())) else { return false };
    h == host() && (pid == std::process::id() || process_gone(pid))
}

impl ItemLock {
    /// Takes the lock of item `id` in the output folder `out`. A lock left
    /// by a process of this host that is gone is taken over; where no lock
    /// file can be made (a read-only folder), the item goes on unlocked and
    /// fails where it writes. The error is the lock file another live run
    /// holds.
    pub fn take(out: &Path, id: &str) -> Result<Self, PathBuf> {
        let path = out.join(format!(".{id}.lock"));
        for _ in 0..2 {
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    let _ = write!(f, "{} {}", host(), std::process::id());
                    return Ok(ItemLock { path: Some(path) });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    if !stale(&path) {
                        return Err(path);
                    }
                    let _ = std::fs::remove_file(&path);
                }
                Err(_) => break,
            }
        }
        Ok(ItemLock { path: None })
    }
}

impl Drop for ItemLock {
    fn drop(&mut self) {
        if let Some(p) = &self.path {
            let _ = std::fs::remove_file(p);
        }
    }
}

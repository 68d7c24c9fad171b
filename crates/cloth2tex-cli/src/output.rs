//! Writing an output folder all at once: files go to a hidden staging
//! folder beside it and move into place only when everything succeeded.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// Runs `write` on a fresh staging folder, then moves its files into `dir`
/// (created if needed; files and folders of an earlier run are replaced).
/// On failure, a panic inside `write` included (it becomes an error), the
/// staging folder is removed and `dir` is left as it was. Staging folders
/// of `dir` left by runs whose process is gone (killed, crashed) are
/// removed first.
pub fn staged<T>(dir: &Path, write: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
    if dir.exists() && !dir.is_dir() {
        bail!("{}: exists and is not a folder", dir.display());
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).with_context(|| format!("{}: cannot create folder", parent.display()))?;
    let name = dir.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    remove_stale_stages(&parent, &name);
    // An existing output folder that cannot be written is found now, not after the work.
    if dir.is_dir() {
        let probe = dir.join(format!(".cloth2tex-write-test-{}", std::process::id()));
        std::fs::write(&probe, b"").with_context(|| format!("{}: cannot write here", dir.display()))?;
        let _ = std::fs::remove_file(&probe);
    }
    let stage = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir(&stage).with_context(|| format!("{}: cannot write here", parent.display()))?;
    let written = unwinding(dir, || write(&stage));
    let result = written.and_then(|value| {
        if dir.exists() {
            for entry in std::fs::read_dir(&stage)? {
                let entry = entry?;
                let target = dir.join(entry.file_name());
                // A folder of an earlier run is replaced whole (rename cannot merge).
                if target.is_dir() {
                    std::fs::remove_dir_all(&target).with_context(|| format!("{}: cannot replace", target.display()))?;
                }
                std::fs::rename(entry.path(), &target).with_context(|| format!("{}: cannot write here", dir.display()))?;
            }
        } else {
            std::fs::rename(&stage, dir).with_context(|| format!("{}: cannot create folder", dir.display()))?;
        }
        Ok(value)
    });
    let _ = std::fs::remove_dir_all(&stage);
    // Messages name the user's folder, not the staging one.
    result.map_err(|e| {
        let (stage, dir) = (stage.display().to_string(), dir.display().to_string());
        anyhow::anyhow!(e.chain().map(|c| c.to_string().replace(&stage, &dir)).collect::<Vec<_>>().join(": "))
    })
}

/// Runs `work`, turning a panic inside it into an error about `subject`
/// (a bug, but one that must not end a batch or leave files behind).
pub fn unwinding<T>(subject: &Path, work: impl FnOnce() -> Result<T>) -> Result<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).unwrap_or_else(|panic| {
        let what = panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
        bail!("{}: internal error ({}): this is a bug, please report it", subject.display(), what.unwrap_or_else(|| "a panic".into()))
    })
}

/// Whether process `pid` of this machine is gone (looked up in `/proc`;
/// never where processes cannot be looked up).
pub fn process_gone(pid: u32) -> bool {
    let proc = Path::new("/proc");
    proc.join("self").exists() && !proc.join(pid.to_string()).exists()
}

/// Removes the staging folders `.NAME.partial-PID` in `parent` whose
/// process is gone (see [`process_gone`]).
fn remove_stale_stages(parent: &Path, name: &str) {
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) else { continue };
        if pid != std::process::id() && process_gone(pid) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Writes `img` as PNG to `path` and returns the encoded bytes (for
/// embedding the same image elsewhere, such as a GLB, without reading it back).
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<Vec<u8>> {
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
    std::fs::write(path, &png).with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_is_an_error_and_stale_stages_go() {
        let root = std::env::temp_dir().join(format!("cloth2tex-staged-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        let dir = root.join("item");
        // A stage of a process that is gone (pids stay below 2^22 on Linux), and one of a live one (pid 1).
        let (stale, live) = (root.join(".item.partial-4294967290"), root.join(".item.partial-1"));
        std::fs::create_dir_all(&stale).unwrap();
        std::fs::create_dir_all(&live).unwrap();
        let err = staged(&dir, |stage| -> Result<()> {
            std::fs::write(stage.join("half.txt"), "half")?;
            panic!("boom");
        })
        .unwrap_err();
        assert!(err.to_string().contains("internal error (boom)"), "{err}");
        assert!(!dir.exists(), "nothing half-written");
        assert!(!stale.exists(), "the stale stage is removed");
        assert_eq!(live.exists(), Path::new("/proc/1").exists(), "a live process's stage stays");
        let names: Vec<String> = std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert!(!names.iter().any(|n| n.ends_with(&format!("partial-{}", std::process::id()))), "{names:?}");
        // Errors name the user's folder, not the staging one.
        let err = staged(&dir, |stage| -> Result<()> { bail!("{}: cannot write", stage.join("texture.png").display()) }).unwrap_err();
        assert_eq!(err.to_string(), format!("{}: cannot write", dir.join("texture.png").display()));
        staged(&dir, |stage| Ok(std::fs::write(stage.join("whole.txt"), "whole")?)).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("whole.txt")).unwrap(), "whole");
        std::fs::remove_dir_all(&root).unwrap();
    }
}

//! Writing an output folder all at once: files go to a hidden staging
//! folder beside it and move into place only when everything succeeded.

use std::error::Error as StdError;
use std::path::{Path, PathBuf};

use crate::Error;

/// A boxed error of any kind, as `write` closures may return.
type AnyError = Box<dyn StdError + Send + Sync>;

/// Runs `write` on a fresh staging folder, then moves its files into `dir`
/// (created if needed; files and folders of an earlier run are replaced).
/// On failure, a panic inside `write` included (it becomes an error), the
/// staging folder is removed and `dir` is left as it was. Staging folders
/// of `dir` left by runs whose process is gone (killed, crashed) are
/// removed first. Messages name `dir`, never the staging folder.
pub fn staged<T, E: Into<AnyError>>(dir: &Path, write: impl FnOnce(&Path) -> Result<T, E>) -> Result<T, Error> {
    let fail = |m: String| Error::Output(m);
    if dir.exists() && !dir.is_dir() {
        return Err(fail(format!("{}: exists and is not a folder", dir.display())));
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| fail(format!("{}: cannot create folder ({e})", parent.display())))?;
    let name = dir.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    remove_stale_stages(&parent, &name);
    // An existing output folder that cannot be written is found now, not after the work.
    if dir.is_dir() {
        let probe = dir.join(format!(".cloth2tex-write-test-{}", std::process::id()));
        std::fs::write(&probe, b"").map_err(|e| fail(format!("{}: cannot write here ({e})", dir.display())))?;
        let _ = std::fs::remove_file(&probe);
    }
    let stage = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir(&stage).map_err(|e| fail(format!("{}: cannot write here ({e})", parent.display())))?;
    let written = unwinding(dir, || write(&stage).map_err(|e| Error::Output(chain(&*e.into()))));
    let result = written.and_then(|value| move_into(&stage, dir).map(|()| value));
    let _ = std::fs::remove_dir_all(&stage);
    let (from, to) = (stage.display().to_string(), dir.display().to_string());
    result.map_err(|e| match e {
        Error::Output(m) => Error::Output(m.replace(&from, &to)),
        other => Error::Output(other.to_string().replace(&from, &to)),
    })
}

/// Moves the files of `stage` into `dir` (or `stage` itself, when `dir` is new).
fn move_into(stage: &Path, dir: &Path) -> Result<(), Error> {
    let io = |path: &Path, what: &str, e: std::io::Error| Error::Output(format!("{}: {what} ({e})", path.display()));
    if !dir.exists() {
        return std::fs::rename(stage, dir).map_err(|e| io(dir, "cannot create folder", e));
    }
    for entry in std::fs::read_dir(stage).map_err(|e| io(stage, "cannot read", e))? {
        let entry = entry.map_err(|e| io(stage, "cannot read", e))?;
        let target = dir.join(entry.file_name());
        // A folder of an earlier run is replaced whole (rename cannot merge).
        if target.is_dir() {
            std::fs::remove_dir_all(&target).map_err(|e| io(&target, "cannot replace", e))?;
        }
        std::fs::rename(entry.path(), &target).map_err(|e| io(dir, "cannot write here", e))?;
    }
    Ok(())
}

/// An error and its sources, joined by ": " (a source that the error
/// before it already ends with is said once).
pub fn chain(e: &(dyn StdError + 'static)) -> String {
    let mut parts = vec![e.to_string()];
    let mut source = e.source();
    while let Some(s) = source {
        let text = s.to_string();
        if !parts.last().is_some_and(|p| p.ends_with(&text)) {
            parts.push(text);
        }
        source = s.source();
    }
    parts.join(": ")
}

/// Runs `work`, turning a panic inside it into an error about `subject`
/// (a bug, but one that must not end a batch or leave files behind).
pub fn unwinding<T, E: From<Error>>(subject: &Path, work: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).unwrap_or_else(|panic| {
        let what = panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
        let what = what.unwrap_or_else(|| "a panic".into());
        Err(Error::Output(format!("{}: internal error ({what}): this is a bug, please report it", subject.display())).into())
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
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<Vec<u8>, Error> {
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).map_err(|e| Error::write(path, e))?;
    std::fs::write(path, &png).map_err(|e| Error::write(path, e))?;
    Ok(png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_source_that_the_error_already_says_is_said_once() {
        let e = cloth2tex_mesh::Error::io(Path::new("a.obj"), std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"));
        assert!(e.source().is_some(), "the test needs an error with a source");
        assert_eq!(chain(&e), "a.obj: no such file");
    }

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
        let err = staged(&dir, |stage| -> Result<(), Error> {
            std::fs::write(stage.join("half.txt"), "half").unwrap();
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
        let err = staged(&dir, |stage| Err(Error::write(&stage.join("texture.png"), "disk full"))).map(|()| ()).unwrap_err();
        assert_eq!(err.to_string(), format!("{}: cannot write (disk full)", dir.join("texture.png").display()));
        staged(&dir, |stage| std::fs::write(stage.join("whole.txt"), "whole")).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("whole.txt")).unwrap(), "whole");
        std::fs::remove_dir_all(&root).unwrap();
    }
}

//! Writing an output folder all at once: files go to a hidden staging
//! folder beside it and move into place only when everything succeeded.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// Runs `write` on a fresh staging folder, then moves its files into `dir`
/// (created if needed; files and folders of an earlier run are replaced).
/// On failure the staging folder is removed and `dir` is left as it was.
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
    let stage = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir(&stage).with_context(|| format!("{}: cannot write here", parent.display()))?;
    let result = write(&stage).and_then(|value| {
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
    result
}

/// Writes `img` as PNG to `path` and returns the encoded bytes (for
/// embedding the same image elsewhere, such as a GLB, without reading it back).
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<Vec<u8>> {
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
    std::fs::write(path, &png).with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(png)
}

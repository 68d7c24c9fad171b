//! The tools data generation runs: the `data-gen/` Python virtual
//! environment (made and kept in step with `requirements.txt`) and Blender.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The repository's `data-gen/` folder.
pub fn data_gen_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../data-gen")
}

/// The venv's Python, after creating the venv and installing the pinned
/// requirements if they changed since the last install. A lock file makes
/// concurrent callers (parallel tests, several xtasks) wait for one setup.
pub fn venv_python() -> Result<PathBuf> {
    let dir = data_gen_dir();
    let venv = dir.join(".venv");
    let python = venv.join("bin/python");
    let requirements = std::fs::read_to_string(dir.join("requirements.txt")).context("data-gen/requirements.txt")?;
    let stamp = venv.join("installed-requirements.txt");
    let lock = std::fs::File::create(dir.join(".venv.lock")).context("data-gen/.venv.lock")?;
    lock.lock().context("locking data-gen/.venv.lock")?;
    if python.is_file() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == requirements) {
        return Ok(python);
    }
    eprintln!("setting up {} (pip install -r requirements.txt)...", venv.display());
    let ok = Command::new("python3").args(["-m", "venv"]).arg(&venv).status().context("python3 not found: install CPython 3.11")?;
    if !ok.success() {
        bail!("python3 -m venv {} failed", venv.display());
    }
    let ok = Command::new(&python)
        .args(["-m", "pip", "install", "--quiet", "-r"])
        .arg(dir.join("requirements.txt"))
        .status()
        .context("pip")?;
    if !ok.success() {
        bail!("pip install -r data-gen/requirements.txt failed");
    }
    std::fs::write(&stamp, requirements)?;
    Ok(python)
}

/// The Blender executable (`$BLENDER` or `blender` on the PATH).
pub fn blender() -> Result<PathBuf> {
    let exe = std::env::var_os("BLENDER").map_or_else(|| PathBuf::from("blender"), PathBuf::from);
    match Command::new(&exe).arg("--version").output() {
        Ok(o) if o.status.success() => Ok(exe),
        _ => bail!(
            "Blender not found ({}): apt-get install -y --no-install-recommends blender, set BLENDER, or use --renderer builtin",
            exe.display()
        ),
    }
}

/// Runs `cmd`; on failure the error names `what` and the last line it printed on stderr.
pub fn run_checked(cmd: &mut Command, what: &str) -> Result<()> {
    let out = cmd.output().with_context(|| format!("cannot start {what}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let text = String::from_utf8_lossy(&out.stdout);
        let last = err.lines().chain(text.lines()).rev().find(|l| !l.trim().is_empty()).unwrap_or("no message");
        bail!("{what} failed ({}): {last}", out.status);
    }
    Ok(())
}

/// Renders `layout/garment.obj` (with `layout/cameras.json`) textured by
/// `texture` with Blender into `out/front.png` and `out/back.png`, with
/// `samples` Cycles samples per pixel (1: centre sample, hard alpha; more:
/// box-filtered antialiasing like the built-in renderer's).
pub fn render_blender(layout: &Path, texture: &Path, out: &Path, samples: u32) -> Result<()> {
    let mut b = Command::new(blender()?);
    b.args(["-b", "--factory-startup", "--python-exit-code", "1", "--python"]).arg(data_gen_dir().join("render_blender.py"));
    b.arg("--").arg("--obj").arg(layout.join("garment.obj")).arg("--texture").arg(texture);
    b.arg("--cameras").arg(layout.join("cameras.json")).arg("--out").arg(out).args(["--samples", &samples.to_string()]);
    run_checked(&mut b, "Blender")
}

/// Runs the `data-gen/tests` unit tests with the venv's Python.
pub fn unit_tests() -> Result<()> {
    let python = venv_python()?;
    let ok = Command::new(python).args(["-m", "unittest", "discover", "-s"]).arg(data_gen_dir().join("tests")).status()?;
    if !ok.success() {
        bail!("data-gen unit tests failed");
    }
    Ok(())
}

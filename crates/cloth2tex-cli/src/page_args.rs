//! What `report.html` shows beyond the garment: the command line, and the
//! interactive 3D view when `--viewer-js` is given (`fit`, `batch`).

use cloth2tex::Page;

/// Options of the HTML pages.
#[derive(clap::Args, Clone)]
pub struct PageArgs {
    /// Path or URL of `@google/model-viewer`'s module script
    /// (`.../@google/model-viewer/dist/model-viewer.min.js`): `report.html`
    /// then shows an interactive 3D view (else the turntable).
    #[arg(long, value_name = "PATH_OR_URL")]
    pub viewer_js: Option<String>,
}

impl PageArgs {
    /// The page options, with this process's command line.
    pub fn page(&self) -> Page {
        Page { command: Some(command_line()), viewer_js: self.viewer_js.clone() }
    }
}

/// This process's command line, each argument quoted where a shell needs it.
fn command_line() -> String {
    let plain = |a: &str| !a.is_empty() && a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    let args: Vec<String> = std::env::args().map(|a| if plain(&a) { a } else { format!("'{}'", a.replace('\'', r"'\''")) }).collect();
    let mut line = args.join(" ");
    if let Some(first) = args.first() {
        // The program by its name, not the path it was started from.
        let name = std::path::Path::new(first).file_name().map_or(first.clone(), |n| n.to_string_lossy().into_owned());
        line = line.replacen(first.as_str(), &name, 1);
    }
    line
}

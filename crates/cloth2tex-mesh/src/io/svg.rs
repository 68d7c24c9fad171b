//! A [`Pattern`] as an SVG drawing to look at: the pieces side by side in
//! millimetres, each over its texture cut-out, with its cut line, seams
//! (coloured and lettered alike on the pieces they join), grain line and name.

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec2;

use crate::io::dxf::{midpoint, GAP};
use crate::pattern::Pattern;
use crate::Error;

/// Millimetres per pattern unit.
const MM: f32 = 1000.0;
/// Empty border around the drawing (mm).
const BORDER: f32 = 20.0;
/// Seam colours, by seam letter.
const COLOURS: [&str; 6] = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"];

/// Writes `pattern` to `path`; `images[i]` (a URL: a path relative to the
/// SVG or a `data:` URL; or none) is drawn under piece `i`, covering its
/// bounding box.
pub fn write(path: &Path, pattern: &Pattern, images: &[Option<String>]) -> Result<(), Error> {
    std::fs::write(path, to_string(pattern, images)).map_err(|e| Error::io(path, e))
}

/// The SVG text of `pattern` (see [`write`]).
pub fn to_string(pattern: &Pattern, images: &[Option<String>]) -> String {
    let extent = pattern.extent(GAP) * MM + Vec2::splat(2.0 * BORDER);
    // SVG's y runs down: flip about the drawing's height.
    let at = |origin: Vec2, p: Vec2| {
        let q = (origin + p) * MM;
        Vec2::new(BORDER + q.x, extent.y - BORDER - q.y)
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w:.0}mm" height="{h:.0}mm" viewBox="0 0 {w:.1} {h:.1}" font-family="sans-serif">"#,
        w = extent.x,
        h = extent.y
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r##"<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#333"/></marker></defs>"##);
    let mut letters: Vec<String> = Vec::new();
    for (i, (piece, origin)) in pattern.pieces.iter().zip(pattern.layout(GAP)).enumerate() {
        let _ = writeln!(s, r#"<g id="{}">"#, piece.name.replace(' ', "_"));
        if let Some(Some(href)) = images.get(i) {
            let corner = at(origin, Vec2::new(0.0, piece.size.y));
            let _ = writeln!(
                s,
                r#"<image href="{href}" xlink:href="{href}" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" preserveAspectRatio="none"/>"#,
                corner.x,
                corner.y,
                piece.size.x * MM,
                piece.size.y * MM
            );
        }
        let path = |ring: &[Vec2], close: bool| {
            let mut d = String::new();
            for (k, p) in ring.iter().enumerate() {
                let q = at(origin, *p);
                let _ = write!(d, "{}{:.2},{:.2} ", if k == 0 { 'M' } else { 'L' }, q.x, q.y);
            }
            if close {
                d.push('Z');
            }
            d
        };
        let mut cut = path(&piece.outline, true);
        for hole in &piece.holes {
            cut.push(' ');
            cut.push_str(&path(hole, true));
        }
        let _ = writeln!(s, r#"<path d="{cut}" fill="none" stroke="black" stroke-width="1.2"/>"#);
        for seam in &piece.seams {
            let k = letters.iter().position(|l| *l == seam.label).unwrap_or_else(|| {
                letters.push(seam.label.clone());
                letters.len() - 1
            });
            let colour = COLOURS[k % COLOURS.len()];
            let _ = writeln!(s, r#"<path d="{}" fill="none" stroke="{colour}" stroke-width="3" stroke-opacity="0.8"/>"#, path(&seam.points, false));
            let (mid, along) = midpoint(&seam.points);
            let label = at(origin, mid + along.perp() * 0.02);
            let _ = writeln!(s, r#"<text x="{:.1}" y="{:.1}" font-size="40" font-weight="bold" fill="{colour}" text-anchor="middle" dominant-baseline="middle">{}</text>"#, label.x, label.y, seam.label);
        }
        let (g0, g1) = (at(origin, piece.grain[0]), at(origin, piece.grain[1]));
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#333" stroke-width="1.5" marker-start="url(#arrow)" marker-end="url(#arrow)"/>"##,
            g0.x, g0.y, g1.x, g1.y
        );
        let name = at(origin, 0.5 * (piece.grain[0] + piece.grain[1]));
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="36" fill="#111" stroke="white" stroke-width="4" paint-order="stroke" dx="8">{}</text>"##,
            name.x, name.y, piece.name
        );
        let _ = writeln!(s, "</g>");
    }
    s.push_str("</svg>\n");
    s
}

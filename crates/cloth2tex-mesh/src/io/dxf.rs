//! A [`Pattern`] as a DXF-AAMA file (ASCII DXF R12, millimetres), the
//! pattern exchange format garment CAD imports (CLO3D, Marvelous Designer,
//! Style3D, Gerber, Lectra): one block per piece, inserted side by side,
//! with the AAMA layers
//!
//! | layer | what |
//! |---|---|
//! | 1 | cut line (closed polyline) and the piece and style system text |
//! | 2, 3 | turn points and curve points of the cut line |
//! | 4 | a slit notch at the middle of every seam |
//! | 7 | grain line |
//! | 11 | internal cut-outs (a hood's face opening) |
//! | 14 | sew lines: each seam, on the cut line (no seam allowance) |
//! | 15 | annotation: each seam's letter, at its middle, the same on both pieces |

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec2;

use crate::pattern::{Pattern, Piece};
use crate::Error;

/// Millimetres per pattern unit (metres).
const MM: f32 = 1000.0;
/// Gap between pieces laid side by side (m).
pub const GAP: f32 = 0.05;
/// Depth of a slit notch (m).
const NOTCH: f32 = 0.006;
/// Height of system text (mm).
const TEXT_MM: f32 = 10.0;
/// The AAMA layers written, with their AutoCAD colours.
const LAYERS: [(&str, u8); 9] = [("1", 7), ("2", 1), ("3", 3), ("4", 2), ("7", 5), ("11", 6), ("14", 4), ("15", 7), ("0", 7)];

/// What the style system text says.
pub struct Style<'a> {
    /// Style name (the garment's template).
    pub name: &'a str,
    /// Sample size name.
    pub size: &'a str,
}

/// Writes `pattern` to `path`.
pub fn write(path: &Path, pattern: &Pattern, style: &Style) -> Result<(), Error> {
    std::fs::write(path, to_string(pattern, style)).map_err(|e| Error::io(path, e))
}

/// The DXF text of `pattern`.
pub fn to_string(pattern: &Pattern, style: &Style) -> String {
    let mut d = Dxf::default();
    d.section("HEADER");
    d.pair(9, "$ACADVER").pair(1, "AC1009").pair(9, "$INSUNITS").pair(70, "4");
    d.end_section();
    d.section("TABLES");
    d.table("LTYPE", 1);
    d.pair(0, "LTYPE").pair(2, "CONTINUOUS").pair(70, "0").pair(3, "Solid line").pair(72, "65").pair(73, "0").pair(40, "0.0");
    d.pair(0, "ENDTAB");
    d.table("LAYER", LAYERS.len());
    for (name, colour) in LAYERS {
        d.pair(0, "LAYER").pair(2, name).pair(70, "0").pair(62, &colour.to_string()).pair(6, "CONTINUOUS");
    }
    d.pair(0, "ENDTAB");
    d.end_section();
    d.section("BLOCKS");
    for piece in &pattern.pieces {
        block(&mut d, piece, style);
    }
    d.end_section();
    d.section("ENTITIES");
    for (piece, at) in pattern.pieces.iter().zip(pattern.layout(GAP)) {
        d.pair(0, "INSERT").pair(8, "1").pair(2, &block_name(piece));
        d.point(10, at);
    }
    let below = Vec2::new(0.0, -2.0 * TEXT_MM / MM);
    let lines = [format!("Style Name: {}", style.name), format!("Sample Size: {}", style.size), "Units: METRIC".into(), "Author: cloth2tex".into()];
    for (i, line) in lines.iter().enumerate() {
        d.text("1", below * (i + 1) as f32, line);
    }
    d.end_section();
    d.pair(0, "EOF");
    d.out
}

/// A block name DXF accepts: the piece name with spaces as underscores.
fn block_name(piece: &Piece) -> String {
    piece.name.replace(' ', "_")
}

fn block(d: &mut Dxf, piece: &Piece, style: &Style) {
    let name = block_name(piece);
    d.pair(0, "BLOCK").pair(8, "1").pair(2, &name).pair(70, "0");
    d.point(10, Vec2::ZERO);
    d.pair(3, &name);
    d.polyline("1", &piece.outline, true);
    for (p, turn) in piece.outline.iter().zip(&piece.turns) {
        d.pair(0, "POINT").pair(8, if *turn { "2" } else { "3" });
        d.point(10, *p);
    }
    for hole in &piece.holes {
        d.polyline("11", hole, true);
    }
    for seam in &piece.seams {
        d.polyline("14", &seam.points, false);
        let (mid, along) = midpoint(&seam.points);
        d.text("15", mid, &seam.label);
        // Inward of a counter-clockwise cut line is to the left of travel.
        d.line("4", mid, mid + along.perp() * NOTCH);
    }
    d.line("7", piece.grain[0], piece.grain[1]);
    let centre = 0.5 * (piece.grain[0] + piece.grain[1]);
    let lines = [format!("Piece Name: {}", piece.name), format!("Size: {}", style.size), "Quantity: 1".into(), format!("Category: {}", style.name)];
    for (i, line) in lines.iter().enumerate() {
        d.text("1", centre + Vec2::new(TEXT_MM / MM, -1.5 * TEXT_MM / MM * i as f32), line);
    }
    d.pair(0, "ENDBLK").pair(8, "1");
}

/// The point halfway along a polyline by arc length, and the unit direction there.
pub fn midpoint(points: &[Vec2]) -> (Vec2, Vec2) {
    let total: f32 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
    let mut walked = 0.0;
    for w in points.windows(2) {
        let l = w[0].distance(w[1]);
        if walked + l >= 0.5 * total && l > 0.0 {
            return (w[0].lerp(w[1], (0.5 * total - walked) / l), (w[1] - w[0]) / l);
        }
        walked += l;
    }
    (points[0], Vec2::X)
}

/// DXF group-code text being built.
#[derive(Default)]
struct Dxf {
    out: String,
}

impl Dxf {
    fn pair(&mut self, code: u16, value: &str) -> &mut Self {
        let _ = write!(self.out, "{code:>3}\n{value}\n");
        self
    }
    fn section(&mut self, name: &str) {
        self.pair(0, "SECTION").pair(2, name);
    }
    fn end_section(&mut self) {
        self.pair(0, "ENDSEC");
    }
    fn table(&mut self, name: &str, entries: usize) {
        self.pair(0, "TABLE").pair(2, name).pair(70, &entries.to_string());
    }
    /// A point in millimetres under codes `code`, `code + 10`, `code + 20`.
    fn point(&mut self, code: u16, p: Vec2) -> &mut Self {
        let mm = |v: f32| format!("{:.3}", v * MM);
        self.pair(code, &mm(p.x)).pair(code + 10, &mm(p.y)).pair(code + 20, "0.0")
    }
    fn polyline(&mut self, layer: &str, points: &[Vec2], closed: bool) {
        self.pair(0, "POLYLINE").pair(8, layer).pair(66, "1");
        self.point(10, Vec2::ZERO);
        self.pair(70, if closed { "1" } else { "0" });
        for p in points {
            self.pair(0, "VERTEX").pair(8, layer);
            self.point(10, *p);
        }
        self.pair(0, "SEQEND").pair(8, layer);
    }
    fn line(&mut self, layer: &str, a: Vec2, b: Vec2) {
        self.pair(0, "LINE").pair(8, layer);
        self.point(10, a).point(11, b);
    }
    fn text(&mut self, layer: &str, at: Vec2, text: &str) {
        self.pair(0, "TEXT").pair(8, layer);
        self.point(10, at);
        self.pair(40, &format!("{TEXT_MM:.1}")).pair(1, text);
    }
}

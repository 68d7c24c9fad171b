//! `report.html` and `tryon.html`: one offline page per garment or try-on,
//! to look at rather than read.

use crate::html::{escape, figure, open, CLOSE};
use crate::provenance::{FROM_PHOTOS, INPAINTED, OUTSIDE};
use crate::{Garment, Page, TryOn};

/// The page of `garment`, for its output folder (files by relative path;
/// `glb`, the bytes of `garment.glb`, inline for the 3D viewer, which
/// cannot fetch files of a page opened from disk).
pub fn garment_page(garment: &Garment, glb: &[u8]) -> String {
    let r = garment.report();
    let viewer = garment.page.viewer_js.as_deref().map(|js| format!("<script type=\"module\" src=\"{}\"></script>\n", escape(js)));
    let mut p = open(&format!("cloth2tex: {}", garment.name), viewer.as_deref().unwrap_or(""));
    p += &format!("<h1>{}</h1>\n", escape(&garment.name));
    p += &if r.review.review {
        format!("<p class=\"review\"><b>Needs a look:</b> {}</p>\n", escape(&r.review.reasons.join("; ")))
    } else {
        "<p class=\"ok\">No check asks for a human look.</p>\n".to_string()
    };
    p += "<h2>Photos and fit</h2>\n";
    for (file, caption) in [
        ("front_photo.jpg", "front photo"),
        ("front_render.png", "front: the fitted garment"),
        ("back_photo.jpg", "back photo"),
        ("back_render.png", "back: the fitted garment"),
    ] {
        p += &figure(file, caption, Some(256));
    }
    p += &figure("overlay.png", "fitted outline and landmarks (red) on the photos; given landmarks green", Some(512));
    p += "<h2>Texture</h2>\n";
    p += &figure("texture.png", "the finished UV texture", Some(320));
    let method = garment.inpainting.as_ref().map_or("none", |i| i.method);
    let (seen, filled) = crate::provenance::shares(&garment.fit.observed, &crate::garment::panels(&garment.coarse));
    p += &figure("provenance.png", "where each texel came from", Some(320));
    p += &format!(
        "<p class=\"legend\">{}from the photos ({:.1}%){}inpainted by <code>{}</code> ({:.1}%){}outside the panels (not on the garment)</p>\n",
        swatch(FROM_PHOTOS),
        100.0 * seen,
        swatch(INPAINTED),
        escape(method),
        100.0 * filled,
        swatch(OUTSIDE)
    );
    if garment.fit.template_positions.is_some() {
        p += "<h2>Sewing pattern</h2>\n";
        p += &figure("pattern.svg", "the pieces with their prints: seams of one letter and colour sew together", Some(640));
        p += "<p><a href=\"pattern.dxf\">pattern.dxf</a> (DXF-AAMA) imports into garment CAD; <code>pattern/</code> holds each piece's print in the piece's coordinates.</p>\n";
    }
    p += &in_3d(&garment.page, (glb, "garment.usdz"), "the textured garment");
    if garment.page.viewer_js.is_none() {
        p += "<p>For an interactive view, give the path or URL of <code>@google/model-viewer</code>'s module (<code>--viewer-js</code>, e.g. <code>node_modules/@google/model-viewer/dist/model-viewer.min.js</code>).</p>\n";
    }
    p += "<p><a href=\"garment.glb\">garment.glb</a> opens in any glTF viewer, <a href=\"garment.usdz\">garment.usdz</a> in AR Quick Look and USD tools.</p>\n";
    let pair = |v: [f32; 2]| format!("{:.3} / {:.3}", v[0], v[1]);
    let px = |v: Option<f32>| v.map_or("-".to_string(), |e| format!("{e:.1} px"));
    let mut rows = vec![
        ("silhouette IoU, front / back".to_string(), pair(r.iou)),
        ("IoU after automatic scaling".to_string(), pair(r.scaling_iou)),
        ("landmark error, front / back".to_string(), format!("{} / {}", px(r.landmark_error_px[0]), px(r.landmark_error_px[1]))),
        ("texture observed".to_string(), format!("{:.1}%", 100.0 * r.observed_fraction)),
        ("masks".to_string(), format!("{:?} / {:?}", r.masks[0], r.masks[1]).to_lowercase()),
    ];
    rows.extend(r.stages.iter().map(|s| (format!("stage {}", s.name), format!("{:.2} s", s.seconds))));
    if let Some(i) = &garment.inpainting {
        rows.push((format!("inpainting ({})", i.method), format!("{:.2} s", i.seconds)));
    }
    p += &figures(&rows);
    if !r.warnings.is_empty() {
        p += "<h2>Warnings</h2>\n<ul>\n";
        for w in &r.warnings {
            p += &format!("<li class=\"error\">{}</li>\n", escape(w));
        }
        p += "</ul>\n";
    }
    p + &ending(&garment.page)
}

fn swatch(c: image::Rgba<u8>) -> String {
    format!("<span style=\"background:rgb({},{},{})\"></span>", c[0], c[1], c[2])
}

/// The page of a try-on, for its output folder (`glb`: the bytes of
/// `tryon.glb`, inline for the 3D viewer).
pub fn tryon_page(tryon: &TryOn, glb: &[u8]) -> String {
    let (d, body) = (&tryon.drape, &tryon.body.body);
    let viewer = tryon.page.viewer_js.as_deref().map(|js| format!("<script type=\"module\" src=\"{}\"></script>\n", escape(js)));
    let mut p = open(&format!("cloth2tex: {} on {}", tryon.name, body.name), viewer.as_deref().unwrap_or(""));
    p += &format!("<h1>{} on {}</h1>\n", escape(&tryon.name), escape(&body.name));
    p += &if d.review.is_empty() {
        "<p class=\"ok\">Every drape check passed.</p>\n".to_string()
    } else {
        format!("<p class=\"review\"><b>Needs a look:</b> {}</p>\n", escape(&d.review.join("; ")))
    };
    p += "<h2>Draped</h2>\n";
    p += &figure("front_render.png", "front", Some(320));
    p += &figure("back_render.png", "back", Some(320));
    p += &in_3d(&tryon.page, (glb, "tryon.usdz"), "the garment on the body");
    p += "<p><a href=\"tryon.glb\">tryon.glb</a> (body and garment) and <a href=\"garment_draped.glb\">garment_draped.glb</a> open in any glTF viewer; <a href=\"tryon.usdz\">tryon.usdz</a> and <a href=\"garment_draped.usdz\">garment_draped.usdz</a> in AR Quick Look and USD tools.</p>\n";
    let m = &body.measurements;
    let c = &d.checks;
    let mut rows = vec![
        ("body: height, chest, waist, hips".to_string(), format!("{:.0} / {:.0} / {:.0} / {:.0} cm", m.height_cm, m.chest_cm, m.waist_cm, m.hips_cm)),
        ("garment girth over the body's".to_string(), format!("{:.0} cm over {:.0} cm", d.cut.garment_girth_cm, d.cut.body_girth_cm)),
        ("substeps, settled".to_string(), format!("{}, {}", d.outcome.steps, if d.outcome.settled { "yes" } else { "no" })),
        ("deepest into the body".to_string(), format!("{:.1} mm", c.deepest_penetration_m * 1000.0)),
        ("stretch: median, 95th percentile".to_string(), format!("{:.1}%, {:.1}%", c.stretch_median * 100.0, c.stretch_p95 * 100.0)),
        ("edges through the garment".to_string(), c.crossings.to_string()),
        ("seconds".to_string(), format!("{:.1} s", d.seconds)),
    ];
    if let Some(matched) = &tryon.body.matched {
        rows.extend(matched.residuals().into_iter().map(|(n, asked, got)| (format!("{n}: asked, built"), format!("{asked:.0} cm, {got:.1} cm"))));
    }
    p += &figures(&rows);
    p + &ending(&tryon.page)
}

/// The "In 3D" section: the interactive view of `model.0` (the page's
/// GLB's bytes; `model.1`, its USDZ's file, for AR on iPhones and iPads)
/// where the page has a viewer script, and the turntable.
fn in_3d(page: &Page, model: (&[u8], &str), alt: &str) -> String {
    let mut p = "<h2>In 3D</h2>\n".to_string();
    if page.viewer_js.is_some() {
        p += &format!(
            "<model-viewer loading=\"eager\" src=\"data:model/gltf-binary;base64,{}\" ios-src=\"{}\" ar camera-controls auto-rotate alt=\"{}\"></model-viewer>\n",
            crate::html::base64(model.0),
            escape(model.1),
            escape(alt)
        );
    }
    p + &figure("turntable.gif", "turntable", Some(256))
}

/// The "Figures" table of (name, value) rows.
fn figures(rows: &[(String, String)]) -> String {
    let mut p = "<h2>Figures</h2>\n<table>\n".to_string();
    for (k, v) in rows {
        p += &format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v));
    }
    p + "</table>\n"
}

/// A page's end: its command line where known, the link to
/// `report.json`, and the closing tags.
fn ending(page: &Page) -> String {
    let mut p = String::new();
    if let Some(c) = &page.command {
        p += &format!("<h2>Command</h2>\n<pre>{}</pre>\n", escape(c));
    }
    p + "<p>Every figure: <a href=\"report.json\">report.json</a>.</p>\n" + CLOSE
}

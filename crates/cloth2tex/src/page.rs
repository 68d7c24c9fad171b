//! `report.html`: one offline page per garment, to look at rather than read.

use crate::html::{escape, figure, open, CLOSE};
use crate::provenance::{FROM_PHOTOS, INPAINTED, OUTSIDE};
use crate::Garment;

/// What the page says beyond the garment itself.
#[derive(Clone, Debug, Default)]
pub struct Page {
    /// The command line that made the garment, shown as it is.
    pub command: Option<String>,
    /// Path or URL of `@google/model-viewer`'s module script: with it the
    /// page shows an interactive 3D view of `garment.glb`; without it, the
    /// turntable.
    pub viewer_js: Option<String>,
}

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
    p += "<h2>In 3D</h2>\n";
    if garment.page.viewer_js.is_some() {
        p += &format!(
            "<model-viewer loading=\"eager\" src=\"data:model/gltf-binary;base64,{}\" camera-controls auto-rotate alt=\"the textured garment\"></model-viewer>\n",
            crate::html::base64(glb)
        );
    }
    p += &figure("turntable.gif", "turntable", Some(256));
    if garment.page.viewer_js.is_none() {
        p += "<p>For an interactive view, give the path or URL of <code>@google/model-viewer</code>'s module (<code>--viewer-js</code>, e.g. <code>node_modules/@google/model-viewer/dist/model-viewer.min.js</code>).</p>\n";
    }
    p += "<p><a href=\"garment.glb\">garment.glb</a> opens in any glTF viewer.</p>\n";
    p += "<h2>Figures</h2>\n<table>\n";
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
    for (k, v) in rows {
        p += &format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(&k), escape(&v));
    }
    p += "</table>\n";
    if !r.warnings.is_empty() {
        p += "<h2>Warnings</h2>\n<ul>\n";
        for w in &r.warnings {
            p += &format!("<li class=\"error\">{}</li>\n", escape(w));
        }
        p += "</ul>\n";
    }
    if let Some(c) = &garment.page.command {
        p += &format!("<h2>Command</h2>\n<pre>{}</pre>\n", escape(c));
    }
    p += "<p>Every figure: <a href=\"report.json\">report.json</a>.</p>\n";
    p + CLOSE
}

fn swatch(c: image::Rgba<u8>) -> String {
    format!("<span style=\"background:rgb({},{},{})\"></span>", c[0], c[1], c[2])
}

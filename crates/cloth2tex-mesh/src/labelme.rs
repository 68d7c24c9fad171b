//! Landmarks in photos as labelme JSON files (one point shape per landmark,
//! `shapes[].label` and `shapes[].points[0]`, in pixels of the image).

use std::collections::BTreeMap;
use std::path::Path;

use glam::Vec2;

use crate::landmarks::VOCABULARY;
use crate::Error;

/// Reads a labelme JSON of a `w` x `h` image. Unknown labels are skipped
/// with a warning to `warn`; points outside the image are errors naming the
/// file and the landmark.
pub fn read_labelme(path: &Path, w: u32, h: u32, warn: &mut dyn FnMut(String)) -> Result<BTreeMap<String, Vec2>, Error> {
    let bad = |m: String| Error::format(path, m);
    crate::io::require_file(path, "a landmarks file").map_err(|e| bad(e.to_string()))?;
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read ({e})")))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(format!("not JSON ({e})")))?;
    let shapes = json.get("shapes").and_then(|s| s.as_array()).ok_or_else(|| bad("no `shapes` array (labelme format)".into()))?;
    let mut out = BTreeMap::new();
    for s in shapes {
        let label = s.get("label").and_then(|l| l.as_str()).ok_or_else(|| bad("a shape has no label".into()))?;
        let pt = s
            .get("points")
            .and_then(|p| p.get(0))
            .and_then(|p| Some(Vec2::new(p.get(0)?.as_f64()? as f32, p.get(1)?.as_f64()? as f32)))
            .ok_or_else(|| bad(format!("landmark `{label}` has no point")))?;
        if !VOCABULARY.contains(&label) {
            warn(format!("{}: unknown landmark label `{label}` ignored", path.display()));
            continue;
        }
        if pt.x < 0.0 || pt.y < 0.0 || pt.x > w as f32 || pt.y > h as f32 {
            return Err(bad(format!("landmark `{label}` at ({:.1}, {:.1}) is outside the {w}x{h} image", pt.x, pt.y)));
        }
        if out.insert(label.to_string(), pt).is_some() {
            warn(format!("{}: landmark `{label}` appears more than once: its last point is used", path.display()));
        }
    }
    Ok(out)
}

/// Writes landmarks as labelme 4.6 JSON for the image `image_name` of `w` x `h`.
pub fn write_labelme(path: &Path, landmarks: &BTreeMap<String, Vec2>, image_name: &str, w: u32, h: u32) -> std::io::Result<()> {
    let shapes: Vec<serde_json::Value> = landmarks
        .iter()
        .map(|(label, p)| {
            serde_json::json!({"label": label, "points": [[p.x, p.y]], "group_id": null, "shape_type": "point", "flags": {}})
        })
        .collect();
    let doc = serde_json::json!({"version": "4.6.0", "flags": {}, "shapes": shapes, "imagePath": image_name,
        "imageData": null, "imageHeight": h, "imageWidth": w});
    std::fs::write(path, serde_json::to_string_pretty(&doc).expect("json"))
}


//! The studio look of a synthetic catalog pair: what real product photos
//! have and an emission-only render lacks. Drawn from a seed per sample
//! ([`StudioLook::draw`]), recorded in `meta.json`:
//! - a key, a fill and an ambient light with soft shadows (the back photo's
//!   studio is the front's, turned with the camera);
//! - wrinkles: a displacement along the normals by a few plane waves;
//! - occluding poses in a share of the samples: sleeves lowered and swung
//!   forward, so that they cross the body in the front photo and the body
//!   hides them in the back photo; and, for a garment with a hood, the
//!   hood fallen back over the shoulders, hiding the top of the back
//!   ([`StudioLook::occluding_pose`]);
//! - camera jitter: each view's scale and framing moved a little;
//! - JPEG compression at a catalog-like quality, on a light backdrop.

use std::io::Cursor;

use cloth2tex_mesh::blendshapes::HOOD_DOWN;
use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::Mesh;
use cloth2tex_raster::{Light, OrthoCamera, StudioLights};
use glam::{Vec2, Vec3};
use image::{codecs::jpeg::JpegEncoder, GrayImage, Luma, Rgb, RgbImage, RgbaImage};
use serde::Serialize;

/// One plane wave of the wrinkle displacement.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Wave {
    /// Unit direction the wave runs along.
    pub direction: Vec3,
    /// Wavelength (metres).
    pub wavelength: f32,
    /// Phase (radians).
    pub phase: f32,
}

/// A small displacement along the vertex normals: the sum of `waves`, each
/// of amplitude `amplitude / sqrt(waves)` (so at most twice `amplitude`
/// with four waves).
#[derive(Clone, Debug, Serialize)]
pub struct Wrinkles {
    /// Peak displacement (metres).
    pub amplitude: f32,
    /// The waves.
    pub waves: Vec<Wave>,
}

/// How a view's camera is moved from the centred framing.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Jitter {
    /// Zoom factor.
    pub scale: f32,
    /// Shift of the garment in the image (share of the image's width and height).
    pub shift: Vec2,
}

/// Everything drawn for one sample's studio look.
#[derive(Clone, Debug, Serialize)]
pub struct StudioLook {
    /// The front photo's lights.
    pub lights: StudioLights,
    /// The wrinkles.
    pub wrinkles: Wrinkles,
    /// Front and back camera jitter.
    pub jitter: [Jitter; 2],
    /// JPEG quality (1-100).
    pub jpeg_quality: u8,
    /// Backdrop colour behind the garment.
    pub backdrop: [u8; 3],
    /// Weights of `sleeve_lower` and `sleeve_forward` for an occluding
    /// pose, drawn for [`OCCLUDING_SHARE`] of the samples.
    pub occluding: Option<[f32; 2]>,
    /// Whether a hood, if the garment has one, has fallen back over the
    /// shoulders (drawn for [`HOOD_DOWN_SHARE`] of the samples).
    pub hood_down: bool,
}

/// Share of the samples drawn with an occluding pose.
pub const OCCLUDING_SHARE: f32 = 0.3;

/// Share of the samples whose hood has fallen back.
pub const HOOD_DOWN_SHARE: f32 = 0.4;

/// The blendshapes an occluding pose sets.
const OCCLUDING_SHAPES: [&str; 2] = ["sleeve_lower", "sleeve_forward"];

impl StudioLook {
    /// The look drawn from `seed`. The lights are scaled so that a surface
    /// facing the camera receives `exposure` (0.9-1.05) of full white.
    pub fn draw(seed: u64) -> StudioLook {
        let mut rng = SplitMix64(seed ^ 0x57D1_0000);
        let mut range = |lo: f32, hi: f32| lo + (hi - lo) * rng.next_f32();
        let direction = |azimuth: f32, elevation: f32| Vec3::new(azimuth.sin() * elevation.cos(), elevation.sin(), azimuth.cos() * elevation.cos());
        let side = if range(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
        let key_dir = direction(side * range(20f32, 50.0).to_radians(), range(20f32, 50.0).to_radians());
        let fill_dir = direction(-side * range(30f32, 70.0).to_radians(), range(0f32, 25.0).to_radians());
        let (key, fill, ambient) = (range(0.5, 0.8), range(0.1, 0.3), range(0.2, 0.4));
        let exposure = range(0.9, 1.05);
        let k = exposure / (ambient + key * key_dir.z + fill * fill_dir.z);
        let lights = StudioLights {
            key: Light { toward: key_dir, strength: key * k, softness: range(0.05, 0.2) },
            fill: Light { toward: fill_dir, strength: fill * k, softness: range(0.2, 0.5) },
            ambient: ambient * k,
        };
        let waves = (0..4)
            .map(|_| {
                let angle = range(0.0, std::f32::consts::PI);
                Wave { direction: Vec3::new(angle.cos(), angle.sin(), 0.0), wavelength: range(0.06, 0.14), phase: range(0.0, std::f32::consts::TAU) }
            })
            .collect();
        let wrinkles = Wrinkles { amplitude: range(0.0015, 0.005), waves };
        let mut jitter = || Jitter { scale: range(0.92, 1.03), shift: Vec2::new(range(-0.025, 0.025), range(-0.025, 0.025)) };
        let jitter = [jitter(), jitter()];
        let quality = range(70.0, 95.0).round() as u8;
        let grey = range(232.0, 250.0);
        let tint = [range(-4.0, 4.0), range(-4.0, 4.0), range(-4.0, 4.0)];
        let backdrop = tint.map(|t| (grey + t).round().clamp(0.0, 255.0) as u8);
        let occluding = (range(0.0, 1.0) < OCCLUDING_SHARE).then(|| [range(0.8, 1.0), range(0.8, 1.0)]);
        // Drawn last, so that the draws before it are those of looks drawn before it existed.
        let hood_down = range(0.0, 1.0) < HOOD_DOWN_SHARE;
        StudioLook { lights, wrinkles, jitter, jpeg_quality: quality, backdrop, occluding, hood_down }
    }

    /// The blendshape weights of the occluding pose, for a template with
    /// these blendshapes: the sleeves across the body, the hood fallen back
    /// (with weight 1), either, both or none, as drawn and as the template
    /// has sleeves and a hood.
    pub fn occluding_pose(&self, blendshapes: &[cloth2tex_mesh::Blendshape]) -> Vec<(String, f32)> {
        let has = |n: &str| blendshapes.iter().any(|b| b.name == n);
        let mut pose = match self.occluding {
            Some(w) if OCCLUDING_SHAPES.iter().all(|n| has(n)) => OCCLUDING_SHAPES.iter().zip(w).map(|(n, w)| (n.to_string(), w)).collect(),
            _ => Vec::new(),
        };
        if self.hood_down && has(HOOD_DOWN) {
            pose.push((HOOD_DOWN.to_string(), 1.0));
        }
        pose
    }
}

/// `mesh` displaced along its vertex normals by `wrinkles`.
pub fn wrinkled(mesh: &Mesh, wrinkles: &Wrinkles) -> Mesh {
    let normals = mesh.vertex_normals();
    let norm = 1.0 / (wrinkles.waves.len().max(1) as f32).sqrt();
    let mut out = mesh.clone();
    for (p, n) in out.positions.iter_mut().zip(normals) {
        let h: f32 = wrinkles.waves.iter().map(|w| (std::f32::consts::TAU * p.dot(w.direction) / w.wavelength + w.phase).sin()).sum();
        *p += n * (wrinkles.amplitude * norm * h);
    }
    out
}

/// `camera` zoomed and shifted by `jitter`.
pub fn jittered(camera: OrthoCamera, jitter: &Jitter) -> OrthoCamera {
    let scale = camera.scale * jitter.scale;
    let sx = if camera.view == cloth2tex_mesh::Panel::Front { 1.0 } else { -1.0 };
    let shift = jitter.shift * Vec2::new(camera.width as f32, camera.height as f32);
    let centre = camera.centre - Vec2::new(sx * shift.x, -shift.y) / scale;
    OrthoCamera { scale, centre, ..camera }
}

/// A render as a catalog photo: composed on the backdrop and compressed as
/// JPEG at the look's quality. Returns the JPEG file's bytes and the
/// garment mask (alpha > 127).
pub fn as_photo(render: &RgbaImage, look: &StudioLook) -> (Vec<u8>, GrayImage) {
    let back = look.backdrop.map(|c| c as f32);
    let rgb = RgbImage::from_fn(render.width(), render.height(), |x, y| {
        let p = render.get_pixel(x, y);
        let a = p[3] as f32 / 255.0;
        Rgb(std::array::from_fn(|c| (p[c] as f32 * a + back[c] * (1.0 - a)).round() as u8))
    });
    let mut bytes = Vec::new();
    JpegEncoder::new_with_quality(Cursor::new(&mut bytes), look.jpeg_quality).encode_image(&rgb).expect("JPEG encoding into memory");
    let mask = GrayImage::from_fn(render.width(), render.height(), |x, y| Luma([if render.get_pixel(x, y)[3] > 127 { 255 } else { 0 }]));
    (bytes, mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_seeded_and_in_range() {
        let (a, b) = (StudioLook::draw(7), StudioLook::draw(7));
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
        assert_ne!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&StudioLook::draw(8)).unwrap());
        for seed in 0..50 {
            let l = StudioLook::draw(seed);
            let facing = l.lights.ambient + l.lights.key.strength * l.lights.key.toward.z + l.lights.fill.strength * l.lights.fill.toward.z;
            assert!((0.9..=1.05 + 1e-4).contains(&facing), "seed {seed}: exposure {facing}");
            assert!((70..=95).contains(&l.jpeg_quality));
            assert!(l.wrinkles.amplitude > 0.0 && l.wrinkles.amplitude <= 0.005);
        }
    }

    #[test]
    fn about_a_third_of_the_looks_pose_sleeves_across_the_body() {
        let share = (0..400).filter(|&s| StudioLook::draw(s).occluding.is_some()).count() as f32 / 400.0;
        assert!((share - OCCLUDING_SHARE).abs() < 0.06, "{share}");
        let seed = (0..).find(|&s| StudioLook::draw(s).occluding.is_some()).unwrap();
        let look = StudioLook::draw(seed);
        let sleeved = cloth2tex_mesh::Template::builtin("tshirt", &cloth2tex_mesh::BuildOptions { vertices: 600, ..Default::default() }).unwrap();
        let skirt = cloth2tex_mesh::Template::builtin("skirt", &cloth2tex_mesh::BuildOptions { vertices: 600, ..Default::default() }).unwrap();
        let pose = look.occluding_pose(&sleeved.blendshapes);
        assert_eq!(pose.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(), OCCLUDING_SHAPES);
        assert!(pose.iter().all(|(_, w)| (0.8..=1.0).contains(w)));
        assert!(look.occluding_pose(&skirt.blendshapes).is_empty(), "a skirt has no sleeves to pose");
    }

    #[test]
    fn hoods_fall_back_in_their_share_of_the_looks_and_only_on_a_hood() {
        let share = (0..400).filter(|&s| StudioLook::draw(s).hood_down).count() as f32 / 400.0;
        assert!((share - HOOD_DOWN_SHARE).abs() < 0.06, "{share}");
        let seed = (0..).find(|&s| StudioLook::draw(s).hood_down && StudioLook::draw(s).occluding.is_none()).unwrap();
        let look = StudioLook::draw(seed);
        let opts = cloth2tex_mesh::BuildOptions { vertices: 1500, ..Default::default() };
        let hoodie = cloth2tex_mesh::Template::builtin("hoodie", &opts).unwrap();
        let tshirt = cloth2tex_mesh::Template::builtin("tshirt", &opts).unwrap();
        assert_eq!(look.occluding_pose(&hoodie.blendshapes), [(HOOD_DOWN.to_string(), 1.0)]);
        assert!(look.occluding_pose(&tshirt.blendshapes).is_empty(), "a T-shirt has no hood");
    }

    #[test]
    fn wrinkles_move_vertices_along_their_normals_by_at_most_the_amplitude() {
        let t = cloth2tex_mesh::Template::builtin("skirt", &cloth2tex_mesh::BuildOptions { vertices: 600, ..Default::default() }).unwrap();
        let look = StudioLook::draw(3);
        let moved = wrinkled(&t.mesh, &look.wrinkles);
        let normals = t.mesh.vertex_normals();
        let mut largest = 0f32;
        for ((a, b), n) in t.mesh.positions.iter().zip(&moved.positions).zip(&normals) {
            let d = *b - *a;
            assert!(d.cross(*n).length() < 1e-6, "off the normal");
            largest = largest.max(d.length());
        }
        assert!(largest <= look.wrinkles.amplitude * 2.0 + 1e-6 && largest > 0.2 * look.wrinkles.amplitude, "{largest}");
    }

    #[test]
    fn a_photo_is_a_jpeg_with_the_alpha_as_mask() {
        let render = RgbaImage::from_fn(32, 32, |x, _| image::Rgba(if x < 16 { [200, 40, 40, 255] } else { [0, 0, 0, 0] }));
        let look = StudioLook::draw(1);
        let (jpeg, mask) = as_photo(&render, &look);
        let back = image::load_from_memory(&jpeg).unwrap().to_rgb8();
        assert_eq!(mask.get_pixel(3, 3)[0], 255);
        assert_eq!(mask.get_pixel(30, 3)[0], 0);
        let far = back.get_pixel(30, 30);
        assert!((0..3).all(|c| (far[c] as i32 - look.backdrop[c] as i32).abs() <= 6), "{far:?} vs {:?}", look.backdrop);
    }
}

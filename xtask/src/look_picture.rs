//! `cargo xtask look-picture`: the studio look's parts one by one, as a
//! picture for `data-gen/README.md`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use cloth2tex_synthetic::look::{as_photo, Jitter, Wrinkles};
use cloth2tex_synthetic::{pattern_texture, Scene, StudioLook};
use glam::Vec2;
use image::{imageops, Rgba, RgbaImage};

/// Arguments of `cargo xtask look-picture`.
#[derive(clap::Args)]
pub struct LookPictureArgs {
    /// Output PNG.
    #[arg(long)]
    out: PathBuf,
    /// Template.
    #[arg(long, default_value = "hoodie")]
    template: String,
    /// Seed of the variant and of its look.
    #[arg(long, default_value_t = 3)]
    seed: u64,
    /// UV texture (default: the built-in test pattern).
    #[arg(long)]
    texture: Option<PathBuf>,
}

/// Writes five front views side by side: flat; lights and soft shadows;
/// with wrinkles; with camera jitter; and a 2x crop of the JPEG. Below
/// them, the occluding poses, front and back: the sleeves across the
/// body, and the hood (if the template has one) fallen back.
pub fn run(args: LookPictureArgs) -> Result<()> {
    let texture = match &args.texture {
        Some(p) => image::open(p).with_context(|| format!("{}: not a readable image", p.display()))?.to_rgba8(),
        None => pattern_texture(512, args.seed),
    };
    let look = StudioLook::draw(args.seed);
    let still = [Jitter { scale: 1.0, shift: Vec2::ZERO }; 2];
    let lit_only = StudioLook { wrinkles: Wrinkles { amplitude: 0.0, ..look.wrinkles.clone() }, jitter: still, ..look.clone() };
    let wrinkled = StudioLook { jitter: still, ..look.clone() };
    let front = |look: Option<&StudioLook>| -> Result<RgbaImage> {
        let scene = Scene::new(&args.template, &[], Some(args.seed), 512)?;
        let scene = match look {
            Some(l) => scene.in_studio(l),
            None => scene,
        };
        let [front, _] = scene.render(&texture);
        Ok(front)
    };
    let full = front(Some(&look))?;
    let (jpeg, _) = as_photo(&full, &look);
    let photo = image::load_from_memory(&jpeg)?.to_rgba8();
    let crop = imageops::crop_imm(&photo, 192, 160, 128, 128).to_image();
    let zoom = imageops::resize(&crop, 512, 512, imageops::FilterType::Nearest);
    let panels = [front(None)?, front(Some(&lit_only))?, front(Some(&wrinkled))?, full, zoom];
    let posed = |occluding: Option<[f32; 2]>, hood_down: bool| -> Result<[RgbaImage; 2]> {
        let look = StudioLook { occluding, hood_down, ..wrinkled.clone() };
        Ok(Scene::new_in_studio(&args.template, &[], Some(args.seed), 512, &look)?.render(&texture))
    };
    let [sleeves_front, sleeves_back] = posed(Some([0.9, 0.9]), false)?;
    let [hood_front, hood_back] = posed(None, true)?;
    let occluding = [sleeves_front, sleeves_back, hood_front, hood_back];
    let backdrop = Rgba([look.backdrop[0], look.backdrop[1], look.backdrop[2], 255]);
    let mut sheet = RgbaImage::from_pixel(512 * panels.len() as u32, 1024, backdrop);
    for (row, images) in [&panels[..], &occluding[..]].iter().enumerate() {
        for (i, p) in images.iter().enumerate() {
            imageops::overlay(&mut sheet, p, 512 * i as i64, 512 * row as i64);
        }
    }
    let sheet = imageops::resize(&sheet, 256 * panels.len() as u32, 512, imageops::FilterType::Triangle);
    sheet.save(&args.out).with_context(|| format!("{}: cannot write", args.out.display()))?;
    println!("wrote {}", args.out.display());
    Ok(())
}

//! `cloth2tex bench inpaint-real`: Phase II on the real catalog pairs,
//! which have no ground-truth texture. Each pair is fitted once; its
//! coarse texture is completed by each method; the garment is rendered
//! with each result and scored against the photo inside the hand-made
//! mask. A picture grid per pair puts photo, re-renders and textures side
//! by side for a person to judge.

use std::path::Path;

use anyhow::Result;
use cloth2tex_eval::compose;
use cloth2tex_fit::{FitConfig, Fitter};
use cloth2tex_inpaint::blend::{apply, WHOLE};
use cloth2tex_inpaint::delight::delight;
use cloth2tex_inpaint::{diffuse, Coarse, Pix2PixHd};
use cloth2tex_metrics::psnr_masked;
use cloth2tex_mesh::{library, BuildOptions, Template};
use cloth2tex_raster::{render, Material, RenderOptions, Shading};
use image::{imageops, Rgba, RgbaImage};
use serde::Serialize;

use super::fit::{catalog_pairs, side, Distortion};
use crate::lettering;

/// Re-render PSNR of one pair under each method.
#[derive(Serialize)]
pub struct PairPsnr {
    /// `<category>/<id>`.
    pub pair: String,
    /// (method, mean over front and back of the re-render PSNR in dB inside the mask).
    pub psnr: Vec<(String, f64)>,
}

/// Side of each picture in the grids.
const THUMB: u32 = 160;

/// How a compared method completes the coarse texture.
enum Completion {
    /// Not at all.
    Nothing,
    /// The diffusion baseline.
    Ns,
    /// The network's output, blended with this band into the coarse
    /// texture, delit first where `delit`.
    Network { band: u32, delit: bool },
}

/// A method compared: its name, its label on the grids (capitals, digits
/// and points only) and what it does.
struct Compared {
    name: String,
    label: &'static str,
    completion: Completion,
}

/// The methods compared: none, ns, the network as the model is used and,
/// where that is not the paper's blend (a model that delights, or band
/// [`WHOLE`]), the paper's: band 0 on the texture with its light kept.
fn methods(model: &Pix2PixHd) -> Vec<Compared> {
    let delit = model.delight;
    let own = match (delit, model.band == WHOLE) {
        (true, _) => "NETWORK DELIT",
        (false, true) => "NETWORK EVERYWHERE",
        (false, false) => "NETWORK IN HOLES",
    };
    let name = format!("pix2pixhd (band {}{})", model.band, if delit { ", delit" } else { "" });
    let mut m = vec![
        Compared { name: "none".into(), label: "NONE", completion: Completion::Nothing },
        Compared { name: "ns".into(), label: "NS", completion: Completion::Ns },
        Compared { name, label: own, completion: Completion::Network { band: model.band, delit } },
    ];
    if delit || model.band == WHOLE {
        let completion = Completion::Network { band: 0, delit: false };
        m.push(Compared { name: "pix2pixhd (paper's blend, band 0)".into(), label: "NETWORK IN HOLES", completion });
    }
    m
}

/// Runs the comparison; writes `grid_<category>_<id>.png` per pair and
/// `grid.jpg` (every pair, one row each) into `out`.
pub fn run(root: &Path, model: &Pix2PixHd, out: &Path, mut each: impl FnMut(&PairPsnr)) -> Result<Vec<PairPsnr>> {
    std::fs::create_dir_all(out)?;
    let fitter = Fitter::new(FitConfig::default());
    let list = methods(model);
    let mut rows = Vec::new();
    let mut sheet: Vec<RgbaImage> = Vec::new();
    for (category, dir) in catalog_pairs(root)? {
        let spec = library::spec(&category)?;
        let template = Template::builtin(&spec.name, &BuildOptions::default())?;
        let [(front, front_mask, ..), (back, back_mask, ..)] = [side(&dir, "front", false, &Distortion::default(), true)?, side(&dir, "back", false, &Distortion::default(), false)?];
        let fit = fitter.fit(&template, &front, &back, &mut |_| {})?;
        let coarse = &fit.texture;
        let panels = cloth2tex::panels(coarse);
        let normals = fit.normal_map();
        let lit = Coarse { texture: coarse, observed: &fit.observed, panels: &panels, normals: &normals };
        // The network's output for the texture with its light kept, and (for
        // a model that delights) for the delit texture with that texture.
        let network = model.predict(lit);
        let delit = model.delight.then(|| {
            let texture = delight(lit).0;
            let out = model.predict(Coarse { texture: &texture, ..lit });
            (texture, out)
        });
        let (views, masks) = ([&front, &back], [&front_mask, &back_mask]);
        let mut psnr = Vec::new();
        let mut row_pictures = vec![thumb(&views[0].image)];
        let mut textures = Vec::new();
        for m in &list {
            let texture = match m.completion {
                Completion::Nothing => coarse.clone(),
                Completion::Ns => diffuse(coarse, &fit.observed, &panels),
                Completion::Network { band, delit: false } => apply(coarse, &network, &fit.observed, &panels, band),
                Completion::Network { band, delit: true } => {
                    let (texture, out) = delit.as_ref().expect("only a model that delights is compared delit");
                    apply(texture, out, &fit.observed, &panels, band)
                }
            };
            let opts = RenderOptions { material: Material::Texture(&texture), shading: Shading::Emission, supersample: 2 };
            let renders: Vec<_> = (0..2).map(|i| compose(&render(&fit.mesh, &fit.cameras[i], &opts), [255; 3])).collect();
            let p = (0..2).map(|i| psnr_masked(&renders[i], &views[i].image, masks[i])).sum::<f64>() / 2.0;
            psnr.push((m.name.clone(), p));
            row_pictures.push(thumb(&renders[0]));
            textures.push(thumb(&compose(&texture, [255; 3])));
        }
        row_pictures.extend(textures);
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        let labels: Vec<String> = std::iter::once(pair.replace(['/', '-', '_'], " ").to_uppercase())
            .chain(list.iter().zip(&psnr).map(|(m, (_, p))| format!("RENDER {} {p:.2} DB", m.label)))
            .chain(list.iter().map(|m| format!("TEXTURE {}", m.label)))
            .collect();
        let row_grid = grid(&row_pictures, &labels);
        row_grid.save(out.join(format!("grid_{}.png", pair.replace('/', "_"))))?;
        sheet.push(row_grid);
        let row = PairPsnr { pair, psnr };
        each(&row);
        rows.push(row);
    }
    if let Some(first) = sheet.first() {
        let mut all = RgbaImage::from_pixel(first.width(), sheet.iter().map(|g| g.height()).sum(), Rgba([255, 255, 255, 255]));
        let mut y = 0;
        for g in &sheet {
            imageops::overlay(&mut all, g, 0, y);
            y += g.height() as i64;
        }
        image::DynamicImage::ImageRgba8(all).to_rgb8().save(out.join("grid.jpg"))?;
    }
    Ok(rows)
}

/// An RGB picture scaled to fit a `THUMB` square, as RGBA.
fn thumb(img: &image::RgbImage) -> RgbaImage {
    let rgba = image::DynamicImage::ImageRgb8(img.clone()).to_rgba8();
    imageops::resize(&rgba, THUMB, THUMB * img.height() / img.width().max(1), imageops::FilterType::Triangle)
}

/// One row of pictures, each with its label above.
fn grid(pictures: &[RgbaImage], labels: &[String]) -> RgbaImage {
    let height = pictures.iter().map(|p| p.height()).max().unwrap_or(THUMB) + 14;
    let mut out = RgbaImage::from_pixel((THUMB + 4) * pictures.len() as u32, height, Rgba([255, 255, 255, 255]));
    for (i, (p, l)) in pictures.iter().zip(labels).enumerate() {
        let x = ((THUMB + 4) * i as u32) as i64;
        lettering::text(&mut out, x, 2, l, 1, Rgba([0, 0, 0, 255]));
        imageops::overlay(&mut out, p, x, 14);
    }
    out
}

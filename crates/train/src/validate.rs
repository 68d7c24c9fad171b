//! Validation every epoch: SSIM/PSNR inside the UV panels of the completed
//! textures against the ground truth (and of the diffusion baseline, once),
//! a grid of examples, and the CSV log.

use std::io::{BufRead, Write};
use std::path::Path;

use anyhow::{Context, Result};
use cloth2tex_inpaint::blend::{apply, BANDS, WHOLE};
use cloth2tex_inpaint::Pix2PixHd;
use image::{imageops, Rgba, RgbaImage};
use serde::Serialize;

use crate::data::{opaque, Pair};

/// Mean scores over a set.
#[derive(Clone, Copy, Default)]
pub struct Scores {
    /// SSIM inside the panels.
    pub ssim: f64,
    /// PSNR inside the panels (dB).
    pub psnr: f64,
}

/// Running mean of scores.
fn add(s: &mut Scores, sc: &cloth2tex_eval::Scores, n: usize) {
    s.ssim += sc.ssim / n as f64;
    s.psnr += sc.psnr / n as f64;
}

/// Scores of the UV-constrained diffusion (`ns`) on the validation set.
pub fn baseline(val: &[Pair]) -> Scores {
    let mut s = Scores::default();
    for p in val {
        let i = &p.images;
        add(&mut s, &cloth2tex_eval::score(&p.input.prefilled, &i.fine, &i.panels), val.len());
    }
    s
}

/// Scores of one validation pass.
pub struct Validation {
    /// The best band of [`BANDS`] (by SSIM).
    pub band: u32,
    /// Its scores.
    pub best: Scores,
    /// The scores with [`WHOLE`], to follow how much light the network takes out.
    pub whole: Scores,
}

/// Scores `model` on `val` for every residual-mask band of [`BANDS`],
/// and writes a grid (coarse | completed with the best band | truth) of
/// the first `rows` samples to `grid`.
pub fn epoch(model: &Pix2PixHd, val: &[Pair], rows: usize, grid: &Path) -> Result<Validation> {
    let mut per_band = [Scores::default(); BANDS.len()];
    let mut shown: Vec<(RgbaImage, Vec<RgbaImage>, RgbaImage)> = Vec::new();
    for p in val {
        let i = &p.images;
        // As in use: a set larger than the model's training size is completed at that size.
        let out = model.predict(i.phase1());
        let done: Vec<RgbaImage> = BANDS.iter().map(|&b| apply(&i.coarse, &out, &i.observed, &i.panels, b)).collect();
        for (s, d) in per_band.iter_mut().zip(&done) {
            add(s, &cloth2tex_eval::score(d, &i.fine, &i.panels), val.len());
        }
        if shown.len() < rows {
            shown.push((opaque(&i.coarse), done.iter().map(opaque).collect(), opaque(&i.fine)));
        }
    }
    let best = (0..BANDS.len()).max_by(|&a, &b| per_band[a].ssim.total_cmp(&per_band[b].ssim)).expect("bands");
    let shown: Vec<[RgbaImage; 3]> = shown.into_iter().map(|(c, d, f)| [c, d[best].clone(), f]).collect();
    if let Some(first) = shown.first() {
        let (w, h) = first[0].dimensions();
        let mut out = RgbaImage::from_pixel(3 * w + 16, shown.len() as u32 * (h + 8), Rgba([255, 255, 255, 255]));
        for (r, row) in shown.iter().enumerate() {
            for (c, img) in row.iter().enumerate() {
                imageops::overlay(&mut out, img, (c as u32 * (w + 8)) as i64, (r as u32 * (h + 8)) as i64);
            }
        }
        out.save(grid).with_context(|| format!("{}: cannot write", grid.display()))?;
    }
    let whole = BANDS.iter().position(|&b| b == WHOLE).expect("WHOLE is a band");
    Ok(Validation { band: BANDS[best], best: per_band[best], whole: per_band[whole] })
}

/// One line of `log.csv`.
#[derive(Serialize)]
pub struct Row {
    pub epoch: usize,
    pub lr: f64,
    pub loss_d: f64,
    pub loss_gan: f64,
    pub loss_fm: f64,
    pub loss_l1: f64,
    pub loss_ssim: f64,
    pub val_ssim: f64,
    pub val_psnr: f64,
    pub band: u32,
    pub ns_ssim: f64,
    pub ns_psnr: f64,
    pub seconds: f64,
    pub samples_per_second: f64,
    pub whole_ssim: f64,
    pub whole_psnr: f64,
}

/// The CSV training log.
pub struct Log {
    file: std::fs::File,
    /// The columns of the file's header: a resumed run keeps those of the
    /// log it appends to, so a log begun before a column was added stays whole.
    columns: Vec<String>,
}

const HEADER: &str = "epoch,lr,loss_d,loss_gan,loss_fm,loss_l1,val_ssim,val_psnr,band,ns_ssim,ns_psnr,seconds,samples_per_second,whole_ssim,whole_psnr,loss_ssim";

impl Log {
    /// Opens `path`, appending when resuming.
    pub fn open(path: &Path, append: bool) -> Result<Self> {
        let cannot = || format!("{}: cannot write", path.display());
        // Only the header of the log continued is read, not its rows.
        let header = if append && path.is_file() {
            let mut first = String::new();
            std::io::BufReader::new(std::fs::File::open(path).with_context(cannot)?).read_line(&mut first).with_context(cannot)?;
            Some(first.trim_end().to_owned()).filter(|h| !h.is_empty())
        } else {
            None
        };
        let columns = header.as_deref().unwrap_or(HEADER).split(',').map(str::to_owned).collect();
        let mut file = std::fs::OpenOptions::new().create(true).append(header.is_some()).write(true).truncate(header.is_none()).open(path).with_context(cannot)?;
        if header.is_none() {
            writeln!(file, "{HEADER}")?;
        }
        Ok(Log { file, columns })
    }

    /// Appends a row (a column the row does not have is left empty).
    pub fn row(&mut self, r: &Row) -> Result<()> {
        let v = serde_json::to_value(r)?;
        let line: Vec<String> = self.columns.iter().map(|k| v.get(k).map_or(String::new(), |x| x.to_string())).collect();
        writeln!(self.file, "{}", line.join(","))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(epoch: usize) -> Row {
        let z = 0.0;
        Row { epoch, lr: z, loss_d: z, loss_gan: z, loss_fm: z, loss_l1: 0.5, loss_ssim: 0.25, val_ssim: z, val_psnr: z, band: 4, ns_ssim: z, ns_psnr: z, seconds: z, samples_per_second: z, whole_ssim: z, whole_psnr: z }
    }

    #[test]
    fn a_resumed_log_keeps_its_own_columns() {
        let path = std::env::temp_dir().join(format!("cloth2tex-log-{}.csv", std::process::id()));
        let mut log = Log::open(&path, false).unwrap();
        log.row(&row(1)).unwrap();
        drop(log);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().next(), Some(HEADER));
        assert!(text.lines().nth(1).unwrap().ends_with(",0.25"), "loss_ssim is the last column: {text}");
        // A log begun before `loss_ssim` existed: appended rows follow its header.
        std::fs::write(&path, "epoch,loss_l1,band\n1,0.5,4\n").unwrap();
        Log::open(&path, true).unwrap().row(&row(2)).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "epoch,loss_l1,band\n1,0.5,4\n2,0.5,4\n");
        std::fs::remove_file(&path).unwrap();
    }
}

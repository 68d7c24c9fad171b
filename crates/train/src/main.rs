//! `cargo run -p train -- --data DIR --out RUN_DIR`: trains the Pix2PixHD
//! inpainting generator of cloth2tex on a `cargo xtask gen-data` set with
//! its own GAN loop (two Adam optimisers, LSGAN + feature matching + L1 in
//! the UV panels), scoring a held-out validation split by SSIM/PSNR every
//! epoch. Writes `RUN_DIR/model.safetensors` (the best epoch's generator),
//! `log.csv`, `samples/epoch_NNN.png` (coarse | output | truth) and
//! `checkpoint/` for `--resume`.

mod checkpoint;
mod data;
mod losses;
mod validate;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use clap::Parser;
use cloth2tex_inpaint::network::discriminator::{Discriminator, DiscriminatorConfig};
use cloth2tex_inpaint::network::generator::{Generator, GeneratorConfig};
use cloth2tex_inpaint::network::model::DEFAULT_RESOLUTION;
use cloth2tex_inpaint::Pix2PixHd;
use cloth2tex_mesh::spec::SplitMix64;
use indicatif::{ProgressBar, ProgressStyle};

/// Command-line arguments.
#[derive(Parser)]
#[command(about = "Train cloth2tex's Pix2PixHD inpainting network")]
struct Args {
    /// Training set from `cargo xtask gen-data` (its `manifest.jsonl`).
    #[arg(long)]
    data: PathBuf,
    /// Validation set (e.g. `gen-data --split val`); without it a tenth of `--data` is held out.
    #[arg(long)]
    val: Option<PathBuf>,
    /// Run folder.
    #[arg(long)]
    out: PathBuf,
    /// Epochs in all (1-10000).
    #[arg(long, default_value_t = 10)]
    epochs: usize,
    /// Last epochs over which the learning rate decays linearly to zero.
    #[arg(long, default_value_t = 5)]
    decay_epochs: usize,
    /// Learning rate of both Adam optimisers (finite, > 0).
    #[arg(long, default_value_t = 2e-4)]
    lr: f64,
    /// Weight of the L1 term inside the UV panels (0: pure Pix2PixHD).
    #[arg(long, default_value_t = 10.0)]
    l1: f32,
    /// Weight of the SSIM term inside the UV panels (one minus the
    /// evaluation's SSIM; 0: not computed).
    #[arg(long, default_value_t = 0.0)]
    ssim: f32,
    /// Weight of the feature-matching term.
    #[arg(long, default_value_t = 10.0)]
    feature_matching: f32,
    /// Weight of the adversarial and feature-matching terms together (0:
    /// the discriminator is not run, the generator learns from L1 alone).
    #[arg(long, default_value_t = 1.0)]
    adversarial: f32,
    /// Train a generator without the normal-map input (as models made
    /// before it), for comparison.
    #[arg(long)]
    no_normals: bool,
    /// Train on the coarse textures as Phase I left them, the light baked
    /// in, instead of delit (`cloth2tex_inpaint::delight`), for comparison.
    #[arg(long)]
    keep_light: bool,
    /// Generator: channels of the first layer (1-64; at most 512 at the bottleneck).
    #[arg(long, default_value_t = GeneratorConfig::default().channels)]
    channels: usize,
    /// Generator: downsamplings.
    #[arg(long, default_value_t = GeneratorConfig::default().downsamplings)]
    downsamplings: usize,
    /// Generator: residual blocks.
    #[arg(long, default_value_t = GeneratorConfig::default().blocks)]
    blocks: usize,
    /// Discriminator: channels of the first layer (1-64).
    #[arg(long, default_value_t = 16)]
    d_channels: usize,
    /// Seed of the initialisation, the hold-out split, the order and the flips.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Use only the first N training samples (quick runs).
    #[arg(long)]
    limit: Option<usize>,
    /// Train at this texture side (16-4096): larger samples are scaled
    /// down as they load. The model then completes larger textures at this
    /// size and scales its correction up (a quarter of the work per halving).
    /// A `--val` set is scored at its own size, the way the model is used.
    #[arg(long, value_parser = clap::value_parser!(u32).range(16..=4096))]
    resolution: Option<u32>,
    /// Continue the run in `--out` from its last checkpoint.
    #[arg(long)]
    resume: bool,
    /// Do not train: load this model, pick its residual-mask band on the
    /// validation set and save it as `--out`/model.safetensors (for a
    /// validation set made by a newer Phase I than the training set); with
    /// `--val`, `--data` is not read.
    #[arg(long)]
    select_band: Option<PathBuf>,
    /// Validation samples shown in each epoch's grid.
    #[arg(long, default_value_t = 3)]
    grid: usize,
}

/// The device training runs on: Flex, or wgpu with `--features wgpu`.
fn device() -> Device {
    #[cfg(feature = "wgpu")]
    let d = Device::wgpu(burn::tensor::DeviceKind::DiscreteGpu(0));
    #[cfg(not(feature = "wgpu"))]
    let d = Device::flex();
    d.autodiff()
}

/// Shuffled indices `0..n` for `seed` (Fisher-Yates).
fn shuffled(n: usize, seed: u64) -> Vec<usize> {
    let mut rng = SplitMix64(seed);
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        v.swap(i, rng.next_u64() as usize % (i + 1));
    }
    v
}

fn bar(len: usize, prefix: &str) -> ProgressBar {
    ProgressBar::new(len as u64)
        .with_style(ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})").expect("style").progress_chars("=> "))
        .with_prefix(prefix.to_string())
}

fn main() -> std::process::ExitCode {
    match run(Args::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("error: {}", chain.join(": "));
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<()> {
    let select_band = args.select_band.as_deref().map(Pix2PixHd::load).transpose()?;
    let gconf = match &select_band {
        Some(model) => model.config,
        None => GeneratorConfig { channels: args.channels, downsamplings: args.downsamplings, blocks: args.blocks, normals: !args.no_normals },
    };
    // Whether the network reads delit textures: as the model chosen from was trained, or as asked.
    let delight = select_band.as_ref().map_or(!args.keep_light, |m| m.delight);
    let dconf = DiscriminatorConfig { input: gconf.inputs() + 3, channels: args.d_channels, layers: 3, scales: 2 };
    gconf.check().map_err(anyhow::Error::msg)?;
    let weights = [args.l1, args.ssim, args.feature_matching, args.adversarial];
    if !(args.lr.is_finite() && args.lr > 0.0) || !weights.iter().all(|w| w.is_finite() && *w >= 0.0) {
        bail!("--lr must be a finite number > 0, --l1, --ssim, --feature-matching and --adversarial finite numbers >= 0");
    }
    if !(1..=64).contains(&args.d_channels) || args.epochs > 10_000 {
        bail!("--d-channels must lie in 1-64 and --epochs in 1-10000");
    }
    if args.epochs == 0 || args.decay_epochs > args.epochs {
        bail!("--epochs must be at least 1 and at least --decay-epochs");
    }

    let loading = bar(0, "loading");
    let mut tick = || loading.inc(1);
    let load_train =
        |tick: &mut dyn FnMut()| data::load(&args.data, &gconf, delight, args.resolution, tick).with_context(|| format!("training set {}", args.data.display()));
    let (mut train, val) = match &args.val {
        // Choosing a model's band needs only the validation set.
        Some(v) => {
            // Scored at its own size, as the model will be used (`Pix2PixHd::predict` scales).
            let val = data::load(v, &gconf, delight, None, &mut tick).with_context(|| format!("validation set {}", v.display()))?;
            (if select_band.is_some() { Vec::new() } else { load_train(&mut tick)? }, val)
        }
        None => {
            let all = load_train(&mut tick)?;
            if all.len() < 2 {
                bail!("{}: at least 2 samples are needed to hold one out for validation (or give --val)", args.data.display());
            }
            let order = shuffled(all.len(), args.seed ^ 0x5EED);
            let held: Vec<usize> = order[..all.len().div_ceil(10)].to_vec();
            let (mut kept, mut out) = (Vec::new(), Vec::new());
            for (i, p) in all.into_iter().enumerate() {
                if held.contains(&i) {
                    out.push(p)
                } else {
                    kept.push(p)
                }
            }
            (kept, out)
        }
    };
    if let Some(n) = args.limit {
        train.truncate(n);
    }
    loading.finish_and_clear();
    println!("{} training and {} validation samples", train.len(), val.len());

    std::fs::create_dir_all(args.out.join("samples")).with_context(|| format!("{}: cannot create", args.out.display()))?;
    if let Some(mut model) = select_band {
        let validate::Validation { band, best: scores, .. } = validate::epoch(&model, &val, args.grid, &args.out.join("samples/select_band.png"))?;
        model.band = band;
        model.save(&args.out.join("model.safetensors"))?;
        let ns = validate::baseline(&val);
        println!("band {band}: val SSIM {:.4} PSNR {:.2} dB (ns {:.4} / {:.2})", scores.ssim, scores.psnr, ns.ssim, ns.psnr);
        return Ok(());
    }
    let device = device();
    device.seed(args.seed);
    let mut generator = Generator::new(&gconf, &device);
    let mut discriminator = Discriminator::new(&dconf, &device);
    let adam = AdamConfig::new().with_beta_1(0.5).with_epsilon(1e-8);
    let (mut opt_g, mut opt_d) = (adam.init(), adam.init());
    let mut state = checkpoint::State::default();
    if args.resume {
        let (s, [rg, rd]) = checkpoint::load(&args.out, &mut generator, &mut discriminator)?;
        (opt_g, opt_d) = (opt_g.load_record(rg), opt_d.load_record(rd));
        println!("resuming after epoch {}", s.epochs_done);
        state = s;
    }
    let baseline = validate::baseline(&val);
    let mut log = validate::Log::open(&args.out.join("log.csv"), args.resume)?;

    for epoch in state.epochs_done..args.epochs {
        let remaining = (args.epochs - epoch) as f64;
        let lr = args.lr * (remaining / args.decay_epochs.max(1) as f64).min(1.0);
        let order = shuffled(train.len(), args.seed.wrapping_add(epoch as u64 + 1));
        let mut rng = SplitMix64(args.seed ^ (epoch as u64).wrapping_mul(0xD1B5));
        let progress = bar(order.len(), &format!("epoch {}", epoch + 1));
        let start = Instant::now();
        let mut sums = [0f64; 5];
        for &i in &order {
            let (x, y, m) = train[i].tensors(rng.next_u64() & 1 == 1, &device);
            let fake = generator.forward(x.clone());
            let l1 = losses::masked_l1(fake.clone(), y.clone(), m.clone());
            let mut loss_g = l1.clone() * args.l1;
            let mut terms = [0.0, 0.0, 0.0, l1.clone().into_scalar::<f32>() as f64, 0.0];
            if args.ssim > 0.0 {
                let ssim = losses::ssim_loss(fake.clone(), y.clone(), m);
                terms[4] = ssim.clone().into_scalar::<f32>() as f64;
                loss_g = loss_g + ssim * args.ssim;
            }

            if args.adversarial > 0.0 {
                // Discriminator: real -> 1, generated -> 0.
                let real_out = discriminator.forward(Tensor::cat(vec![x.clone(), y], 1));
                let real_features: Vec<Vec<Tensor<4>>> = real_out.iter().map(|s| s.iter().map(|t| t.clone().detach()).collect()).collect();
                let fake_out = discriminator.forward(Tensor::cat(vec![x.clone(), fake.clone().detach()], 1));
                let loss_d = (losses::lsgan(&real_out, 1.0) + losses::lsgan(&fake_out, 0.0)) * 0.5;
                terms[0] = loss_d.clone().into_scalar::<f32>() as f64;
                let grads = GradientsParams::from_grads(loss_d.backward(), &discriminator);
                discriminator = opt_d.step(lr, discriminator, grads);

                // Generator: fool the updated discriminator and match its features.
                let fake_out = discriminator.forward(Tensor::cat(vec![x, fake], 1));
                let gan = losses::lsgan(&fake_out, 1.0);
                let fm = losses::feature_matching(&fake_out, &real_features);
                terms[1] = gan.clone().into_scalar::<f32>() as f64;
                terms[2] = fm.clone().into_scalar::<f32>() as f64;
                loss_g = loss_g + (gan + fm * args.feature_matching) * args.adversarial;
            }
            let grads = GradientsParams::from_grads(loss_g.backward(), &generator);
            generator = opt_g.step(lr, generator, grads);

            for (s, t) in sums.iter_mut().zip(terms) {
                *s += t;
            }
            progress.inc(1);
            progress.set_message(format!("{:.2} samples/s", progress.position() as f64 / start.elapsed().as_secs_f64()));
        }
        progress.finish();
        let seconds = start.elapsed().as_secs_f64();
        let n = order.len().max(1) as f64;

        let side = train.first().map_or(DEFAULT_RESOLUTION, |p| p.images.fine.width().max(p.images.fine.height()));
        let mut model = Pix2PixHd::new(generator.valid(), gconf, 0, side, Device::flex());
        model.delight = delight;
        let validate::Validation { band, best: scores, whole } =
            validate::epoch(&model, &val, args.grid, &args.out.join(format!("samples/epoch_{:03}.png", epoch + 1)))?;
        model.band = band;
        let best = scores.ssim > state.best_ssim;
        if best {
            state.best_ssim = scores.ssim;
            model.save(&args.out.join("model.safetensors"))?;
        }
        log.row(&validate::Row {
            epoch: epoch + 1,
            lr,
            loss_d: sums[0] / n,
            loss_gan: sums[1] / n,
            loss_fm: sums[2] / n,
            loss_l1: sums[3] / n,
            loss_ssim: sums[4] / n,
            val_ssim: scores.ssim,
            val_psnr: scores.psnr,
            band,
            ns_ssim: baseline.ssim,
            ns_psnr: baseline.psnr,
            seconds,
            samples_per_second: n / seconds,
            whole_ssim: whole.ssim,
            whole_psnr: whole.psnr,
        })?;
        println!(
            "epoch {}: val SSIM {:.4} PSNR {:.2} dB with band {band} (whole {:.4} / {:.2}, ns {:.4} / {:.2}){}, {:.2} samples/s",
            epoch + 1,
            scores.ssim,
            scores.psnr,
            whole.ssim,
            whole.psnr,
            baseline.ssim,
            baseline.psnr,
            if best { ", best so far" } else { "" },
            n / seconds
        );
        state.epochs_done = epoch + 1;
        checkpoint::save(&args.out, &state, &generator, &discriminator, [&opt_g, &opt_d])?;
    }
    println!("model: {} (best validation SSIM {:.4})", args.out.join("model.safetensors").display(), state.best_ssim);
    Ok(())
}

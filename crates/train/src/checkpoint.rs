//! Checkpoints of a run, for `--resume`: both networks (SafeTensors), both
//! optimiser states, and the epoch reached, in `RUN_DIR/checkpoint/`,
//! written to a staging folder and renamed so a crash never leaves half a
//! checkpoint.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use burn::module::Module;
use burn::optim::{ModuleOptimizer, OptimizerRecord};
use burn::store::{ModuleSnapshot, SafetensorsStore};
use serde::{Deserialize, Serialize};

/// Progress saved with a checkpoint.
#[derive(Serialize, Deserialize, Clone, Default)]
pub struct State {
    /// Epochs finished.
    pub epochs_done: usize,
    /// Best validation SSIM so far (its generator is `RUN_DIR/model.safetensors`).
    pub best_ssim: f64,
}

fn folder(run: &Path) -> PathBuf {
    run.join("checkpoint")
}

fn save_module<M: ModuleSnapshot>(m: &M, path: &Path) -> Result<()> {
    let mut store = SafetensorsStore::from_file(path).overwrite(true);
    m.save_into(&mut store).map_err(|e| anyhow!("{}: cannot write ({e:?})", path.display()))
}

fn load_module<M: ModuleSnapshot>(m: &mut M, path: &Path) -> Result<()> {
    let mut store = SafetensorsStore::from_file(path);
    m.load_from(&mut store).map_err(|e| anyhow!("{}: cannot load ({e:?}); was it made with the same network sizes?", path.display()))?;
    Ok(())
}

/// Writes a checkpoint of `generator`, `discriminator` and their optimisers.
pub fn save<G: Module + ModuleSnapshot, D: Module + ModuleSnapshot>(
    run: &Path,
    state: &State,
    generator: &G,
    discriminator: &D,
    optimisers: [&ModuleOptimizer; 2],
) -> Result<()> {
    let staging = run.join("checkpoint.partial");
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging)?;
    save_module(generator, &staging.join("generator.safetensors"))?;
    save_module(discriminator, &staging.join("discriminator.safetensors"))?;
    for (name, o) in ["optim_generator.bin", "optim_discriminator.bin"].iter().zip(optimisers) {
        o.to_record().save(staging.join(name)).map_err(|e| anyhow!("{name}: {e:?}"))?;
    }
    std::fs::write(staging.join("state.json"), serde_json::to_string_pretty(state)?)?;
    let _ = std::fs::remove_dir_all(folder(run));
    std::fs::rename(&staging, folder(run)).context("moving the checkpoint into place")?;
    Ok(())
}

/// Loads the checkpoint of `run` into the networks; returns the state and the optimiser records.
pub fn load<G: ModuleSnapshot, D: ModuleSnapshot>(run: &Path, generator: &mut G, discriminator: &mut D) -> Result<(State, [OptimizerRecord; 2])> {
    let dir = folder(run);
    let text = std::fs::read_to_string(dir.join("state.json")).with_context(|| format!("{}: no checkpoint to resume", dir.display()))?;
    let state: State = serde_json::from_str(&text).with_context(|| format!("{}: bad state.json", dir.display()))?;
    load_module(generator, &dir.join("generator.safetensors"))?;
    load_module(discriminator, &dir.join("discriminator.safetensors"))?;
    let rec = |name: &str| OptimizerRecord::load(dir.join(name)).map_err(|e| anyhow!("{}: {e:?}", dir.join(name).display()));
    Ok((state, [rec("optim_generator.bin")?, rec("optim_discriminator.bin")?]))
}

//! Time stepping: extended position-based dynamics (XPBD) with small
//! substeps and one Gauss-Seidel pass each, in a fixed order, so the same
//! inputs give the same result bit for bit.

use glam::Vec3;
use serde::Serialize;

use crate::cloth::{Cloth, Link};
use crate::collider::Collider;
use crate::self_contact::{separate, Grid};

/// The fabric and its contact with the body.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Material {
    /// Mass per area (kg/m²); a T-shirt's jersey is about 0.15.
    pub density: f32,
    /// Stretch compliance (m/N; 0: inextensible).
    pub stretch_compliance: f32,
    /// Bending compliance (m/N): larger bends more easily.
    pub bend_compliance: f32,
    /// How far the cloth keeps from the body (metres).
    pub thickness: f32,
    /// How near two layers of cloth may come (metres).
    pub self_thickness: f32,
    /// Coulomb friction against the body.
    pub friction: f32,
    /// Fraction of velocity lost per second to the air.
    pub damping: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material { density: 0.15, stretch_compliance: 0.0, bend_compliance: 2e-3, thickness: 0.004, self_thickness: 0.004, friction: 0.4, damping: 1.5 }
    }
}

/// How long and how finely to simulate.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Settings {
    /// One substep (seconds).
    pub dt: f32,
    /// At most this many substeps.
    pub max_steps: usize,
    /// The cloth has settled when all but 1% of its particles move slower than this (m/s)...
    pub settle_speed: f32,
    /// ... for this many substeps in a row.
    pub settle_steps: usize,
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// Simulated seconds over which the rest lengths go from the start
    /// shape's to the pattern's, so a start far from the pattern eases in
    /// instead of snapping.
    pub ramp_seconds: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { dt: 1.0 / 900.0, max_steps: 4500, settle_speed: 0.02, settle_steps: 60, gravity: Vec3::new(0.0, -9.81, 0.0), ramp_seconds: 0.25 }
    }
}

/// How a simulation ended.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Outcome {
    /// Substeps taken.
    pub steps: usize,
    /// Simulated time (seconds).
    pub simulated_seconds: f32,
    /// Whether the cloth came to rest before `max_steps`.
    pub settled: bool,
    /// Whether a position stopped being a number (then the run stopped).
    pub blew_up: bool,
}

/// Substeps between two self-collision passes: at a drape's speeds (under
/// half a metre a second) a particle moves about half a millimetre in one
/// substep, so layers held 4 mm apart cannot pass each other in two.
const SELF_CONTACT_EVERY: usize = 2;

/// Fastest a particle may move (m/s): a guard against a bad start.
const MAX_SPEED: f32 = 10.0;

/// Drapes `cloth` over `collider` until it settles, calling `progress`
/// with (substep, speed of the fastest particles but 1%) every 50 substeps.
pub fn simulate(cloth: &mut Cloth, collider: &Collider, material: &Material, settings: &Settings, progress: &mut dyn FnMut(usize, f32)) -> Outcome {
    let dt = settings.dt;
    // Cells twice the thickness: the 2 x 2 x 2 nearest cover every point within it.
    let mut grid = Grid::new(2.0 * material.self_thickness, cloth.positions.len());
    let neighbour = neighbour_radius(cloth, material.self_thickness);
    let mut previous = cloth.positions.clone();
    let mut calm = 0;
    let mut speeds = Vec::with_capacity(cloth.positions.len());
    let keep = (-material.damping * dt).exp();
    top_down(cloth, settings.gravity);
    let (pattern_edges, pattern_bends) = (cloth.edges.clone(), cloth.bends.clone());
    let (start_edges, start_bends) = (at_start(cloth, &cloth.edges), at_start(cloth, &cloth.bends));
    let ramp_steps = (settings.ramp_seconds / dt).ceil() as usize;
    for step in 0..settings.max_steps {
        if step <= ramp_steps {
            let t = if ramp_steps == 0 { 1.0 } else { step as f32 / ramp_steps as f32 };
            let t = t * t * (3.0 - 2.0 * t);
            blend_rest(&mut cloth.edges, &start_edges, &pattern_edges, t);
            blend_rest(&mut cloth.bends, &start_bends, &pattern_bends, t);
        }
        for i in 0..cloth.positions.len() {
            previous[i] = cloth.positions[i];
            if cloth.inverse_mass[i] > 0.0 {
                let v = (cloth.velocities[i] + settings.gravity * dt) * keep;
                cloth.velocities[i] = v.clamp_length_max(MAX_SPEED);
                cloth.positions[i] += cloth.velocities[i] * dt;
            }
        }
        solve_links(&mut cloth.positions, &cloth.inverse_mass, &cloth.edges, material.stretch_compliance / (dt * dt));
        solve_links(&mut cloth.positions, &cloth.inverse_mass, &cloth.bends, material.bend_compliance / (dt * dt));
        if step % SELF_CONTACT_EVERY == 0 {
            separate(&mut cloth.positions, &cloth.inverse_mass, &cloth.initial, &mut grid, material.self_thickness, neighbour);
        }
        collide(&mut cloth.positions, &previous, &cloth.inverse_mass, collider, material);
        for i in 0..cloth.positions.len() {
            cloth.velocities[i] = (cloth.positions[i] - previous[i]) / dt;
        }
        let fastest = brisk_speed(&cloth.velocities, &mut speeds);
        if !fastest.is_finite() {
            return Outcome { steps: step + 1, simulated_seconds: (step + 1) as f32 * dt, settled: false, blew_up: true };
        }
        calm = if fastest < settings.settle_speed { calm + 1 } else { 0 };
        if step % 50 == 0 {
            progress(step, fastest);
        }
        if calm >= settings.settle_steps {
            return Outcome { steps: step + 1, simulated_seconds: (step + 1) as f32 * dt, settled: true, blew_up: false };
        }
    }
    Outcome { steps: settings.max_steps, simulated_seconds: settings.max_steps as f32 * dt, settled: false, blew_up: false }
}

/// Share of particles whose speed may stay above the settling speed: a
/// few held between two contacts jitter long after the garment is still.
const JITTER_SHARE: f32 = 0.01;

/// The speed that all but the fastest `JITTER_SHARE` of particles stay
/// under (infinite when a velocity stopped being a number).
fn brisk_speed(velocities: &[Vec3], speeds: &mut Vec<f32>) -> f32 {
    speeds.clear();
    speeds.extend(velocities.iter().map(|v| v.length()));
    if speeds.iter().any(|s| !s.is_finite()) {
        return f32::INFINITY;
    }
    if speeds.is_empty() {
        return 0.0;
    }
    let k = ((speeds.len() - 1) as f32 * (1.0 - JITTER_SHARE)) as usize;
    *speeds.select_nth_unstable_by(k, f32::total_cmp).1
}

/// Orders the links from the highest to the lowest (against `gravity`), so
/// one Gauss-Seidel pass carries the weight down from where the garment
/// hangs in a single sweep instead of creeping down a link per substep.
fn top_down(cloth: &mut Cloth, gravity: Vec3) {
    let up = -gravity.normalize_or_zero();
    let x = &cloth.positions;
    let height = |l: &Link| x[l.a as usize].dot(up).max(x[l.b as usize].dot(up));
    cloth.edges.sort_by(|p, q| height(q).total_cmp(&height(p)));
    cloth.bends.sort_by(|p, q| height(q).total_cmp(&height(p)));
}

/// The rest lengths `links` would have if the start shape were at rest.
fn at_start(cloth: &Cloth, links: &[Link]) -> Vec<f32> {
    links.iter().map(|l| cloth.positions[l.a as usize].distance(cloth.positions[l.b as usize])).collect()
}

/// Sets each link's rest length `t` of the way from `start` to `pattern`'s.
fn blend_rest(links: &mut [Link], start: &[f32], pattern: &[Link], t: f32) {
    for ((l, s), p) in links.iter_mut().zip(start).zip(pattern) {
        l.rest = s + (p.rest - s) * t;
    }
}

/// Particles that started nearer than this are neighbours on one layer, not
/// two layers that touch: a little over two edges, and over the thickness.
pub fn neighbour_radius(cloth: &Cloth, thickness: f32) -> f32 {
    let mean = cloth.edges.iter().map(|e| e.rest).sum::<f32>() / cloth.edges.len().max(1) as f32;
    (2.5 * mean).max(2.0 * thickness)
}

/// One XPBD pass over distance constraints with compliance `alpha / dt²`.
fn solve_links(x: &mut [Vec3], w: &[f32], links: &[Link], alpha: f32) {
    for l in links {
        let (a, b) = (l.a as usize, l.b as usize);
        let (wa, wb) = (w[a], w[b]);
        let denom = wa + wb + alpha;
        if denom == 0.0 {
            continue;
        }
        let d = x[a] - x[b];
        let len = d.length();
        if len < 1e-12 {
            continue;
        }
        let n = d / len;
        let lambda = -(len - l.rest) / denom;
        x[a] += n * (lambda * wa);
        x[b] -= n * (lambda * wb);
    }
}

/// Pushes particles out of the body to `thickness` from it, with friction:
/// a particle in contact loses its sliding up to `friction` times its push.
fn collide(x: &mut [Vec3], previous: &[Vec3], w: &[f32], collider: &Collider, m: &Material) {
    for i in 0..x.len() {
        if w[i] == 0.0 {
            continue;
        }
        let (d, g) = collider.distance(x[i]);
        if d >= m.thickness {
            continue;
        }
        let n = g.normalize_or_zero();
        if n == Vec3::ZERO {
            continue;
        }
        let depth = m.thickness - d;
        x[i] += n * depth;
        let moved = x[i] - previous[i];
        let slide = moved - n * moved.dot(n);
        let s = slide.length();
        let hold = m.friction * depth;
        x[i] -= if s <= hold { slide } else { slide * (hold / s) };
    }
}

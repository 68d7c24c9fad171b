//! Studio lights for [`crate::render`]: diffuse (Lambert) shading in linear
//! light by a key and a fill light, each a distant light with soft shadows,
//! plus ambient light. It is the look `data-gen/render_blender.py --look
//! studio` makes with Cycles (sun lamps with an angular size, a uniform world,
//! direct light only), close enough for fast tests: `cargo xtask
//! check-renderers --look studio` states the agreement.

use cloth2tex_mesh::Mesh;
use glam::{Vec2, Vec3};
use serde::Serialize;

use crate::ops::kernels::{raster_hard_bary, BACKGROUND};

/// A distant light.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Light {
    /// Unit vector from the scene toward the light.
    pub toward: Vec3,
    /// Irradiance on a surface facing it, as a share of full white.
    pub strength: f32,
    /// Radius of the shadows' penumbra per metre of occluder distance
    /// (the tangent of the light's angular radius).
    pub softness: f32,
}

/// The lights of a studio render.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StudioLights {
    /// The main light.
    pub key: Light,
    /// The light that lifts the key's shadows.
    pub fill: Light,
    /// Light from every direction (unshadowed).
    pub ambient: f32,
}

impl StudioLights {
    /// The same lights seen from the other side (x and z negated): the
    /// back photo's studio, set up like the front's around its camera.
    pub fn turned(&self) -> StudioLights {
        let turn = |l: Light| Light { toward: Vec3::new(-l.toward.x, l.toward.y, -l.toward.z), ..l };
        StudioLights { key: turn(self.key), fill: turn(self.fill), ambient: self.ambient }
    }
}

/// sRGB value in [0, 1] to linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light to an sRGB value in [0, 1] (clamped).
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Texels a side of a shadow map.
const SHADOW_MAP: usize = 1024;

/// The scene's depth seen from a distant light: an orthographic z-buffer
/// across the light's direction.
pub(crate) struct ShadowMap {
    right: Vec3,
    up: Vec3,
    toward: Vec3,
    origin: Vec2,
    /// Metres per texel.
    texel: f32,
    /// Per texel, the height along `toward` of the surface nearest the light.
    height: Vec<f32>,
}

impl ShadowMap {
    /// The map of `mesh` for a light in direction `toward`.
    pub(crate) fn new(mesh: &Mesh, toward: Vec3) -> ShadowMap {
        let toward = toward.normalize();
        let side = if toward.y.abs() < 0.9 { Vec3::Y } else { Vec3::X };
        let right = side.cross(toward).normalize();
        let up = toward.cross(right);
        let across = |p: Vec3| Vec2::new(p.dot(right), p.dot(up));
        let (lo, hi) = mesh.positions.iter().fold((Vec2::INFINITY, Vec2::NEG_INFINITY), |(lo, hi), &p| (lo.min(across(p)), hi.max(across(p))));
        let texel = (hi - lo).max_element().max(1e-6) / (SHADOW_MAP - 8) as f32;
        let origin = lo - 4.0 * texel;
        let pix: Vec<Vec3> = mesh.positions.iter().map(|&p| ((across(p) - origin) / texel).extend(-p.dot(toward))).collect();
        let (faces, bary) = raster_hard_bary(&pix, &mesh.faces, SHADOW_MAP, SHADOW_MAP);
        let height = (0..SHADOW_MAP * SHADOW_MAP)
            .map(|i| {
                if faces[i] == BACKGROUND {
                    return f32::NEG_INFINITY;
                }
                let f = mesh.faces[faces[i] as usize];
                -(0..3).map(|k| bary[3 * i + k] * pix[f[k] as usize].z).sum::<f32>()
            })
            .collect();
        ShadowMap { right, up, toward, origin, texel, height }
    }

    /// Share of the light that reaches surface point `p`: occluders looked
    /// up over a 5x5 grid within the penumbra the light's `softness` gives
    /// at the nearest occluder's distance (percentage-closer filtering).
    pub(crate) fn lit(&self, p: Vec3, softness: f32) -> f32 {
        let at = (Vec2::new(p.dot(self.right), p.dot(self.up)) - self.origin) / self.texel;
        let h = p.dot(self.toward) + 3.0 * self.texel;
        let lookup = |q: Vec2| {
            let (x, y) = (q.x.floor() as i64, q.y.floor() as i64);
            let n = SHADOW_MAP as i64;
            if x < 0 || y < 0 || x >= n || y >= n {
                return f32::NEG_INFINITY;
            }
            self.height[(y * n + x) as usize]
        };
        let above = lookup(at);
        let gap = if above > h { above - p.dot(self.toward) } else { 0.0 };
        let radius = (softness * gap / self.texel).max(1.0);
        let mut lit = 0;
        for j in -2..=2 {
            for i in -2..=2 {
                if lookup(at + Vec2::new(i as f32, j as f32) * (radius / 2.0)) <= h {
                    lit += 1;
                }
            }
        }
        lit as f32 / 25.0
    }
}

/// Shading of a surface point by `lights`: the light it receives as a
/// share of full white (to multiply the linear albedo by). `normal` faces
/// the camera; `maps` are the key's and the fill's shadow maps (which hold
/// each light's direction, normalised).
pub(crate) fn irradiance(lights: &StudioLights, maps: &[ShadowMap; 2], p: Vec3, normal: Vec3) -> f32 {
    let mut e = lights.ambient;
    for (light, map) in [lights.key, lights.fill].iter().zip(maps) {
        let cos = normal.dot(map.toward);
        if cos > 0.0 {
            e += light.strength * cos * map.lit(p, light.softness);
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A unit square at height z, facing +z.
    fn square(z: f32, half: f32) -> Mesh {
        let positions = vec![Vec3::new(-half, -half, z), Vec3::new(half, -half, z), Vec3::new(half, half, z), Vec3::new(-half, half, z)];
        Mesh { positions, faces: vec![[0, 1, 2], [0, 2, 3]], ..Default::default() }
    }

    #[test]
    fn srgb_round_trips() {
        for i in 0..=255 {
            let c = i as f32 / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-5);
        }
    }

    #[test]
    fn a_plate_shadows_what_lies_below_it_and_nothing_else() {
        let mut mesh = square(0.0, 1.0);
        let plate = square(0.5, 0.3);
        mesh.positions.extend(&plate.positions);
        mesh.faces.extend(plate.faces.iter().map(|f| f.map(|i| i + 4)));
        let map = ShadowMap::new(&mesh, Vec3::Z);
        assert_eq!(map.lit(Vec3::new(0.0, 0.0, 0.0), 0.0), 0.0, "under the plate");
        assert_eq!(map.lit(Vec3::new(0.8, 0.8, 0.0), 0.0), 1.0, "beside the plate");
        assert_eq!(map.lit(Vec3::new(0.0, 0.0, 0.5), 0.0), 1.0, "the plate itself is lit");
        // A soft light gives a penumbra at the plate's edge, not a hard step.
        let edge = map.lit(Vec3::new(0.29, 0.0, 0.0), 0.2);
        assert!(edge > 0.2 && edge < 0.8, "penumbra {edge}");
        // A light from the side throws the shadow sideways.
        let slanted = ShadowMap::new(&mesh, Vec3::new(1.0, 0.0, 1.0).normalize());
        assert!(slanted.lit(Vec3::new(-0.5, 0.0, 0.0), 0.0) < 0.5 && slanted.lit(Vec3::new(0.5, 0.0, 0.0), 0.0) == 1.0);
    }

    #[test]
    fn irradiance_is_ambient_plus_lambert() {
        let mesh = square(0.0, 1.0);
        let lights = StudioLights {
            key: Light { toward: Vec3::new(0.6, 0.0, 0.8), strength: 0.5, softness: 0.0 },
            fill: Light { toward: Vec3::new(-1.0, 0.0, 0.0), strength: 0.3, softness: 0.0 },
            ambient: 0.2,
        };
        let maps = [ShadowMap::new(&mesh, lights.key.toward), ShadowMap::new(&mesh, lights.fill.toward)];
        let e = irradiance(&lights, &maps, Vec3::ZERO, Vec3::Z);
        assert!((e - (0.2 + 0.5 * 0.8)).abs() < 1e-5, "{e}");
        let turned = lights.turned();
        assert_eq!(turned.key.toward, Vec3::new(-0.6, 0.0, -0.8));
    }
}

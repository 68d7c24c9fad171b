//! A garment template: mesh + panels + landmarks + deformation graph +
//! blendshapes, built from a spec or loaded from a user's OBJ.

use std::collections::HashMap;
use std::path::Path;

use glam::{Vec2, Vec3};

use crate::blendshapes::{self, Blendshape};
use crate::graph::{DeformationGraph, DEFAULT_DECIMATION, DEFAULT_K};
use crate::inflate::{lift, poisson_height};
use crate::landmarks::Landmarks;
use crate::mesh::{Mesh, Panel};
use crate::outline::{self, PanelOutline};
use crate::spec::{param, Shape, TemplateSpec};
use crate::triangulate::{triangulate, PanelMesh};
use crate::uv_layout::UvLayout;
use crate::Error;

/// Default vertex budget of a generated template.
pub const DEFAULT_VERTICES: usize = 8000;

/// How to build a template.
#[derive(Clone, Copy, Debug)]
pub struct BuildOptions {
    /// Target vertex count (met within a few percent).
    pub vertices: usize,
    /// Nodes each vertex follows in the deformation graph.
    pub k: usize,
    /// Vertices per deformation-graph node.
    pub decimation: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions { vertices: DEFAULT_VERTICES, k: DEFAULT_K, decimation: DEFAULT_DECIMATION }
    }
}

/// A ready-to-fit garment template.
#[derive(Clone, Debug)]
pub struct Template {
    /// Category or file name.
    pub name: String,
    /// The sewn, inflated mesh.
    pub mesh: Mesh,
    /// The panel of each face.
    pub face_panels: Vec<Panel>,
    /// Landmark vertices per view.
    pub landmarks: Landmarks,
    /// Deformation graph.
    pub graph: DeformationGraph,
    /// Pose blendshapes.
    pub blendshapes: Vec<Blendshape>,
    /// Shape parameters it was built with (empty for loaded OBJs).
    pub shape: Shape,
}

impl Template {
    /// Builds a built-in category at its default shape.
    pub fn builtin(name: &str, opts: &BuildOptions) -> Result<Self, Error> {
        let spec = crate::library::spec(name)?;
        Self::build(&spec, &spec.default_shape(), opts)
    }

    /// Builds a template from a spec and shape.
    pub fn build(spec: &TemplateSpec, shape: &Shape, opts: &BuildOptions) -> Result<Self, Error> {
        if opts.vertices < 200 {
            return Err(Error::Spec(format!("vertex budget {} is too small (at least 200)", opts.vertices)));
        }
        let garment = outline::build(spec, shape)?;
        let area = panel_area(&garment.front) + panel_area(&garment.back);
        let mut h = (2.0 * area / (3f32.sqrt() * opts.vertices as f32)).sqrt();
        let mut panels = mesh_panels(&garment.front, &garment.back, h)?;
        for _ in 0..4 {
            let ratio = sewn_vertex_count(&panels) as f32 / opts.vertices as f32;
            if (ratio - 1.0).abs() < 0.02 {
                break;
            }
            h *= ratio.sqrt();
            panels = mesh_panels(&garment.front, &garment.back, h)?;
        }
        let sewn = sew(&panels, shape)?;
        let Sewn { mesh, face_panels, panel_vertices } = sewn;

        let mut landmarks = Landmarks::default();
        for (panel, outline, verts) in [
            (Panel::Front, &garment.front, &panel_vertices[0]),
            (Panel::Back, &garment.back, &panel_vertices[1]),
        ] {
            for label in spec.view_landmarks(panel) {
                let target = outline.landmarks.get(label).ok_or_else(|| {
                    Error::Spec(format!("{}: the pattern has no landmark `{label}`", spec.name))
                })?;
                let nearest = verts
                    .iter()
                    .copied()
                    .min_by(|&a, &b| {
                        let d = |v: u32| mesh.positions[v as usize].truncate().distance(*target);
                        d(a).total_cmp(&d(b))
                    })
                    .expect("panel has vertices");
                landmarks.view_mut(panel).insert(label.clone(), nearest);
            }
        }
        let sleeve_angle = shape.get("sleeve_angle").copied().unwrap_or(0.0);
        let blendshapes = blendshapes::build(&garment.rig, &mesh.positions, sleeve_angle);
        let graph = DeformationGraph::build(&mesh, opts.decimation, opts.k);
        Ok(Template { name: spec.name.clone(), mesh, face_panels, landmarks, graph, blendshapes, shape: shape.clone() })
    }

    /// Loads a user's template: any OBJ plus a landmark JSON. Each UV island
    /// belongs to the panel its faces mostly look at (+z front, -z back).
    pub fn from_obj(obj: &Path, landmarks: &Path, opts: &BuildOptions) -> Result<Self, Error> {
        let mesh = crate::io::obj::read(obj)?;
        let landmarks = Landmarks::load(landmarks, mesh.vertex_count())?;
        let face_panels = panels_by_island(&mesh);
        let graph = DeformationGraph::build(&mesh, opts.decimation, opts.k);
        let name = obj.file_stem().map_or("template".into(), |s| s.to_string_lossy().into_owned());
        Ok(Template { name, mesh, face_panels, landmarks, graph, blendshapes: Vec::new(), shape: Shape::new() })
    }

    /// The mesh posed with blendshape weights `(name, weight)`.
    pub fn posed(&self, weights: &[(String, f32)]) -> Result<Mesh, Error> {
        let mut mesh = self.mesh.clone();
        for (name, w) in weights {
            let shape = self.blendshapes.iter().find(|b| &b.name == name).ok_or_else(|| {
                let known: Vec<_> = self.blendshapes.iter().map(|b| b.name.as_str()).collect();
                Error::Spec(format!("{}: unknown blendshape `{name}` (known: {})", self.name, known.join(", ")))
            })?;
            mesh = mesh.displaced(&shape.offsets, *w);
        }
        Ok(mesh)
    }
}

/// The panel of each face of a foreign mesh: each UV island belongs to the
/// panel its faces mostly look at (+z front, -z back).
pub fn panels_by_island(mesh: &Mesh) -> Vec<Panel> {
    let (island, count) = crate::topology::uv_islands(mesh);
    let mut facing = vec![0f32; count];
    for (f, &i) in island.iter().enumerate() {
        facing[i] += mesh.face_normal(f).z;
    }
    island.iter().map(|&i| if facing[i] >= 0.0 { Panel::Front } else { Panel::Back }).collect()
}

/// Area of a panel (outer boundary minus holes), by the shoelace formula.
fn panel_area(outline: &PanelOutline) -> f32 {
    let ring_area = |lp: &outline::Loop| {
        let pts: Vec<Vec2> = lp.iter().flat_map(|s| s.sample(0.005)).collect();
        (0..pts.len()).map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()])).sum::<f32>().abs() * 0.5
    };
    ring_area(&outline.boundary) - outline.holes.iter().map(ring_area).sum::<f32>()
}

struct Sewn {
    mesh: Mesh,
    face_panels: Vec<Panel>,
    /// Global vertex indices of each panel's vertices (front, back).
    panel_vertices: [Vec<u32>; 2],
}

/// Meshes both panels with target edge length `h`.
fn mesh_panels(front: &PanelOutline, back: &PanelOutline, h: f32) -> Result<[PanelMesh; 2], Error> {
    Ok([triangulate(front, h)?, triangulate(back, h)?])
}

/// Vertices of the sewn garment: seam vertices count once.
fn sewn_vertex_count(panels: &[PanelMesh; 2]) -> usize {
    let shared = panels[1].on_seam.iter().filter(|s| **s).count();
    panels[0].points.len() + panels[1].points.len() - shared
}

/// Inflates both panels and sews them together along their common seams.
fn sew(panels: &[PanelMesh; 2], shape: &Shape) -> Result<Sewn, Error> {
    let (k, a) = (param(shape, "flatness")?, param(shape, "edge_softness")?);
    let (lo, hi) = panels.iter().flat_map(|p| p.points.iter()).fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), q| (lo.min(*q), hi.max(*q)),
    );
    let layout = UvLayout::fit(lo, hi);

    let mut mesh = Mesh::default();
    let mut face_panels = Vec::new();
    let mut panel_vertices = [Vec::new(), Vec::new()];
    let mut seam_vertex: HashMap<(usize, usize), u32> = HashMap::new();
    for (pi, (panel, pm)) in Panel::BOTH.iter().zip(panels).enumerate() {
        let u = poisson_height(&pm.points, &pm.triangles, &pm.on_seam);
        let sign = if *panel == Panel::Front { 1.0 } else { -1.0 };
        let uv_base = mesh.uvs.len() as u32;
        let mut global = Vec::with_capacity(pm.points.len());
        for (i, q) in pm.points.iter().enumerate() {
            mesh.uvs.push(layout.uv(*panel, *q));
            let key = pm.keys[i].filter(|_| pm.on_seam[i]);
            let existing = key.and_then(|k| seam_vertex.get(&k).copied());
            let v = match existing {
                Some(v) => {
                    if mesh.positions[v as usize].truncate().distance(*q) > 1e-5 {
                        return Err(Error::Mesh("front and back seams do not match".into()));
                    }
                    v
                }
                None => {
                    let z = if pm.on_seam[i] { 0.0 } else { sign * lift(u[i], k, a) };
                    mesh.positions.push(Vec3::new(q.x, q.y, z));
                    let v = (mesh.positions.len() - 1) as u32;
                    if let Some(k) = key {
                        seam_vertex.insert(k, v);
                    }
                    v
                }
            };
            global.push(v);
        }
        check_seams_matched(pm, pi, &seam_vertex)?;
        for t in &pm.triangles {
            let (f, uvf) = (t.map(|i| global[i as usize]), t.map(|i| uv_base + i));
            let (f, uvf) = if *panel == Panel::Front { (f, uvf) } else { ([f[0], f[2], f[1]], [uvf[0], uvf[2], uvf[1]]) };
            mesh.faces.push(f);
            mesh.face_uvs.push(uvf);
            face_panels.push(*panel);
        }
        panel_vertices[pi] = global;
    }
    Ok(Sewn { mesh, face_panels, panel_vertices })
}

/// The back panel must meet every front seam vertex.
fn check_seams_matched(pm: &PanelMesh, panel_index: usize, seams: &HashMap<(usize, usize), u32>) -> Result<(), Error> {
    if panel_index == 1 {
        let back_keys: std::collections::HashSet<_> =
            pm.keys.iter().zip(&pm.on_seam).filter(|(_, s)| **s).filter_map(|(k, _)| *k).collect();
        if seams.keys().any(|k| !back_keys.contains(k)) {
            return Err(Error::Mesh("a front seam has no matching back seam".into()));
        }
    }
    Ok(())
}

//! Binary glTF (.glb) export with UVs, an embedded texture and blendshapes
//! as morph targets, written through the `gltf` crate's JSON model.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;
use gltf::json::{self, validation::Checked::Valid, validation::USize64};

use crate::blendshapes::Blendshape;
use super::Part;
use crate::mesh::Mesh;
use crate::Error;

/// Accumulates the binary chunk and its views/accessors.
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> json::Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    fn accessor(
        &mut self,
        data: &[u8],
        count: usize,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        bounds: Option<(Vec3, Vec3)>,
    ) -> json::Index<json::accessor::Accessor> {
        let target = if component == json::accessor::ComponentType::U32 {
            json::buffer::Target::ElementArrayBuffer
        } else {
            json::buffer::Target::ArrayBuffer
        };
        let view = self.view(data, Some(target));
        self.root.push(json::accessor::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min: bounds.map(|b| json::Value::from(b.0.to_array().to_vec())),
            max: bounds.map(|b| json::Value::from(b.1.to_array().to_vec())),
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn vec3s(&mut self, v: &[Vec3]) -> json::Index<json::accessor::Accessor> {
        let bytes: Vec<u8> = v.iter().flat_map(|p| p.to_array()).flat_map(f32::to_le_bytes).collect();
        let b = crate::mesh::bounds_of(v);
        self.accessor(&bytes, v.len(), json::accessor::ComponentType::F32, json::accessor::Type::Vec3, Some(b))
    }
}

/// The glTF extension of materials that viewers must not light.
pub const UNLIT: &str = "KHR_materials_unlit";

/// Adds `part`'s mesh, material and node to `b`.
fn add_part(b: &mut Builder, part: &Part) -> json::Index<json::Node> {
    let (mesh, blendshapes) = (part.mesh, part.blendshapes);
    // glTF needs one index per vertex: split welded vertices at UV seams.
    let mut corner_of: HashMap<(u32, u32), u32> = HashMap::new();
    let mut source = Vec::new();
    let mut indices = Vec::with_capacity(mesh.face_count() * 3);
    for (f, t) in mesh.faces.iter().zip(&mesh.face_uvs) {
        for k in 0..3 {
            let key = (f[k], t[k]);
            let next = source.len() as u32;
            let id = *corner_of.entry(key).or_insert_with(|| {
                source.push(key);
                next
            });
            indices.push(id);
        }
    }
    let normals = mesh.vertex_normals();
    let gather = |field: &dyn Fn(u32, u32) -> Vec3| source.iter().map(|&(p, t)| field(p, t)).collect::<Vec<_>>();
    let positions = gather(&|p, _| mesh.positions[p as usize]);
    let vnormals = gather(&|p, _| normals[p as usize]);

    let pos = b.vec3s(&positions);
    let nrm = b.vec3s(&vnormals);
    let uv_bytes: Vec<u8> = source
        .iter()
        .flat_map(|&(_, t)| {
            let uv = mesh.uvs[t as usize];
            [uv.x, 1.0 - uv.y]
        })
        .flat_map(f32::to_le_bytes)
        .collect();
    let uv = part.texture_png.map(|_| b.accessor(&uv_bytes, source.len(), json::accessor::ComponentType::F32, json::accessor::Type::Vec2, None));
    let idx_bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    let idx = b.accessor(&idx_bytes, indices.len(), json::accessor::ComponentType::U32, json::accessor::Type::Scalar, None);
    let targets: Vec<json::mesh::MorphTarget> = blendshapes
        .iter()
        .map(|shape| {
            let offsets: Vec<Vec3> = source.iter().map(|&(p, _)| shape.offsets[p as usize]).collect();
            json::mesh::MorphTarget { positions: Some(b.vec3s(&offsets)), normals: None, tangents: None }
        })
        .collect();

    let material = match (part.texture_png, part.colour) {
        (Some(png), _) => Some({
            let view = b.view(png, None);
            let image = b.root.push(json::Image {
                buffer_view: Some(view),
                mime_type: Some(json::image::MimeType("image/png".into())),
                name: Some("texture".into()),
                uri: None,
                extensions: None,
                extras: Default::default(),
            });
            let texture = b.root.push(json::Texture { name: None, sampler: None, source: image, extensions: None, extras: Default::default() });
            let mut m = json::Material { double_sided: true, name: Some(part.name.into()), ..Default::default() };
            m.pbr_metallic_roughness.base_color_texture =
                Some(json::texture::Info { index: texture, tex_coord: 0, extensions: None, extras: Default::default() });
            m.pbr_metallic_roughness.metallic_factor = json::material::StrengthFactor(0.0);
            m.extensions = Some(json::extensions::material::Material { unlit: Some(json::extensions::material::Unlit {}), ..Default::default() });
            if !b.root.extensions_used.iter().any(|e| e == UNLIT) {
                b.root.extensions_used.push(UNLIT.into());
            }
            b.root.push(m)
        }),
        (None, Some(colour)) => Some({
            let mut m = json::Material { name: Some(part.name.into()), ..Default::default() };
            m.pbr_metallic_roughness.base_color_factor = json::material::PbrBaseColorFactor(colour);
            m.pbr_metallic_roughness.metallic_factor = json::material::StrengthFactor(0.0);
            m.pbr_metallic_roughness.roughness_factor = json::material::StrengthFactor(0.8);
            b.root.push(m)
        }),
        (None, None) => None,
    };

    let mut attributes = std::collections::BTreeMap::new();
    attributes.insert(Valid(json::mesh::Semantic::Positions), pos);
    attributes.insert(Valid(json::mesh::Semantic::Normals), nrm);
    if let Some(uv) = uv {
        attributes.insert(Valid(json::mesh::Semantic::TexCoords(0)), uv);
    }
    let names: Vec<&str> = blendshapes.iter().map(|s| s.name.as_str()).collect();
    let extras = serde_json::value::to_raw_value(&serde_json::json!({ "targetNames": names })).ok();
    let gmesh = b.root.push(json::Mesh {
        extensions: None,
        extras: extras.filter(|_| !names.is_empty()),
        name: Some(part.name.into()),
        primitives: vec![json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(idx),
            material,
            mode: Valid(json::mesh::Mode::Triangles),
            targets: (!targets.is_empty()).then_some(targets),
        }],
        weights: (!blendshapes.is_empty()).then(|| vec![0.0; blendshapes.len()]),
    });
    b.root.push(json::Node { mesh: Some(gmesh), name: Some(part.name.into()), ..Default::default() })
}

/// Writes `mesh` as a .glb; `texture_png` (PNG bytes) becomes the base
/// colour texture of an unlit material (`KHR_materials_unlit`: the texture
/// is baked from photos, which already hold the light) and `blendshapes`
/// become named morph targets.
pub fn write(path: &Path, mesh: &Mesh, blendshapes: &[Blendshape], texture_png: Option<&[u8]>) -> Result<(), Error> {
    write_scene(path, &[Part { name: "garment", mesh, blendshapes, texture_png, colour: None }])
}

/// Writes `parts` as the nodes of one scene in a .glb.
pub fn write_scene(path: &Path, parts: &[Part]) -> Result<(), Error> {
    let mut b = Builder { root: json::Root::default(), bin: Vec::new() };
    b.root.asset.generator = Some("cloth2tex".into());
    let nodes: Vec<_> = parts.iter().map(|part| add_part(&mut b, part)).collect();
    let scene = b.root.push(json::Scene { extensions: None, extras: Default::default(), name: None, nodes });
    b.root.scene = Some(scene);
    while !b.bin.len().is_multiple_of(4) {
        b.bin.push(0);
    }
    b.root.push(json::Buffer { byte_length: USize64::from(b.bin.len()), name: None, uri: None, extensions: None, extras: Default::default() });

    let json_text = json::serialize::to_vec(&b.root).map_err(|e| Error::format(path, e.to_string()))?;
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header { magic: *b"glTF", version: 2, length: 0 },
        json: std::borrow::Cow::Owned(json_text),
        bin: Some(std::borrow::Cow::Owned(b.bin)),
    };
    let bytes = glb.to_vec().map_err(|e| Error::format(path, e.to_string()))?;
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

//! USDZ export (for AR Quick Look and USD tools): one USDA layer and its
//! PNG textures in a stored, 64-byte-aligned zip ([`stored_zip`]).
//! Metres, Y up; UVs face-varying as the mesh holds them; a textured part
//! gets an unlit look (the texture lights it through `emissiveColor`,
//! with no diffuse or specular term), as its texture is baked from photos.

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec3;

use super::stored_zip;
use super::Part;
use crate::Error;

/// Writes `parts` as one USDZ package: each part a mesh under the default
/// prim `root`, with its material (blendshapes are not carried).
pub fn write_scene(path: &Path, root: &str, parts: &[Part]) -> Result<(), Error> {
    let layer = usda(root, parts);
    let textures: Vec<(String, &[u8])> = parts.iter().filter_map(|p| p.texture_png.map(|png| (texture_name(p), png))).collect();
    let mut files: Vec<(&str, &[u8])> = vec![("scene.usda", layer.as_bytes())];
    files.extend(textures.iter().map(|(n, b)| (n.as_str(), *b)));
    std::fs::write(path, stored_zip::archive(&files)).map_err(|e| Error::io(path, e))
}

/// The package's file name of `part`'s texture.
fn texture_name(part: &Part) -> String {
    format!("{}.png", part.name)
}

/// The USDA layer of `parts` under the prim `root`.
pub fn usda(root: &str, parts: &[Part]) -> String {
    let mut s = format!("#usda 1.0\n(\n    defaultPrim = \"{root}\"\n    doc = \"cloth2tex\"\n    metersPerUnit = 1\n    upAxis = \"Y\"\n)\n\n");
    let _ = writeln!(s, "def Xform \"{root}\" (\n    kind = \"component\"\n)\n{{");
    for part in parts {
        mesh_prim(&mut s, root, part);
    }
    s + "}\n"
}

/// Appends `part`'s mesh and material prims (inside `/root`).
fn mesh_prim(s: &mut String, root: &str, part: &Part) {
    let (mesh, name) = (part.mesh, part.name);
    let material = format!("/{root}/{name}_material");
    let (lo, hi) = mesh.bounds();
    let _ = writeln!(s, "    def Mesh \"{name}\" (\n        prepend apiSchemas = [\"MaterialBindingAPI\"]\n    )\n    {{");
    let _ = writeln!(s, "        uniform bool doubleSided = 1");
    let _ = writeln!(s, "        float3[] extent = [{}, {}]", vec3(lo), vec3(hi));
    let _ = writeln!(s, "        int[] faceVertexCounts = [{}]", list(mesh.faces.iter().map(|_| "3".to_string())));
    let _ = writeln!(s, "        int[] faceVertexIndices = [{}]", list(mesh.faces.iter().flatten().map(u32::to_string)));
    let _ = writeln!(s, "        rel material:binding = <{material}>");
    let _ = writeln!(s, "        normal3f[] normals = [{}] (\n            interpolation = \"vertex\"\n        )", list(mesh.vertex_normals().into_iter().map(vec3)));
    let _ = writeln!(s, "        point3f[] points = [{}]", list(mesh.positions.iter().copied().map(vec3)));
    if part.texture_png.is_some() {
        let _ = writeln!(s, "        texCoord2f[] primvars:st = [{}] (\n            interpolation = \"faceVarying\"\n        )", list(mesh.uvs.iter().map(|t| format!("({}, {})", t.x, t.y))));
        let _ = writeln!(s, "        int[] primvars:st:indices = [{}]", list(mesh.face_uvs.iter().flatten().map(u32::to_string)));
    }
    let _ = writeln!(s, "        uniform token subdivisionScheme = \"none\"\n    }}\n");
    material_prim(s, &material, part);
}

/// Appends the `UsdPreviewSurface` material at `path` of `part`.
fn material_prim(s: &mut String, path: &str, part: &Part) {
    let name = path.rsplit('/').next().unwrap_or(path);
    let _ = writeln!(s, "    def Material \"{name}\"\n    {{");
    let _ = writeln!(s, "        token outputs:surface.connect = <{path}/surface.outputs:surface>\n");
    let _ = writeln!(s, "        def Shader \"surface\"\n        {{\n            uniform token info:id = \"UsdPreviewSurface\"");
    match part.texture_png {
        Some(_) => {
            // Unlit: the texture is the light that leaves the surface.
            let _ = writeln!(s, "            color3f inputs:diffuseColor = (0, 0, 0)");
            let _ = writeln!(s, "            color3f inputs:emissiveColor.connect = <{path}/texture.outputs:rgb>");
            let _ = writeln!(s, "            color3f inputs:specularColor = (0, 0, 0)");
            let _ = writeln!(s, "            int inputs:useSpecularWorkflow = 1");
        }
        None => {
            let c = part.colour.unwrap_or([0.8, 0.8, 0.8, 1.0]);
            let _ = writeln!(s, "            color3f inputs:diffuseColor = ({}, {}, {})", c[0], c[1], c[2]);
            let _ = writeln!(s, "            float inputs:metallic = 0");
        }
    }
    let _ = writeln!(s, "            float inputs:roughness = {}", if part.texture_png.is_some() { "1" } else { "0.8" });
    let _ = writeln!(s, "            token outputs:surface\n        }}");
    if part.texture_png.is_some() {
        let _ = writeln!(s, "\n        def Shader \"st\"\n        {{\n            uniform token info:id = \"UsdPrimvarReader_float2\"");
        let _ = writeln!(s, "            string inputs:varname = \"st\"\n            float2 outputs:result\n        }}\n");
        let _ = writeln!(s, "        def Shader \"texture\"\n        {{\n            uniform token info:id = \"UsdUVTexture\"");
        let _ = writeln!(s, "            asset inputs:file = @{}@", texture_name(part));
        let _ = writeln!(s, "            token inputs:sourceColorSpace = \"sRGB\"");
        let _ = writeln!(s, "            float2 inputs:st.connect = <{path}/st.outputs:result>");
        let _ = writeln!(s, "            token inputs:wrapS = \"clamp\"\n            token inputs:wrapT = \"clamp\"");
        let _ = writeln!(s, "            float3 outputs:rgb\n        }}");
    }
    let _ = writeln!(s, "    }}");
}

fn vec3(v: Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

fn list(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;
    use glam::Vec2;

    fn quad() -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            faces: vec![[0, 1, 2], [0, 2, 3]],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
            face_uvs: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    /// The layer names every array once, with the counts of the mesh, and
    /// the texture only where there is one.
    #[test]
    fn the_layer_holds_the_mesh_and_its_material() {
        let mesh = quad();
        let png = [1u8, 2, 3];
        let part = Part { name: "garment", mesh: &mesh, blendshapes: &[], texture_png: Some(&png), colour: None };
        let text = usda("garment", std::slice::from_ref(&part));
        assert!(text.contains("defaultPrim = \"garment\""));
        assert!(text.contains("int[] faceVertexIndices = [0, 1, 2, 0, 2, 3]"));
        assert!(text.contains("texCoord2f[] primvars:st = [(0, 0), (1, 0), (1, 1), (0, 1)]"));
        assert!(text.contains("asset inputs:file = @garment.png@"));
        let body = Part { name: "body", mesh: &mesh, blendshapes: &[], texture_png: None, colour: Some([0.5, 0.4, 0.3, 1.0]) };
        let text = usda("tryon", &[body]);
        assert!(!text.contains("primvars:st") && text.contains("inputs:diffuseColor = (0.5, 0.4, 0.3)"));
    }
}

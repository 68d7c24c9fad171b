"""Render a textured garment OBJ front and back with Blender: emission only,
or in a studio when cameras.json has `lights`.

Run inside Blender (3.4 or later), headless:

    blender -b --factory-startup --python-exit-code 1 \
        --python data-gen/render_blender.py -- \
        --obj garment.obj --texture fine.png --cameras cameras.json \
        --out DIR [--samples 1]

Writes DIR/front.png and DIR/back.png: RGBA, 8 bits, alpha = silhouette.
Without `lights`, the texture is shown unlit (the emitted colour is the texel
value). With `lights` (`cloth2tex_synthetic::look`: per view a key and a fill
light, each {toward, strength, softness}, and an ambient level), the texture
is the base colour of a diffuse (Lambert) material, smooth-shaded, lit by two
sun lamps (strength pi * strength, so that a surface facing one receives
`strength` of full white; angular diameter 2 atan(softness), for soft
shadows) and a uniform white world of strength `ambient`, direct light only:
the built-in renderer's `Shading::Studio`.

The cameras reproduce the orthographic projection of `cloth2tex render`
(OBJ coordinates, metres, y up):

    front (on +z, looking down -z): px = W/2 + (x - cx) * S,  py = H/2 - (y - cy) * S
    back  (on -z, looking down +z): px = W/2 - (x - cx) * S,  py = H/2 - (y - cy) * S

Blender's OBJ importer (forward -Z, up Y) maps OBJ (x, y, z) to Blender
(x, -z, y), so the front camera sits on Blender -y looking towards +y and the
back camera on +y looking towards -y; both have Blender +z as "up". An
orthographic camera's ortho_scale spans the larger image side, so
ortho_scale = max(W, H) / S.

With --samples 1 (default) every pixel is sampled once at its centre (pixel
filter 0.01 px), so the alpha is a hard 0/1 silhouette. With --samples N > 1
the pixel filter becomes a 1-pixel box, which antialiases like the built-in
renderer's 3x3 supersampling.

Only Blender's own Python is used (no numpy).
"""

import argparse
import json
import math
import os
import sys
import time

import bpy

# Distance of the cameras from the garment centre (metres) and clip range:
# garments are about 1 m tall, so 10 m is far outside any mesh.
CAMERA_DISTANCE = 10.0
CLIP_END = 100.0


def parse_args():
    """Parse the arguments after Blender's `--` separator."""
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="render_blender.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--obj", required=True, help="garment mesh (OBJ, y up)")
    parser.add_argument("--texture", required=True, help="UV texture image (PNG)")
    parser.add_argument("--cameras", required=True, help="cameras.json of `cloth2tex render`")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--samples", type=int, default=1,
                        help="Cycles samples per pixel (1: one centre sample, >1: box-filtered)")
    return parser.parse_args(argv)


def clear_scene():
    """Remove every object, material and image of the factory scene."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for collection in (bpy.data.meshes, bpy.data.materials, bpy.data.images,
                       bpy.data.cameras, bpy.data.lights):
        for block in list(collection):
            collection.remove(block)


def import_obj(path):
    """Import the OBJ (y up, -z forward: the OBJ convention) and return its mesh objects."""
    before = set(bpy.data.objects)
    if hasattr(bpy.ops.wm, "obj_import"):
        bpy.ops.wm.obj_import(filepath=path, forward_axis="NEGATIVE_Z", up_axis="Y")
    else:  # Blender before 3.2: the legacy Python importer
        bpy.ops.import_scene.obj(filepath=path, axis_forward="-Z", axis_up="Y")
    meshes = [o for o in bpy.data.objects if o not in before and o.type == "MESH"]
    if not meshes:
        raise RuntimeError(f"no mesh imported from {path}")
    return meshes


def emission_material(texture_path):
    """A material that emits the texel colour unchanged (strength 1, no lighting)."""
    image = bpy.data.images.load(texture_path, check_existing=False)
    image.colorspace_settings.name = "sRGB"  # decoded to linear, re-encoded by 'Standard'
    image.alpha_mode = "NONE"  # the texture's alpha (if any) must not tint the colour

    material = bpy.data.materials.new("garment_emission")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    links = material.node_tree.links
    nodes.clear()
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = "Linear"
    tex.extension = "EXTEND"
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 1.0
    output = nodes.new("ShaderNodeOutputMaterial")
    links.new(tex.outputs["Color"], emission.inputs["Color"])
    links.new(emission.outputs["Emission"], output.inputs["Surface"])
    return material


def diffuse_material(texture_path):
    """A Lambert material whose base colour is the texture."""
    material = emission_material(texture_path)
    nodes, links = material.node_tree.nodes, material.node_tree.links
    tex = next(n for n in nodes if n.type == "TEX_IMAGE")
    output = next(n for n in nodes if n.type == "OUTPUT_MATERIAL")
    nodes.remove(next(n for n in nodes if n.type == "EMISSION"))
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Roughness"].default_value = 0.0
    links.new(tex.outputs["Color"], diffuse.inputs["Color"])
    links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
    return material


def blender_vector(v):
    """OBJ/cloth2tex (x, y, z) -> Blender (x, -z, y), as the importer maps points."""
    return (v[0], -v[2], v[1])


def set_lights(scene, lights):
    """Replace the scene's lamps by one view's key and fill suns and set the ambient world."""
    from mathutils import Vector
    for obj in [o for o in scene.collection.objects if o.type == "LIGHT"]:
        bpy.data.objects.remove(obj, do_unlink=True)
    for name in ("key", "fill"):
        light = lights[name]
        data = bpy.data.lights.new(f"sun_{name}", type="SUN")
        data.energy = math.pi * float(light["strength"])
        data.angle = 2.0 * math.atan(float(light["softness"]))
        obj = bpy.data.objects.new(f"sun_{name}", data)
        scene.collection.objects.link(obj)
        # A sun shines along its local -Z: point local +Z toward the light.
        obj.rotation_euler = Vector(blender_vector(light["toward"])).to_track_quat("Z", "Y").to_euler()
    background = scene.world.node_tree.nodes.get("Background")
    background.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    background.inputs["Strength"].default_value = float(lights["ambient"])


def configure_render(scene, width, height, samples):
    """Cycles CPU, emission only, no colour management changes, transparent film."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0
    scene.cycles.diffuse_bounces = 0
    scene.cycles.glossy_bounces = 0
    scene.cycles.transmission_bounces = 0
    scene.cycles.transparent_max_bounces = 0
    scene.cycles.volume_bounces = 0
    scene.cycles.caustics_reflective = False
    scene.cycles.caustics_refractive = False
    scene.cycles.seed = 0
    scene.cycles.use_animated_seed = False
    scene.cycles.pixel_filter_type = "BOX"
    # One sample: at the pixel centre. More: spread over the pixel, like supersampling.
    scene.cycles.filter_width = 0.01 if samples <= 1 else 1.0

    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = 1.0
    scene.render.pixel_aspect_y = 1.0
    scene.render.film_transparent = True
    scene.render.use_motion_blur = False
    scene.render.dither_intensity = 0.0
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.image_settings.color_depth = "8"
    scene.render.image_settings.compression = 15

    scene.display_settings.display_device = "sRGB"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.view_settings.use_curve_mapping = False
    scene.sequencer_colorspace_settings.name = "sRGB"

    # No light from the world: only the emission shader contributes.
    world = scene.world or bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    background = world.node_tree.nodes.get("Background")
    if background is not None:
        background.inputs["Strength"].default_value = 0.0
        background.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)


def make_camera(scene, view, cam):
    """An orthographic camera reproducing `cloth2tex render`'s projection for one view."""
    width, height = int(cam["width"]), int(cam["height"])
    cx, cy = float(cam["centre"][0]), float(cam["centre"][1])
    scale = float(cam["scale"])

    data = bpy.data.cameras.new(f"camera_{view}")
    data.type = "ORTHO"
    data.sensor_fit = "AUTO"  # ortho_scale spans the larger image side
    data.ortho_scale = max(width, height) / scale
    data.shift_x = 0.0
    data.shift_y = 0.0
    data.clip_start = 0.01
    data.clip_end = CLIP_END
    obj = bpy.data.objects.new(f"camera_{view}", data)
    scene.collection.objects.link(obj)

    # OBJ (x, y, z) -> Blender (x, -z, y): OBJ centre (cx, cy) -> Blender (cx, *, cy).
    if view == "front":
        # From Blender -y towards +y: local -Z -> +y, local +Y -> +z, image right = +x.
        obj.location = (cx, -CAMERA_DISTANCE, cy)
        obj.rotation_euler = (math.pi / 2.0, 0.0, 0.0)
    elif view == "back":
        # From Blender +y towards -y: image right = -x.
        obj.location = (cx, CAMERA_DISTANCE, cy)
        obj.rotation_euler = (math.pi / 2.0, 0.0, math.pi)
    else:
        raise ValueError(f"unknown view {view!r}")
    return obj


def main():
    args = parse_args()
    with open(args.cameras, "r", encoding="utf-8") as handle:
        cameras = json.load(handle)

    started = time.time()
    clear_scene()
    scene = bpy.context.scene
    meshes = import_obj(args.obj)
    lights = cameras.get("lights")
    material = diffuse_material(args.texture) if lights else emission_material(args.texture)
    for obj in meshes:
        obj.data.materials.clear()
        obj.data.materials.append(material)
        for polygon in obj.data.polygons:
            polygon.use_smooth = True

    os.makedirs(args.out, exist_ok=True)
    for view in ("front", "back"):
        cam = cameras[view]
        configure_render(scene, int(cam["width"]), int(cam["height"]), max(1, args.samples))
        if lights:
            set_lights(scene, lights[0 if view == "front" else 1])
        scene.camera = make_camera(scene, view, cam)
        scene.render.filepath = os.path.join(args.out, f"{view}.png")
        bpy.ops.render.render(write_still=True)
    print(f"render_blender: wrote {args.out}/front.png and back.png in {time.time() - started:.2f} s")


if __name__ == "__main__":
    main()

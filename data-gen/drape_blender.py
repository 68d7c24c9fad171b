"""Drapes a garment on a body with Blender's cloth modifier, for
`cargo xtask check-drape` to compare with cloth2tex's own simulation.

Usage: blender --background --factory-startup --python drape_blender.py -- DIR

DIR holds what the xtask wrote:
  garment_start.obj  the garment where the simulation starts (y up, metres)
  garment_rest.obj   the same vertices as the flat pattern at its cut size
  body.obj           the body (collision only)
  drape.json         {"pinned": [vertex, ...], "frames": N, "fps": F,
                      "vertex_mass": kg, "cloth_thickness": m,
                      "body_thickness": m, "self_thickness": m,
                      "friction": f, "stiffness": s, "bending": b,
                      "air_damping": d, "quality": q}
It writes DIR/garment_blender.obj: the draped vertices in the same order
(`v` lines only, y up).
"""

import json
import os
import sys

import bpy


def read_obj(path):
    """Vertices (y up) and faces (0-based) of a plain OBJ file."""
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                x, y, z = map(float, parts[1:4])
                verts.append((x, -z, y))  # y up -> Blender's z up
            elif parts[0] == "f":
                faces.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
    return verts, faces


def mesh_object(name, verts, faces):
    """A new object of the mesh (vertex order kept)."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main():
    folder = sys.argv[sys.argv.index("--") + 1]
    with open(os.path.join(folder, "drape.json")) as f:
        cfg = json.load(f)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = cfg["fps"]
    scene.frame_start, scene.frame_end = 1, cfg["frames"]

    body = mesh_object("body", *read_obj(os.path.join(folder, "body.obj")))
    body.modifiers.new("collision", "COLLISION")
    body.collision.thickness_outer = cfg["body_thickness"]
    body.collision.cloth_friction = cfg["friction"]

    start, faces = read_obj(os.path.join(folder, "garment_start.obj"))
    rest, _ = read_obj(os.path.join(folder, "garment_rest.obj"))
    garment = mesh_object("garment", start, faces)
    garment.shape_key_add(name="Basis")
    key = garment.shape_key_add(name="pattern")
    for i, p in enumerate(rest):
        key.data[i].co = p
    key.value = 0.0  # the pattern is only the rest state
    pins = garment.vertex_groups.new(name="pin")
    if cfg["pinned"]:
        pins.add(cfg["pinned"], 1.0, "REPLACE")

    cloth = garment.modifiers.new("cloth", "CLOTH")
    s = cloth.settings
    s.quality = cfg["quality"]
    s.mass = cfg["vertex_mass"]
    s.tension_stiffness = s.compression_stiffness = s.shear_stiffness = cfg["stiffness"]
    s.bending_stiffness = cfg["bending"]
    s.air_damping = cfg["air_damping"]
    s.rest_shape_key = key
    s.vertex_group_mass = "pin"
    s.pin_stiffness = 50.0
    c = cloth.collision_settings
    c.distance_min = cfg["cloth_thickness"]
    c.use_self_collision = True
    c.self_distance_min = cfg["self_thickness"]
    c.collision_quality = 3
    cloth.point_cache.frame_start, cloth.point_cache.frame_end = 1, cfg["frames"]

    # Frame by frame, as the cloth cache needs.
    for frame in range(1, cfg["frames"] + 1):
        scene.frame_set(frame)
        if frame % 10 == 0:
            print(f"frame {frame}/{cfg['frames']}", flush=True)
    evaluated = garment.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    with open(os.path.join(folder, "garment_blender.obj"), "w") as f:
        for v in mesh.vertices:
            x, y, z = v.co
            f.write(f"v {x:.6f} {z:.6f} {-y:.6f}\n")  # back to y up
    evaluated.to_mesh_clear()


main()

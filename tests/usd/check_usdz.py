"""Checks a USDZ package with Pixar's USD (PyPI `usd-core`) and prints
what it read, as JSON: every registered UsdValidation validator's errors
and warnings, and each mesh's counts, UVs and texture.

Usage: check_usdz.py PACKAGE [PNG]: with PNG, each mesh's `texture_matches`
says whether its texture holds the same bytes.
Exit 2 (the test says SKIPPED) where `pxr` cannot be imported.
"""

import hashlib
import json
import sys
import zipfile

try:
    from pxr import Usd, UsdGeom, UsdShade, UsdValidation
except ImportError as e:
    print(f"usd-core is not installed ({e})", file=sys.stderr)
    sys.exit(2)


def problems(stage):
    """(validator count, messages of every error and warning)."""
    validators = UsdValidation.ValidationRegistry().GetOrLoadAllValidators()
    found = UsdValidation.ValidationContext(validators).Validate(stage)
    kinds = (UsdValidation.ValidationErrorType.Error, UsdValidation.ValidationErrorType.Warn)
    return len(validators), [e.GetErrorAsString() for e in found if e.GetType() in kinds]


def texture_of(mesh, package):
    """The file and SHA-256 of the texture bound to `mesh`, if any."""
    material, _ = UsdShade.MaterialBindingAPI(mesh.GetPrim()).ComputeBoundMaterial()
    for prim in Usd.PrimRange(material.GetPrim()):
        shader = UsdShade.Shader(prim)
        if shader and shader.GetIdAttr().Get() == "UsdUVTexture":
            name = shader.GetInput("file").Get().path
            return name, hashlib.sha256(package.read(name)).hexdigest()
    return None, None


def main(path, png=None):
    expected = open(png, "rb").read() if png else None
    stage = Usd.Stage.Open(path)
    count, messages = problems(stage)
    meshes = []
    with zipfile.ZipFile(path) as package:
        stored = all(i.compress_type == zipfile.ZIP_STORED for i in package.infolist())
        for prim in stage.Traverse():
            if not prim.IsA(UsdGeom.Mesh):
                continue
            mesh = UsdGeom.Mesh(prim)
            st = UsdGeom.PrimvarsAPI(prim).GetPrimvar("st")
            uvs = [list(t) for t in st.ComputeFlattened()] if st else []
            texture, sha = texture_of(mesh, package)
            meshes.append({
                "name": prim.GetName(),
                "points": len(mesh.GetPointsAttr().Get()),
                "faces": len(mesh.GetFaceVertexCountsAttr().Get()),
                "normals": len(mesh.GetNormalsAttr().Get() or []),
                "uvs": uvs,
                "texture": texture,
                "texture_sha256": sha,
                "texture_matches": sha is not None and expected is not None and sha == hashlib.sha256(expected).hexdigest(),
            })
    print(json.dumps({
        "validators": count,
        "problems": messages,
        "stored": stored,
        "meters_per_unit": UsdGeom.GetStageMetersPerUnit(stage),
        "up_axis": str(UsdGeom.GetStageUpAxis(stage)),
        "default_prim": stage.GetDefaultPrim().GetName(),
        "meshes": meshes,
    }))


if __name__ == "__main__":
    main(*sys.argv[1:3])

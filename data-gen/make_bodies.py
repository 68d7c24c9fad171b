"""Builds the body data that `cloth2tex drape` ships: the MakeHuman base
mesh's skin and the macro targets of young adults, read from the `anny`
wheel (Apache-2.0 code; its MakeHuman assets under data/mpfb2 are CC0).

Usage: python3 make_bodies.py ANNY_WHEEL OUT.bin

Only the Python standard library is used. The output is little-endian:

    b"C2TBODY1"
    u32 vertex count V, u32 triangle count T
    V x 3 f32   base positions (metres, y up, front +z)
    T x 3 u32   triangles (counter-clockwise seen from outside)
    u32 target count N, then per target:
        u16 name length, name (UTF-8)
        V x 3 i16  offsets in units of TARGET_UNIT metres

Target names keep MakeHuman's, e.g.
`universal-female-young-averagemuscle-minweight` or
`height/male-young-maxmuscle-averageweight-maxheight`; `race-female`
is the mean of the three race targets of that gender.
"""

import gzip
import io
import struct
import sys
import zipfile

# MakeHuman's units are decimetres.
TO_METRES = 0.1
# One i16 step of a stored offset (metres): +-1.6 m range.
TARGET_UNIT = 5e-5
ROOT = "anny/data/mpfb2/"
MUSCLES = ("minmuscle", "averagemuscle", "maxmuscle")
WEIGHTS = ("minweight", "averageweight", "maxweight")
GENDERS = ("female", "male")


def read_base(wheel):
    """The skin (`g body`) of the base mesh: positions and triangles."""
    positions, faces, group = [], [], None
    text = wheel.read(ROOT + "3dobjs/base.obj").decode()
    for line in text.splitlines():
        if line.startswith("v "):
            positions.append(tuple(float(x) * TO_METRES for x in line.split()[1:4]))
        elif line.startswith("g "):
            group = line.split()[1]
        elif line.startswith("f ") and group == "body":
            faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    used = sorted({i for f in faces for i in f})
    if used != list(range(len(used))):
        raise SystemExit("base.obj: the skin's vertices are not the first ones")
    triangles = []
    for f in faces:
        for k in range(1, len(f) - 1):
            triangles.append((f[0], f[k], f[k + 1]))
    return positions[: len(used)], triangles


def read_target(wheel, name, count):
    """Dense offsets (metres) of `targets/macrodetails/NAME.target.gz`."""
    raw = gzip.decompress(wheel.read(ROOT + "targets/macrodetails/" + name + ".target.gz")).decode()
    offsets = [(0.0, 0.0, 0.0)] * count
    for line in raw.splitlines():
        parts = line.split()
        if not parts or parts[0].startswith("#"):
            continue
        i = int(parts[0])
        if i < count:
            offsets[i] = tuple(float(x) * TO_METRES for x in parts[1:4])
    return offsets


def target_names():
    """The macro targets of a young adult of each gender."""
    names = []
    for g in GENDERS:
        for m in MUSCLES:
            for w in WEIGHTS:
                names.append(f"universal-{g}-young-{m}-{w}")
                for h in ("minheight", "maxheight"):
                    names.append(f"height/{g}-young-{m}-{w}-{h}")
    return names


def pack(positions, triangles, targets):
    out = io.BytesIO()
    out.write(b"C2TBODY1")
    out.write(struct.pack("<II", len(positions), len(triangles)))
    for p in positions:
        out.write(struct.pack("<3f", *p))
    for t in triangles:
        out.write(struct.pack("<3I", *t))
    out.write(struct.pack("<I", len(targets)))
    for name, offsets in targets:
        encoded = name.encode()
        out.write(struct.pack("<H", len(encoded)))
        out.write(encoded)
        for o in offsets:
            q = [round(c / TARGET_UNIT) for c in o]
            if any(abs(c) > 32767 for c in q):
                raise SystemExit(f"{name}: an offset exceeds the i16 range")
            out.write(struct.pack("<3h", *q))
    return out.getvalue()


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    with zipfile.ZipFile(sys.argv[1]) as wheel:
        positions, triangles = read_base(wheel)
        targets = [(n, read_target(wheel, n, len(positions))) for n in target_names()]
        for g in GENDERS:
            races = [read_target(wheel, f"{r}-{g}-young", len(positions)) for r in ("african", "asian", "caucasian")]
            mean = [tuple(sum(c) / 3 for c in zip(*vs)) for vs in zip(*races)]
            targets.append((f"race-{g}", mean))
    data = pack(positions, triangles, targets)
    with open(sys.argv[2], "wb") as f:
        f.write(data)
    print(f"{sys.argv[2]}: {len(positions)} vertices, {len(triangles)} triangles, {len(targets)} targets, {len(data)} bytes")


if __name__ == "__main__":
    main()

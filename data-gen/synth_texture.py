"""Synthesise a complete garment texture that follows a UV layout mask.

    python synth_texture.py --uv-mask uv_mask.png --out fine.png --seed S \
        [--family NAME|random] [--size N] [--meta meta.json] [--edges edges.png] \
        [--controlnet MODEL_DIR]

The mask (grey PNG, 255 = texel used by a panel; front panel in the left or
top half, back panel in the right or bottom half, as written by `cloth2tex
render`) is analysed
(canny edges with OpenCV, distance transforms, panel frames) and a procedural
pattern family fills the WHOLE square: panels and the space around them.

Families: solid, stripes, checks, dots, floral, camouflage, gradient, knit,
denim, colour_block, graphic, trims ("random" picks one from the seed).
Same seed + family + size => byte-identical PNG.

--controlnet MODEL_DIR runs a local ControlNet-canny pipeline instead (when
the directory exists and torch/diffusers import); otherwise it says why on
stderr and uses the procedural family.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import cv2
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parent))

from texsynth import FAMILY_NAMES, load_mask, synthesise  # noqa: E402
from texsynth.layout import CANNY_HIGH, CANNY_LOW  # noqa: E402


def parse_args(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--uv-mask", required=True, help="UV layout mask PNG (square)")
    parser.add_argument("--out", required=True, help="output texture PNG (RGB)")
    parser.add_argument("--seed", type=int, required=True, help="seed of every random choice")
    parser.add_argument("--family", default="random", choices=FAMILY_NAMES + ["random"])
    parser.add_argument("--size", type=int, help="texture side in pixels (default: the mask's)")
    parser.add_argument("--meta", help="write {family, seed, palette, params} JSON here")
    parser.add_argument("--edges", help="also write the canny edge map of the mask here")
    parser.add_argument("--controlnet", metavar="MODEL_DIR",
                        help="local ControlNet-canny model directory (optional)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    if args.size is not None and args.size < 16:
        raise SystemExit("--size must be at least 16")
    started = time.perf_counter()
    mask = load_mask(args.uv_mask, args.size)
    texture, meta = synthesise(mask, args.family, args.seed)

    if args.controlnet:
        from texsynth import controlnet
        image, reason = controlnet.generate(args.controlnet, mask, meta, mask.shape[0])
        if image is None:
            print(f"ControlNet skipped: {reason}; using the procedural family", file=sys.stderr)
            meta["controlnet"] = None
        else:
            texture = image

    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(texture, "RGB").save(args.out, format="PNG")
    if args.edges:
        edges = cv2.Canny(mask.astype("uint8") * 255, CANNY_LOW, CANNY_HIGH)
        Image.fromarray(edges, "L").save(args.edges, format="PNG")
    if args.meta:
        with open(args.meta, "w", encoding="utf-8") as handle:
            json.dump(meta, handle, indent=2)
            handle.write("\n")
    elapsed = time.perf_counter() - started
    print(f"synth_texture: {meta['family']} seed {args.seed} -> {args.out} "
          f"({texture.shape[1]}x{texture.shape[0]}, {elapsed:.2f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Brightness inside the garment mask: real catalog photos beside synthetic ones.

    python look_stats.py --catalog ../shared/catalog --data studio=data/test --data flat=data/test-flat

For every photo (front and back), the luminance (Rec. 709, sRGB values) of
the garment pixels, relative to their median, is summarised by its 5th and
95th percentiles, and the shading contrast by the same spread after a blur
of 2% of the garment's size (which keeps shading and large prints and drops
fine prints and noise). Prints one markdown table row per set: medians over
its photos. Catalog photos are `<category>/<id>/{front,back}.jpg` with
`{front,back}_mask.png`; a gen-data set has `{front,back}.jpg` with
`_mask.png` (studio look) or `{front,back}.png` with the mask in alpha (flat).
"""

import argparse
from pathlib import Path

import cv2
import numpy as np


def luminance(rgb):
    """Rec. 709 luma of an sRGB uint8 image, in [0, 1]."""
    return (rgb[..., :3].astype(np.float32) / 255.0) @ np.array([0.2126, 0.7152, 0.0722], np.float32)


def spread(lum, mask):
    """(p5, p95) of `lum` over `mask` relative to the median, raw and blurred."""
    ys, xs = np.nonzero(mask)
    size = max(ys.max() - ys.min(), xs.max() - xs.min()) + 1
    sigma = 0.02 * size
    weight = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), sigma)
    blurred = cv2.GaussianBlur(lum * mask, (0, 0), sigma) / np.maximum(weight, 1e-6)
    out = []
    for image in (lum, blurred):
        values = image[mask]
        median = max(float(np.median(values)), 1e-3)
        out.append((np.percentile(values, 5) / median, np.percentile(values, 95) / median))
    return out


def read(photo, mask_path):
    """(luminance, bool mask) of a photo; the mask from a file or from alpha."""
    image = cv2.cvtColor(cv2.imread(str(photo), cv2.IMREAD_UNCHANGED), cv2.COLOR_BGRA2RGBA if photo.suffix == ".png" else cv2.COLOR_BGR2RGB)
    if mask_path is not None and mask_path.is_file():
        mask = cv2.imread(str(mask_path), cv2.IMREAD_GRAYSCALE) > 127
    else:
        mask = image[..., 3] > 127
    return luminance(image), mask


def photos(root, catalog):
    """(photo, mask) paths of a catalog or a gen-data folder."""
    for folder in sorted(p for p in Path(root).glob("*/*") if p.is_dir() and not p.name.startswith(".")):
        for side in ("front", "back"):
            jpg, png = folder / f"{side}.jpg", folder / f"{side}.png"
            if jpg.is_file():
                yield jpg, folder / f"{side}_mask.png"
            elif png.is_file() and not catalog:
                yield png, None


def summarise(pairs):
    """Medians of the four figures over the photos, and the photo count."""
    rows = [spread(*read(p, m)) for p, m in pairs]
    a = np.array([[r[0][0], r[0][1], r[1][0], r[1][1]] for r in rows])
    return np.median(a, axis=0), len(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--catalog", help="catalog folder (<category>/<id>/...)")
    parser.add_argument("--data", action="append", default=[], help="NAME=DIR of a gen-data set (repeatable)")
    args = parser.parse_args()
    sets = ([("catalog", args.catalog, True)] if args.catalog else []) + [(*d.split("=", 1), False) for d in args.data]
    print("| set | photos | p5 / median | p95 / median | blurred p5 / median | blurred p95 / median |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, root, catalog in sets:
        (lo, hi, blo, bhi), n = summarise(photos(root, catalog))
        print(f"| {name} | {n} | {lo:.2f} | {hi:.2f} | {blo:.2f} | {bhi:.2f} |")


if __name__ == "__main__":
    main()

"""Compare two RGBA renders of the same garment view.

    python compare_renders.py A.png B.png [--max-diff 3] [--min-iou 0.99]

Prints JSON {"mask_iou": ..., "mean_abs_diff_255": ...}:
  mask_iou           IoU of the two silhouettes (mask = alpha > 127);
  mean_abs_diff_255  mean absolute RGB difference inside the intersection of
                     both masks, averaged over the three channels, 0..255 units.
With --max-diff and/or --min-iou it exits 1 when a bound is violated.
"""

import argparse
import json
import sys

import numpy as np
from PIL import Image


def load_rgba(path):
    """An image as an (H, W, 4) uint8 array (opaque when it has no alpha)."""
    with Image.open(path) as image:
        return np.asarray(image.convert("RGBA"))


def compare(a, b):
    """Silhouette IoU and mean abs RGB difference inside both silhouettes."""
    if a.shape != b.shape:
        raise ValueError(f"image sizes differ: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]}")
    mask_a = a[..., 3] > 127
    mask_b = b[..., 3] > 127
    union = np.logical_or(mask_a, mask_b).sum()
    both = np.logical_and(mask_a, mask_b)
    iou = float(both.sum() / union) if union else 1.0
    if both.any():
        diff = np.abs(a[..., :3].astype(np.int32) - b[..., :3].astype(np.int32))
        mad = float(diff[both].mean())
    else:
        mad = float("nan")
    return {"mask_iou": iou, "mean_abs_diff_255": mad}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--max-diff", type=float, help="fail when mean_abs_diff_255 exceeds this")
    parser.add_argument("--min-iou", type=float, help="fail when mask_iou is below this")
    args = parser.parse_args(argv)

    result = compare(load_rgba(args.a), load_rgba(args.b))
    print(json.dumps(result))
    ok = True
    if args.min_iou is not None and not result["mask_iou"] >= args.min_iou:
        ok = False
    if args.max_diff is not None and not result["mean_abs_diff_255"] <= args.max_diff:
        ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

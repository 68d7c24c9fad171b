"""Fits every pair of a batch manifest (the CSV `cloth2tex batch` reads:
columns id, front, back, and optionally category, front_mask, back_mask;
paths relative to the manifest) with a pool of worker processes, writing
each item's folder under OUT.

Usage: python fit_manifest.py MANIFEST.csv OUT [WORKERS]
"""

from __future__ import annotations

import csv
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Dict, List

import cloth2tex


def fit_item(item: Dict[str, str], out: str) -> str:
    """Fits one manifest row into OUT/<id>; returns a one-line result."""
    try:
        garment = cloth2tex.fit(
            item["front"], item["back"], item.get("category") or "auto", front_mask=item.get("front_mask") or None, back_mask=item.get("back_mask") or None
        )
        garment.save(Path(out) / item["id"])
        return f"{item['id']}: IoU {garment.report['iou']}"
    except cloth2tex.InputError as e:
        return f"{item['id']}: refused ({e})"


def main(manifest: str, out: str, workers: int = 2) -> None:
    folder = Path(manifest).parent
    with open(manifest, newline="") as f:
        rows = list(csv.DictReader(f))
    paths = ("front", "back", "front_mask", "back_mask")
    items: List[Dict[str, str]] = [{k: str(folder / v) if k in paths and v else v for k, v in row.items()} for row in rows]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for done in as_completed([pool.submit(fit_item, item, out) for item in items]):
            print(done.result())


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 2)

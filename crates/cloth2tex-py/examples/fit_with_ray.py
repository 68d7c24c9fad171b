"""Fits every pair of a batch manifest with Ray Data on a Ray cluster
(`ray.data.read_csv(...).map(...)`), writing each item's folder under OUT.
The manifest is `cloth2tex batch`'s CSV: id, front, back, and optionally
category, front_mask, back_mask, with paths relative to the manifest.

Usage: python fit_with_ray.py MANIFEST.csv OUT [ADDRESS]
(ADDRESS: a running cluster's, e.g. `auto`; none: a local one.)
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Dict, List, Optional

import ray

import cloth2tex


def fitter(folder: str, out: str) -> Any:
    """The function Ray maps over the manifest's rows."""

    def fit_row(row: Dict[str, Any]) -> Dict[str, Any]:
        def path(key: str) -> Optional[str]:
            value = row.get(key)
            return str(Path(folder) / str(value)) if value else None

        try:
            front, back = path("front"), path("back")
            if front is None or back is None:
                raise cloth2tex.InputError(f"{row['id']}: no front or back photo")
            garment = cloth2tex.fit(front, back, str(row.get("category") or "auto"), front_mask=path("front_mask"), back_mask=path("back_mask"))
            garment.save(Path(out) / str(row["id"]))
            return {"id": row["id"], "iou": min(garment.report["iou"]), "error": ""}
        except cloth2tex.InputError as e:
            return {"id": row["id"], "iou": 0.0, "error": str(e)}

    return fit_row


def main(manifest: str, out: str, address: Optional[str] = None) -> List[Dict[str, Any]]:
    ray.init(address=address)
    folder = str(Path(manifest).resolve().parent)
    rows = ray.data.read_csv(manifest).map(fitter(folder, out)).take_all()
    for row in sorted(rows, key=lambda r: str(r["id"])):
        print(f"{row['id']}: " + (row["error"] or f"IoU {row['iou']:.3f}"))
    return rows


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)

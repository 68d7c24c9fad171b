"""Garment texture synthesis following a UV layout (see synth_texture.py)."""

import numpy as np

from .families import FAMILIES, FAMILY_NAMES, Context
from .layout import Layout, load_mask
from .palette import Palette

__all__ = ["FAMILIES", "FAMILY_NAMES", "Layout", "load_mask", "synthesise", "synthesise_float"]


def synthesise_float(mask, family="random", seed=0):
    """(texture float32 (N, N, 3) in 0..255 before quantisation, meta dict, Layout).

    mask: bool (N, N) UV layout (True = texel used by a panel);
    family: one of FAMILY_NAMES or "random" (picked from the seed).
    """
    rng = np.random.default_rng(seed)
    if family == "random":
        family = FAMILY_NAMES[int(rng.integers(len(FAMILY_NAMES)))]
    if family not in FAMILIES:
        raise ValueError(f"unknown family {family!r}; choose from {', '.join(FAMILY_NAMES)} or random")
    layout = Layout(mask)
    ctx = Context(layout, rng, Palette(rng))
    rgb, params = FAMILIES[family](ctx)
    rgb = np.asarray(rgb, np.float32)
    meta = {"family": family, "seed": int(seed), "size": layout.size,
            "palette": ctx.palette.meta(), "params": jsonable(params)}
    return rgb, meta, layout


def synthesise(mask, family="random", seed=0):
    """The texture as uint8 (N, N, 3) plus its meta dict (JSON-ready)."""
    rgb, meta, _ = synthesise_float(mask, family, seed)
    if rgb.shape != mask.shape + (3,):
        raise AssertionError(f"family {meta['family']} returned shape {rgb.shape}")
    if not np.isfinite(rgb).all():
        raise AssertionError(f"family {meta['family']} produced non-finite values")
    return np.clip(np.rint(rgb), 0, 255).astype(np.uint8), meta


def jsonable(value):
    """Convert numpy scalars/arrays (recursively) to plain Python for json.dump."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return round(value, 4)
    return value

"""The procedural pattern families.

Each family is a function `family(ctx) -> (rgb, params)`: rgb is a float32
(N, N, 3) array in 0..255 covering the WHOLE square (patterns are functions
of the panel frames of `Layout`, so they extend past the outlines), params a
JSON-ready dict of the random choices made. All randomness comes from
`ctx.rng`; all colours from `ctx.palette`.

Sizes are written in pixels at a 1024 x 1024 texture and scaled with
`layout.px`.
"""

import math

import cv2
import numpy as np

from . import graphics
from .noise import cell_table, coverage, fbm, lerp, lookup, periodic_bands, value_noise
from .palette import CAMO_SETS


class Context:
    """What a family needs: the layout, the seeded generator and the palette."""

    def __init__(self, layout, rng, palette):
        self.layout = layout
        self.rng = rng
        self.palette = palette

    def choice(self, options, p=None):
        """One of `options` (a list), optionally weighted by p."""
        return options[int(self.rng.choice(len(options), p=p))]

    def uniform(self, low, high):
        return float(self.rng.uniform(low, high))

    def base(self, options):
        """Run a randomly chosen family from `options` (for composite families)."""
        name = self.choice(options)
        rgb, params = FAMILIES[name](self)
        return rgb, {"family": name, **params}


def _full(layout, colour):
    """A constant (N, N, 3) image."""
    return np.broadcast_to(np.asarray(colour, np.float32), (layout.size, layout.size, 3)).copy()


def _threshold_coverage(field, threshold):
    """Antialiased coverage of {field > threshold} using the field's gradient."""
    gy, gx = np.gradient(field)
    grad = np.sqrt(gx * gx + gy * gy) + 1e-6
    return coverage((field - threshold) / grad)


# ---------------------------------------------------------------- solid

def solid(ctx):
    """One garment colour."""
    colour = ctx.palette.pick()
    return _full(ctx.layout, colour), {}


# -------------------------------------------------------------- stripes

def stripes(ctx):
    """Periodic stripes at any angle, with a repeat of 2 to 6 bands of varying widths."""
    L = ctx.layout
    orientation = ctx.choice(["horizontal", "vertical", "diagonal", "any"], p=[0.5, 0.25, 0.15, 0.1])
    angle = {"horizontal": 90.0, "vertical": 0.0,
             "diagonal": ctx.choice([45.0, 135.0]), "any": ctx.uniform(0.0, 180.0)}[orientation]
    n_bands = int(ctx.rng.integers(2, 7))
    colours = ctx.palette.ground_and_accents(int(ctx.rng.integers(1, 3)))
    ground, accents = colours[0], colours[1:]
    widths, values = [], []
    for i in range(n_bands):
        if i % 2 == 0:
            widths.append(ctx.uniform(8.0, 60.0))
            values.append(ground)
        else:
            widths.append(ctx.uniform(3.0, 40.0))
            values.append(accents[(i // 2) % len(accents)])
    widths = [max(1.0, L.px(w)) for w in widths]
    theta = math.radians(angle)
    c, s = math.cos(theta), math.sin(theta)
    p = L.local_x * c + L.local_y * s + ctx.uniform(0.0, sum(widths))
    rgb = periodic_bands(p, widths, values, 0.5 * (abs(c) + abs(s)))
    return rgb, {"orientation": orientation, "angle_deg": angle, "widths_px": widths}


# --------------------------------------------------------------- checks

def checks(ctx):
    """Gingham (two-tone checks with half-tone crossings) or tartan (woven sett)."""
    L = ctx.layout
    kind = ctx.choice(["gingham", "tartan"])
    if kind == "gingham":
        ground = ctx.palette.pick("light", "neutral")
        colour = ctx.palette.pick(exclude=("light",))
        square = max(1.5, L.px(ctx.uniform(6.0, 40.0)))
        phase = ctx.uniform(0.0, 2.0 * square)
        wy = periodic_bands(L.local_y + phase, [square, square], [[0.0], [1.0]], 0.5)
        wx = periodic_bands(L.local_x + phase, [square, square], [[0.0], [1.0]], 0.5)
        rgb = lerp(ground, colour, 0.5 * (wx + wy))
        return rgb, {"kind": kind, "square_px": square}

    # Tartan: a symmetric sett of coloured stripes, the same across warp and weft;
    # each crossing shows the warp or the weft colour following a 2/2 twill.
    n_colours = int(ctx.rng.integers(2, 5))
    colours = ctx.palette.ground_and_accents(n_colours - 1)
    n_stripes = int(ctx.rng.integers(3, 7))
    half_widths = [ctx.uniform(2.0, 40.0) for _ in range(n_stripes)]
    half_colours = [colours[int(ctx.rng.integers(len(colours)))] for _ in range(n_stripes)]
    half_colours[0] = colours[0]
    widths = half_widths + half_widths[::-1]
    values = half_colours + half_colours[::-1]
    widths = [max(1.0, L.px(w)) for w in widths]
    phase = ctx.uniform(0.0, sum(widths))
    weft = periodic_bands(L.local_y + phase, widths, values, 0.5)
    warp = periodic_bands(L.local_x + phase, widths, values, 0.5)
    twill_period = max(2.5, L.px(6.0))
    twill = 0.5 + 0.3 * np.sin(2.0 * np.pi * (L.x + L.y) / twill_period)
    rgb = lerp(weft, warp, twill)
    return rgb, {"kind": kind, "sett_px": widths}


# ----------------------------------------------------------------- dots

def dots(ctx):
    """Polka dots on a square or staggered grid, or scattered with varying size."""
    L = ctx.layout
    arrangement = ctx.choice(["grid", "staggered", "scatter"])
    ground, dot, second = ctx.palette.ground_and_accents(2)
    two_colour = arrangement == "scatter" and ctx.rng.random() < 0.5
    cell = max(4.0, L.px(ctx.uniform(14.0, 70.0)))
    radius = ctx.uniform(0.12, 0.3) * cell
    u = L.local_x / cell + ctx.uniform(0.0, 1.0)
    v = L.local_y / cell + ctx.uniform(0.0, 1.0)
    iy = np.floor(v)
    if arrangement == "staggered":
        u = u + 0.5 * np.mod(iy, 2.0)
    ix = np.floor(u)
    jitter = np.zeros(u.shape + (2,), np.float32)
    scale = np.ones(u.shape, np.float32)
    if arrangement == "scatter":
        table = cell_table(ctx.rng, channels=4)
        t = lookup(table, iy, ix)
        jitter = (t[..., :2] - 0.5) * 0.3  # centres stay within +-0.15 cells
        scale = 0.6 + 0.4 * t[..., 2]
    fu = u - ix - 0.5 - jitter[..., 0]
    fv = v - iy - 0.5 - jitter[..., 1]
    dist = np.sqrt(fu * fu + fv * fv) * cell
    cov = coverage(radius * scale - dist)
    dot_colour = _full(L, dot)
    if two_colour:
        dot_colour = np.where((t[..., 3] < 0.5)[..., None], dot, second).astype(np.float32)
    rgb = lerp(_full(L, ground), dot_colour, cov)
    return rgb, {"arrangement": arrangement, "cell_px": cell, "radius_px": radius,
                 "two_colour": bool(two_colour)}


# --------------------------------------------------------------- floral

def floral(ctx):
    """Scattered flowers (polar petal shapes) or organic noise blobs."""
    L = ctx.layout
    kind = ctx.choice(["flowers", "blobs"])
    if kind == "blobs":
        colours = ctx.palette.ground_and_accents(int(ctx.rng.integers(2, 4)))
        rgb = _full(L, colours[0])
        cells = ctx.uniform(5.0, 14.0)
        for colour in colours[1:]:
            field = fbm(L.size, ctx.rng, cells, octaves=3, persistence=0.45)
            rgb = lerp(rgb, colour, _threshold_coverage(field, ctx.uniform(0.4, 1.0)))
        return rgb, {"kind": kind, "cells": cells}

    ground, *petals = ctx.palette.ground_and_accents(3)
    centre_colour = ctx.palette.pick("bright") if ctx.rng.random() < 0.5 else ctx.palette.pick("light")
    cell = max(8.0, L.px(ctx.uniform(40.0, 140.0)))
    density = ctx.uniform(0.6, 1.0)
    u = L.local_x / cell + ctx.uniform(0.0, 1.0)
    v = L.local_y / cell + ctx.uniform(0.0, 1.0)
    iy, ix = np.floor(v), np.floor(u)
    t = lookup(cell_table(ctx.rng, channels=7), iy, ix)
    fu = (u - ix - 0.5 - (t[..., 0] - 0.5) * 0.3) * cell
    fv = (v - iy - 0.5 - (t[..., 1] - 0.5) * 0.3) * cell
    r0 = (0.18 + 0.12 * t[..., 2]) * cell  # outer petal radius, <= 0.3 cells
    n_petals = np.choose((t[..., 3] * 3).astype(np.int64).clip(0, 2), [5.0, 6.0, 8.0])
    phi = t[..., 4] * 2.0 * np.pi
    present = t[..., 6] < density
    dist = np.sqrt(fu * fu + fv * fv)
    theta = np.arctan2(fv, fu)
    petal_r = r0 * (0.55 + 0.45 * np.abs(np.cos(0.5 * n_petals * theta + phi)))
    petal_cov = coverage(petal_r - dist) * present
    centre_cov = coverage(0.22 * r0 - dist) * present
    petal_colour = np.where((t[..., 5] < 0.5)[..., None], petals[0], petals[1]).astype(np.float32)
    background = _full(L, ground) + 6.0 * fbm(L.size, ctx.rng, 6.0, octaves=3)[..., None]
    rgb = lerp(background, petal_colour, petal_cov)
    rgb = lerp(rgb, centre_colour, centre_cov)
    return rgb, {"kind": kind, "cell_px": cell, "density": density}


# ----------------------------------------------------------- camouflage

def camouflage(ctx):
    """Layered thresholded noise in a camouflage colour set (smooth, digital or streaked)."""
    L = ctx.layout
    set_name = ctx.choice(list(CAMO_SETS))
    style = ctx.choice(["woodland", "digital", "streaks"], p=[0.5, 0.3, 0.2])
    names = CAMO_SETS[set_name]
    colours = [ctx.palette.named(n) for n in names]
    cells = ctx.uniform(4.0, 10.0)
    block = max(1, int(round(L.px(ctx.uniform(4.0, 10.0)))))
    rgb = _full(L, colours[0])
    for colour in colours[1:]:
        threshold = ctx.uniform(0.2, 0.7)
        if style == "digital":
            small_size = -(-L.size // block)
            field = fbm(small_size, ctx.rng, cells, octaves=3)
            mask = cv2.resize((field > threshold).astype(np.uint8), (small_size * block,) * 2,
                              interpolation=cv2.INTER_NEAREST)[:L.size, :L.size]
            cov = mask.astype(np.float32)
        else:
            anisotropy = 2.5 if style == "streaks" else 1.0
            field = fbm(L.size, ctx.rng, cells, octaves=4, persistence=0.5, anisotropy=anisotropy)
            cov = _threshold_coverage(field, threshold)
        rgb = lerp(rgb, colour, cov)
    return rgb, {"set": set_name, "style": style, "cells": cells, "block_px": block}


# ------------------------------------------------------------- gradient

def gradient(ctx):
    """Ombre / dip-dye: a 2 or 3 colour gradient aligned to the panels."""
    L = ctx.layout
    direction = ctx.choice(["vertical", "horizontal", "diagonal", "radial"], p=[0.5, 0.15, 0.15, 0.2])
    n_stops = int(ctx.rng.integers(2, 4))
    colours = ctx.palette.ground_and_accents(n_stops - 1)
    if direction == "vertical":
        t = L.rel_y
    elif direction == "horizontal":
        t = 0.5 * (L.rel_x + 1.0)
    elif direction == "diagonal":
        t = 0.5 * (0.5 * (L.rel_x + 1.0) + L.rel_y)
    else:
        centre_y = ctx.uniform(0.2, 0.5)
        t = np.sqrt(L.rel_x ** 2 + ((L.rel_y - centre_y) * L.panel_height / L.half_width) ** 2) / 1.2
    t = np.clip(t, 0.0, 1.0)
    if ctx.rng.random() < 0.5:
        t = 1.0 - t
    t = t * t * (3.0 - 2.0 * t)  # smoothstep: dyed look, no hard ends
    positions = np.linspace(0.0, 1.0, n_stops)
    rgb = np.empty((L.size, L.size, 3), np.float32)
    for c in range(3):
        rgb[..., c] = np.interp(t, positions, [col[c] for col in colours])
    rgb += 3.0 * fbm(L.size, ctx.rng, 20.0, octaves=3)[..., None]  # dye unevenness
    rgb += ctx.rng.uniform(-0.5, 0.5, size=(L.size, L.size, 1)).astype(np.float32)  # dither
    return rgb, {"direction": direction, "stops": n_stops}


# ----------------------------------------------------------------- knit

def _stockinette(a, b):
    """Brightness of a knit 'V' stitch at cell coordinates a, b in [0, 1) (b down)."""
    s = np.abs(a - 0.5) * 2.0  # 0 at the stitch centre line, 1 at its sides
    leg_centre = 0.25 + 0.5 * (1.0 - b)  # the V opens upwards
    strand = np.clip(1.0 - ((s - leg_centre) / 0.45) ** 2, 0.0, 1.0)
    ends = np.sqrt(np.clip(np.sin(np.pi * b), 0.0, 1.0))
    return strand * (0.4 + 0.6 * ends)


def _purl(a, b):
    """Brightness of a purl bump (horizontal arc) at cell coordinates a, b."""
    arc = b - 0.5 - 0.15 * np.cos(2.0 * np.pi * a)
    return np.clip(1.0 - (arc / 0.32) ** 2, 0.0, 1.0)


def knit(ctx):
    """Knitted fabric: V stitches (stockinette), k2p2 rib, heather yarn, knitted stripes."""
    L = ctx.layout
    kind = ctx.choice(["stockinette", "rib", "heather", "striped"])
    yarn = ctx.palette.pick()
    stitch_w = max(3.0, L.px(ctx.uniform(6.0, 14.0)))
    stitch_h = stitch_w * ctx.uniform(0.75, 0.95)
    u = L.local_x / stitch_w
    v = L.local_y / stitch_h
    ix, iy = np.floor(u), np.floor(v)
    a, b = u - ix, v - iy
    shade = _stockinette(a, b)
    if kind == "rib":
        purl_col = np.mod(ix, 4.0) >= 2.0
        shade = np.where(purl_col, 0.8 * _purl(a, b), shade)
    per_stitch = lookup(cell_table(ctx.rng), iy, ix)[..., 0] - 0.5
    fibre = value_noise(L.size, ctx.rng, L.size / max(2.0, 0.4 * stitch_w))
    brightness = 0.62 + 0.38 * shade + 0.05 * per_stitch + 0.03 * fibre
    colour = _full(L, yarn)
    params = {"kind": kind, "stitch_px": [stitch_w, stitch_h]}
    if kind == "heather":
        # Melange yarn: flecks of the yarn colour blended towards a neutral.
        neutral = ctx.palette.pick("neutral")
        second = lerp(yarn, neutral, ctx.uniform(0.25, 0.5))
        fleck = value_noise(L.size, ctx.rng, L.size / max(2.0, 0.5 * stitch_w)) > 0.7
        colour = np.where(fleck[..., None], second, colour).astype(np.float32)
    elif kind == "striped":
        accent = ctx.palette.ground_and_accents(1)[1]
        rows = [int(ctx.rng.integers(2, 8)), int(ctx.rng.integers(1, 5))]
        stripe = np.mod(iy, rows[0] + rows[1]) >= rows[0]
        colour = np.where(stripe[..., None], accent, colour).astype(np.float32)
        params["stripe_rows"] = rows
    return colour * brightness[..., None], params


# ---------------------------------------------------------------- denim

# Warp (indigo) shades, dark rinses being the most common.
DENIM_WARPS = ["raw_indigo", "dark_denim", "mid_denim", "stone_wash", "light_wash",
               "bleached_denim", "black_denim"]
DENIM_WEIGHTS = [0.2, 0.25, 0.2, 0.15, 0.1, 0.03, 0.07]

def denim(ctx):
    """Right-hand 3/1 twill: indigo warp, pale weft, slubby yarn, uneven wash."""
    L = ctx.layout
    warp_name = ctx.choice(DENIM_WARPS, p=DENIM_WEIGHTS)
    warp = ctx.palette.named(warp_name)
    weft = ctx.palette.pick("light", "neutral")
    weft = lerp(weft, warp, 0.55)  # the weft is mostly hidden under the warp floats
    period = max(2.5, L.px(ctx.uniform(3.0, 6.0)))
    angle = math.radians(ctx.uniform(60.0, 70.0))
    # Twill lines rise to the right; p varies across them.
    p = L.x * math.sin(angle) + L.y * math.cos(angle)
    warp_weight = periodic_bands(p, [0.75 * period, 0.25 * period], [[1.0], [0.0]],
                                 0.5 * (math.sin(angle) + math.cos(angle)))
    rgb = lerp(_full(L, weft), warp, warp_weight)
    # Slub: each warp thread (column) varies slowly along its length.
    slub = value_noise(L.size, ctx.rng, L.size / max(1.5, period), anisotropy=0.02 * period)
    grain = value_noise(L.size, ctx.rng, L.size / 2.0)  # fibre-level irregularity
    rgb *= (1.0 + 0.06 * slub + 0.03 * grain)[..., None]
    # Wash: low-frequency fading towards a lighter blue.
    wash_strength = ctx.uniform(0.0, 0.35)
    wash = np.clip(0.5 + 0.5 * fbm(L.size, ctx.rng, 4.0, octaves=3), 0.0, 1.0)
    light = ctx.palette.named("bleached_denim")
    rgb = lerp(rgb, light, wash_strength * wash * wash)
    return rgb, {"warp": warp_name, "twill_period_px": period, "wash": wash_strength}


# --------------------------------------------------------- colour_block

def colour_block(ctx):
    """Colour blocking by garment region: sleeves, yoke, side split or chest band."""
    L = ctx.layout
    sleeve_mask = L.sleeves()
    has_sleeves = bool(sleeve_mask.any())
    options = ["yoke", "split", "band"] + (["sleeves", "sleeves_yoke"] if has_sleeves else [])
    arrangement = ctx.choice(options)
    colours = ctx.palette.ground_and_accents(2)
    body, first, second = colours
    if ctx.rng.random() < 0.25:  # a patterned main block
        rgb, base = ctx.base(["stripes", "checks", "dots", "knit", "denim"])
    else:
        rgb, base = _full(L, body), {"family": "solid"}

    yoke_y = ctx.uniform(0.15, 0.3) * L.panel_height
    if has_sleeves:
        # Soften the per-texel sleeve mask by about a pixel (antialiasing), then
        # continue it outside the panels from the nearest panel texel.
        sleeves = cv2.GaussianBlur(sleeve_mask.astype(np.float32), (0, 0), 0.7)
        sleeves = L.extend(np.where(L.mask, sleeves, 0.0).astype(np.float32))
    if arrangement == "yoke":
        rgb = lerp(rgb, first, coverage(yoke_y - L.local_y))
    elif arrangement == "split":
        rgb = lerp(rgb, first, coverage(L.wrap_x))  # the same body side on front and back
    elif arrangement == "band":
        top = ctx.uniform(0.2, 0.45)
        height = ctx.uniform(0.08, 0.25)
        band = coverage(L.local_y - top * L.panel_height) * coverage((top + height) * L.panel_height - L.local_y)
        rgb = lerp(rgb, first, band)
    elif arrangement == "sleeves":
        rgb = lerp(rgb, first, sleeves)
    else:  # sleeves_yoke
        rgb = lerp(rgb, first, sleeves)
        rgb = lerp(rgb, second, coverage(yoke_y - L.local_y) * (1.0 - sleeves))
    return rgb, {"arrangement": arrangement, "base": base}


# -------------------------------------------------------------- graphic

def graphic(ctx):
    """A print (text, emblem, shapes) on the chest of the front or the upper back."""
    if ctx.rng.random() < 0.6:
        rgb, _ = solid(ctx)
        base = {"family": "solid"}
    else:
        rgb, base = ctx.base(["knit", "gradient", "denim", "stripes"])
    rgb, prints = graphics.add_prints(ctx, rgb)
    return rgb, {"base": base, "prints": prints}


# ---------------------------------------------------------------- trims

TRIM_WIDTHS_PX = {"collar": (10.0, 26.0), "cuff": (12.0, 30.0),
                  "hem": (14.0, 40.0), "waistband": (24.0, 50.0)}


def trims(ctx):
    """A base family plus contrast bands along cuffs, hems, collars or the waistband."""
    L = ctx.layout
    rgb, base = ctx.base([n for n in FAMILY_NAMES if n != "trims"])
    classes = L.edge_classes()
    available = [k for k in ("collar", "waistband", "cuff", "hem") if classes[k].any()]
    wanted = {"collar": 0.85, "waistband": 0.85, "cuff": 0.7, "hem": 0.6}
    chosen = [k for k in available if ctx.rng.random() < wanted[k]]
    if available and not chosen:
        chosen = [ctx.choice(available)]
    colour = ctx.palette.pick()
    tip_colour = ctx.palette.pick(avoid=ctx.palette.used)
    tipping = ctx.rng.random() < 0.4
    band_alpha = np.zeros((L.size, L.size), np.float32)
    band_rgb = _full(L, colour)
    params = {"base": base, "bands": {}, "tipping": bool(tipping)}
    for kind in chosen:
        width = L.px(ctx.uniform(*TRIM_WIDTHS_PX[kind]))
        dist = L.distance_to(classes[kind])
        band_alpha = np.maximum(band_alpha, coverage(width - dist))
        if tipping:
            offset = ctx.uniform(0.35, 0.65) * width
            thick = max(1.0, ctx.uniform(0.1, 0.2) * width)
            tip = coverage(dist - offset) * coverage(offset + thick - dist)
            band_rgb = lerp(band_rgb, tip_colour, tip)
        params["bands"][kind] = width
    band_alpha *= L.mask
    # Outside the panels the bands continue as their nearest panel texel.
    band_alpha = L.extend(band_alpha)
    band_rgb = L.extend(band_rgb)
    return lerp(rgb, band_rgb, band_alpha), params


FAMILIES = {
    "solid": solid,
    "stripes": stripes,
    "checks": checks,
    "dots": dots,
    "floral": floral,
    "camouflage": camouflage,
    "gradient": gradient,
    "knit": knit,
    "denim": denim,
    "colour_block": colour_block,
    "graphic": graphic,
    "trims": trims,
}
FAMILY_NAMES = list(FAMILIES)

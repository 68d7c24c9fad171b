"""Printed graphics: text, emblems and simple shapes placed on a garment panel.

Prints are drawn with OpenCV (antialiased) into a premultiplied RGBA canvas,
one element at a time, then composited onto the texture inside the panel
mask only (a print never crosses an outline).
"""

import math

import cv2
import numpy as np

from .noise import fbm

WORDS = ["SUMMER", "NORTH", "TRAIL", "ATHLETIC", "CLUB", "WAVES", "COAST", "EST 1987",
         "MOUNTAIN", "SURF", "CITY", "CAMPUS", "RUN", "TEAM", "WILD", "OCEAN", "SUNSET",
         "VARSITY", "DESERT", "ROAD TRIP", "GOOD VIBES", "NO 7", "23", "ORIGINAL",
         "HELLO", "BASIC", "STUDIO", "PARK", "RIVER", "VINTAGE", "LOCAL", "DREAM"]
FONTS = [cv2.FONT_HERSHEY_SIMPLEX, cv2.FONT_HERSHEY_DUPLEX, cv2.FONT_HERSHEY_COMPLEX,
         cv2.FONT_HERSHEY_TRIPLEX, cv2.FONT_HERSHEY_SCRIPT_SIMPLEX, cv2.FONT_HERSHEY_PLAIN]

# Where a print goes: panel, centre (rel_x, rel_y) and width as a fraction of the panel.
PLACEMENTS = {
    "front_chest": [("front", 0.0, (0.25, 0.38), (0.35, 0.6))],
    "front_left_chest": [("front", 0.35, (0.2, 0.26), (0.12, 0.2))],
    "back": [("back", 0.0, (0.22, 0.35), (0.4, 0.7))],
    "front_and_back": [("front", 0.0, (0.25, 0.38), (0.3, 0.5)),
                       ("back", 0.0, (0.22, 0.35), (0.4, 0.65))],
}


class Canvas:
    """A premultiplied RGBA drawing surface of height h and width w."""

    def __init__(self, h, w):
        self.h, self.w = h, w
        self.rgb = np.zeros((h, w, 3), np.float32)
        self.alpha = np.zeros((h, w), np.float32)

    def draw(self, colour, paint):
        """Composite one element: `paint(layer)` draws in 255 on a blank uint8 layer."""
        layer = np.zeros((self.h, self.w), np.uint8)
        paint(layer)
        a = layer.astype(np.float32) / 255.0
        self.rgb = self.rgb * (1.0 - a[..., None]) + np.asarray(colour, np.float32) * a[..., None]
        self.alpha = self.alpha * (1.0 - a) + a


def _fit_text(text, font, width, height):
    """Font scale and thickness so that `text` fills about `width` x `height`."""
    (tw, th), _ = cv2.getTextSize(text, font, 1.0, 2)
    scale = min(width / max(tw, 1), height / max(th, 1))
    thickness = max(1, int(round(scale * 2.0)))
    return scale, thickness


def _put_text(layer, text, font, cx, cy, width, height):
    """Draw `text` centred on (cx, cy), fitted into width x height (pixels)."""
    scale, thickness = _fit_text(text, font, width, height)
    (tw, th), _ = cv2.getTextSize(text, font, scale, thickness)
    origin = (int(round(cx - tw / 2)), int(round(cy + th / 2)))
    cv2.putText(layer, text, origin, font, scale, 255, thickness, cv2.LINE_AA)


def _star(cx, cy, r_out, r_in, points=5, rotation=-math.pi / 2):
    """Vertices of a star polygon (int32, for cv2.fillPoly)."""
    vertices = []
    for i in range(2 * points):
        r = r_out if i % 2 == 0 else r_in
        t = rotation + i * math.pi / points
        vertices.append((cx + r * math.cos(t), cy + r * math.sin(t)))
    return np.round(np.asarray(vertices)).astype(np.int32)


def _design(ctx, canvas, colours):
    """Draw one randomly chosen design filling the canvas; returns its description."""
    rng = ctx.rng
    h, w = canvas.h, canvas.w
    kind = ctx.choice(["text", "emblem", "sunset", "mountain", "star_text"])
    font = FONTS[int(rng.integers(len(FONTS)))]
    word = WORDS[int(rng.integers(len(WORDS)))]
    c1, c2 = colours
    if kind == "text":
        if rng.random() < 0.5:
            second = WORDS[int(rng.integers(len(WORDS)))]
            canvas.draw(c1, lambda l: _put_text(l, word, font, w / 2, h * 0.3, w * 0.95, h * 0.4))
            canvas.draw(c2, lambda l: _put_text(l, second, font, w / 2, h * 0.72, w * 0.8, h * 0.3))
            word = f"{word} / {second}"
        else:
            canvas.draw(c1, lambda l: _put_text(l, word, font, w / 2, h / 2, w * 0.95, h * 0.6))
    elif kind == "emblem":
        r = int(min(w, h) * 0.47)
        ring = max(1, r // 10)
        canvas.draw(c1, lambda l: cv2.circle(l, (w // 2, h // 2), r - ring, 255, ring, cv2.LINE_AA))
        canvas.draw(c2, lambda l: cv2.circle(l, (w // 2, h // 2), int(r * 0.72), 255, -1, cv2.LINE_AA))
        canvas.draw(c1, lambda l: _put_text(l, word, font, w / 2, h / 2, r * 1.2, r * 0.5))
    elif kind == "sunset":
        r = int(min(w, h * 2) * 0.42)
        cy = int(h * 0.8)
        canvas.draw(c1, lambda l: cv2.ellipse(l, (w // 2, cy), (r, r), 0, 180, 360, 255, -1, cv2.LINE_AA))
        n = int(rng.integers(3, 6))
        for i in range(n):
            y = int(cy - r * (i + 0.5) / (n + 1))
            canvas.draw(c2, lambda l, y=y: cv2.line(l, (0, y), (w, y), 255, max(1, r // 25), cv2.LINE_AA))
    elif kind == "mountain":
        peaks = np.asarray([[0, h - 1], [int(w * 0.3), int(h * 0.25)], [int(w * 0.5), int(h * 0.55)],
                            [int(w * 0.72), int(h * 0.1)], [w - 1, h - 1]], np.int32)
        canvas.draw(c1, lambda l: cv2.fillPoly(l, [peaks], 255, cv2.LINE_AA))
        snow = np.asarray([[int(w * 0.62), int(h * 0.3)], [int(w * 0.72), int(h * 0.1)],
                           [int(w * 0.82), int(h * 0.3)]], np.int32)
        canvas.draw(c2, lambda l: cv2.fillPoly(l, [snow], 255, cv2.LINE_AA))
    else:  # star_text
        r = min(w, h) * 0.3
        star = _star(w * 0.5, h * 0.32, r, r * 0.45)
        canvas.draw(c2, lambda l: cv2.fillPoly(l, [star], 255, cv2.LINE_AA))
        canvas.draw(c1, lambda l: _put_text(l, word, font, w / 2, h * 0.8, w * 0.9, h * 0.3))
    return {"design": kind, "text": word, "font": int(font)}


def add_prints(ctx, rgb):
    """Composite one or two prints onto `rgb`; returns (rgb, list of print descriptions)."""
    L = ctx.layout
    placement = ctx.choice(list(PLACEMENTS), p=[0.45, 0.15, 0.2, 0.2])
    described = []
    mask = L.mask.astype(np.float32)
    for panel_name, rel_x, rel_y_range, width_range in PLACEMENTS[placement]:
        panel = L.panels[panel_name]
        side = ctx.choice([-1.0, 1.0])
        cx = panel.cx + side * rel_x * 0.5 * panel.width
        cy = panel.y0 + ctx.uniform(*rel_y_range) * panel.height
        w = max(8, int(ctx.uniform(*width_range) * panel.width))
        h = max(8, int(w * ctx.uniform(0.5, 1.0)))
        # Print colours contrast with the fabric under the print.
        y_a, y_b = max(0, int(cy - h / 2)), min(L.size, int(cy + h / 2) + 1)
        x_a, x_b = max(0, int(cx - w / 2)), min(L.size, int(cx + w / 2) + 1)
        under = rgb[y_a:y_b, x_a:x_b].reshape(-1, 3).mean(axis=0)
        colours = ctx.palette.contrasting(under, 2)
        canvas = Canvas(h, w)
        info = _design(ctx, canvas, colours)
        if ctx.rng.random() < 0.3:  # distressed / vintage print
            cracks = fbm(max(h, w), ctx.rng, 12.0, octaves=3)[:h, :w] > -0.9
            canvas.rgb *= cracks[..., None]
            canvas.alpha *= cracks
            info["distressed"] = True
        x0, y0 = int(round(cx - w / 2)), int(round(cy - h / 2))
        # Clip the canvas to the image.
        sx0, sy0 = max(0, -x0), max(0, -y0)
        dx0, dy0 = max(0, x0), max(0, y0)
        dx1, dy1 = min(L.size, x0 + w), min(L.size, y0 + h)
        if dx1 <= dx0 or dy1 <= dy0:
            continue
        region = (slice(dy0, dy1), slice(dx0, dx1))
        crop = (slice(sy0, sy0 + dy1 - dy0), slice(sx0, sx0 + dx1 - dx0))
        a = canvas.alpha[crop] * mask[region]
        premult = canvas.rgb[crop] * mask[region][..., None]
        rgb[region] = rgb[region] * (1.0 - a[..., None]) + premult
        info.update({"panel": panel_name, "box_px": [dx0, dy0, dx1, dy1]})
        described.append(info)
    return rgb, {"placement": placement, "prints": described}

"""Analysis of a UV layout mask: the geometry the pattern families follow.

Conventions (those of cloth2tex): the texture is square; the FRONT panel lies
in the left half and the BACK panel in the right half, or (for short, wide
panels) the FRONT in the top half and the BACK in the bottom half: the empty
centre line between them tells which. Image row 0 is the top of the garment
(v = 1). Mask value 255 = texel used by a panel.

Each half of the image gets a panel frame: local_x = x - (panel centre x) and
local_y = y - (panel top), in pixels, defined for EVERY pixel of that half.
Patterns written as functions of (local_x, local_y) are therefore aligned to
the panels (the same garment height on front and back) and extend naturally
beyond the panel outlines, which keeps bilinear sampling at the borders clean.
Region-dependent layers (trims, prints) are extended outwards instead with
`Layout.extend`, which copies each outside pixel from its nearest panel texel.
"""

from dataclasses import dataclass

import cv2
import numpy as np

# Canny thresholds on a 0/255 binary mask: any pair below 255 finds the outline.
CANNY_LOW, CANNY_HIGH = 100, 200


@dataclass
class Panel:
    """Bounding box of one panel's mask pixels (x1, y1 exclusive)."""

    name: str
    x0: int
    x1: int
    y0: int
    y1: int

    @property
    def cx(self):
        return 0.5 * (self.x0 + self.x1)

    @property
    def width(self):
        return max(1, self.x1 - self.x0)

    @property
    def height(self):
        return max(1, self.y1 - self.y0)


class Layout:
    """Everything derived from the mask that the families need."""

    def __init__(self, mask):
        mask = np.asarray(mask).astype(bool)
        if mask.ndim != 2 or mask.shape[0] != mask.shape[1]:
            raise ValueError(f"UV mask must be square, got {mask.shape}")
        if not mask.any():
            raise ValueError("UV mask is empty (no texel > 127)")
        self.size = n = mask.shape[0]
        self.mask = mask
        self.mask_u8 = mask.astype(np.uint8) * 255
        self.unit = n / 1024.0  # pattern sizes are given in pixels at 1024
        self.edges = cv2.Canny(self.mask_u8, CANNY_LOW, CANNY_HIGH)

        # Panel frames, one per image half.
        half = n // 2
        ys, xs = np.mgrid[0:n, 0:n].astype(np.float32)
        self.x, self.y = xs, ys
        self.stacked = is_stacked(mask)
        self.is_back = (ys if self.stacked else xs) >= half
        self.panels = {
            "front": _panel_box("front", mask, ~self.is_back),
            "back": _panel_box("back", mask, self.is_back),
        }
        front, back = self.panels["front"], self.panels["back"]
        self.local_x = np.where(self.is_back, xs - back.cx, xs - front.cx).astype(np.float32)
        self.local_y = np.where(self.is_back, ys - back.y0, ys - front.y0).astype(np.float32)
        # Panel-relative coordinates: rel_x in about [-1, 1], rel_y in [0, 1] on the panel.
        self.half_width = np.where(self.is_back, 0.5 * back.width, 0.5 * front.width).astype(np.float32)
        self.panel_height = np.where(self.is_back, back.height, front.height).astype(np.float32)
        # Around-the-body x: the back panel is laid out as seen from behind, so
        # the wearer's side that is image-left on the front is image-right on the
        # back. wrap_x has the same sign on the same body side of both panels.
        self.wrap_x = np.where(self.is_back, -self.local_x, self.local_x).astype(np.float32)
        self.rel_x = self.local_x / self.half_width
        self.rel_y = self.local_y / self.panel_height

        # Distance (pixels) from each panel texel to the outside, 0 outside.
        self.inside_dist = cv2.distanceTransform(self.mask_u8, cv2.DIST_L2, 5)
        # For every pixel, the flat index of its nearest panel texel.
        outside = (~mask).astype(np.uint8)
        _, labels = cv2.distanceTransformWithLabels(outside, cv2.DIST_L2, 5,
                                                    labelType=cv2.DIST_LABEL_PIXEL)
        zero = ~outside.astype(bool)
        index_of_label = np.zeros(int(labels.max()) + 1, np.int64)
        index_of_label[labels[zero]] = np.flatnonzero(zero)
        self.nearest = index_of_label[labels.ravel()]

        # Outward unit normals of the outline (valid near the edges).
        sigma = max(1.5, 4.0 * self.unit)
        smooth = cv2.GaussianBlur(mask.astype(np.float32), (0, 0), sigma)
        gx = cv2.Sobel(smooth, cv2.CV_32F, 1, 0, ksize=3)
        gy = cv2.Sobel(smooth, cv2.CV_32F, 0, 1, ksize=3)
        norm = np.sqrt(gx * gx + gy * gy) + 1e-8
        self.normal_x, self.normal_y = -gx / norm, -gy / norm  # image y points down

        self._edge_classes = None

    def px(self, size_at_1024):
        """A length given in pixels at 1024 x 1024, scaled to this texture size."""
        return float(size_at_1024) * self.unit

    def extend(self, array):
        """Copy each outside pixel's value from its nearest panel texel."""
        flat = array.reshape(self.size * self.size, -1)
        return flat[self.nearest].reshape(array.shape)

    def edge_classes(self):
        """Canny edge pixels split into garment parts: collar, hem, cuff, waistband.

        Rules, per panel (rel_x in [-1, 1] across the panel, rel_y in [0, 1]
        from its top, normals pointing out of the panel, image y down):
          hem:       normal pointing down, in the lower 40% of the panel;
          cuff:      not hem, far from the centre line, normal pointing outward
                     and clearly downward (sleeve ends);
          collar:    edges bordering a concavity of the panel (outside its
                     convex hull) that crosses the centre line in the top 30%:
                     the neckline, or a hood's face opening;
          waistband: when NEITHER panel has such a neckline (skirts, trousers),
                     the upward-facing edges of the top 15%.
        Returns a dict name -> bool array (N, N).
        """
        if self._edge_classes is not None:
            return self._edge_classes
        e = self.edges > 0
        nx, ny = self.normal_x, self.normal_y
        rx, ry = self.rel_x, self.rel_y
        hem = e & (ny > 0.7) & (ry > 0.6)
        cuff = e & ~hem & (np.abs(rx) > 0.55) & (nx * np.sign(rx) > 0.3) & (ny > 0.4)
        collar = np.zeros_like(e)
        necks = {name: self._neck_region(panel, self._half(name))
                 for name, panel in self.panels.items()}
        for name, neck in necks.items():
            if neck.any():
                grown = cv2.dilate(neck.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
                collar |= e & self._half(name) & grown
        waistband = np.zeros_like(e)
        if not any(neck.any() for neck in necks.values()):
            waistband = e & (ny < -0.7) & (ry < 0.15)
        collar &= ~hem
        cuff &= ~collar
        self._edge_classes = {"collar": collar, "hem": hem, "cuff": cuff, "waistband": waistband}
        return self._edge_classes

    def _half(self, panel_name):
        """Bool array of the image half holding a panel."""
        return self.is_back if panel_name == "back" else ~self.is_back

    def _neck_region(self, panel, half):
        """The concavities (hull minus mask) of a panel that cross its centre line near the top."""
        m = (self.mask & half).astype(np.uint8)
        contours, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        if not contours:
            return np.zeros_like(self.mask)
        hull = np.zeros_like(m)
        for contour in contours:
            cv2.fillPoly(hull, [cv2.convexHull(contour)], 1)
        concave = ((hull > 0) & ~self.mask).astype(np.uint8)
        count, labels, stats, centroids = cv2.connectedComponentsWithStats(concave, connectivity=8)
        neck = np.zeros_like(self.mask)
        centre = int(round(panel.cx))
        top_rows = slice(panel.y0, panel.y0 + max(1, int(0.3 * panel.height)))
        min_area = (0.01 * panel.width) ** 2
        for i in set(np.unique(labels[top_rows, centre]).tolist()) - {0}:
            rel_y = (centroids[i][1] - panel.y0) / panel.height
            if stats[i, cv2.CC_STAT_AREA] >= min_area and rel_y < 0.3:  # not a crotch gap
                neck |= labels == i
        return neck

    def distance_to(self, edge_pixels):
        """Euclidean distance (pixels) from every pixel to the given edge pixels."""
        if not edge_pixels.any():
            return np.full((self.size, self.size), np.inf, np.float32)
        src = np.where(edge_pixels, 0, 255).astype(np.uint8)
        return cv2.distanceTransform(src, cv2.DIST_L2, 5)

    def sleeves(self):
        """Bool array of the sleeve texels (empty when no panel has sleeves).

        Per panel, the armpit row is the first row (top 70%) where the mask
        splits into three or more runs: sleeve, torso, sleeve. Above it, texels
        farther from the centre line than the torso's half width at the armpit
        are sleeve. From the armpit down to the last row where a sleeve is a
        separate run, the runs off the centre line are sleeve, and where a
        sleeve touches the torso, the torso keeps its last separated extent on
        that side; rows below the torso (sleeve tips) are all sleeve. Panels
        without an armpit row (skirts, trousers) have none.
        """
        out = np.zeros_like(self.mask)
        for panel in self.panels.values():
            centre = int(round(panel.cx))
            rows = {}
            for y in range(panel.y0, panel.y1):
                runs = [(a + panel.x0, b + panel.x0) for a, b in _runs(self.mask[y, panel.x0:panel.x1])]
                torso = next(((a, b) for a, b in runs if a <= centre < b), None)
                rows[y] = (runs, torso)
            armpit = next((y for y in range(panel.y0, panel.y0 + int(0.7 * panel.height))
                           if len(rows[y][0]) >= 3 and rows[y][1] is not None), None)
            if armpit is None:
                continue
            # Rows with a sleeve apart from the torso, or (sleeve tips hanging
            # below the hem) with texels but no torso at all.
            separated = [y for y in range(armpit, panel.y1)
                         if (rows[y][1] is not None and len(rows[y][0]) >= 2)
                         or (rows[y][1] is None and rows[y][0])]
            last = max(separated)
            left, right = rows[armpit][1]  # torso extent, updated per side while separated
            xs = np.arange(panel.x0, panel.x1)
            for y in range(panel.y0, last + 1):
                runs, torso = rows[y]
                line = self.mask[y, panel.x0:panel.x1]
                if y < armpit:
                    out[y, panel.x0:panel.x1] = line & ((xs < left) | (xs >= right))
                    continue
                if torso is None:  # below the torso: only sleeves remain
                    out[y, panel.x0:panel.x1] = line
                    continue
                if any(b <= torso[0] for a, b in runs):
                    left = torso[0]
                if any(a >= torso[1] for a, b in runs):
                    right = torso[1]
                out[y, panel.x0:panel.x1] = line & ((xs < left) | (xs >= right))
        return out


def _runs(line):
    """(start, end) of each run of True values in a 1-D bool array (end exclusive)."""
    padded = np.concatenate([[False], line, [False]]).astype(np.int8)
    change = np.flatnonzero(np.diff(padded))
    return list(zip(change[0::2].tolist(), change[1::2].tolist()))


def is_stacked(mask):
    """True when the panels lie one above the other: the centre rows are
    empty and the centre columns are not (else they lie side by side)."""
    half = mask.shape[0] // 2
    band = slice(max(half - 1, 0), half + 1)
    return not mask[band, :].any() and bool(mask[:, band].any())


def _panel_box(name, mask, region):
    """Bounding box of the mask pixels inside the bool array `region`; the region's box if none."""
    ys, xs = np.nonzero(mask & region)
    if ys.size == 0:
        ys, xs = np.nonzero(region)
    return Panel(name, int(xs.min()), int(xs.max()) + 1, int(ys.min()), int(ys.max()) + 1)


def load_mask(path, size=None):
    """Read a UV mask PNG (any mode) as a bool array, resized to size x size if given."""
    grey = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if grey is None:
        raise FileNotFoundError(f"cannot read UV mask {path}")
    if grey.shape[0] != grey.shape[1]:
        raise ValueError(f"UV mask must be square, got {grey.shape[1]}x{grey.shape[0]}")
    if size is not None and size != grey.shape[0]:
        interpolation = cv2.INTER_AREA if size < grey.shape[0] else cv2.INTER_LINEAR
        grey = cv2.resize(grey, (size, size), interpolation=interpolation)
    return grey > 127

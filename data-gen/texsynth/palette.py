"""Realistic garment colours and seeded palette sampling.

Every colour is a named sRGB triple approximating a common garment dye or
fabric shade. Tags group them so that families can ask for, e.g., a neutral
ground with a bright accent, or a denim blue.
"""

import numpy as np

# name: ((r, g, b), tags)
GARMENT_COLOURS = {
    "black": ((22, 22, 24), {"neutral", "dark"}),
    "jet_black": ((12, 12, 14), {"neutral", "dark"}),
    "charcoal": ((54, 56, 60), {"neutral", "dark"}),
    "heather_grey": ((168, 168, 166), {"neutral", "mid"}),
    "light_grey": ((205, 205, 203), {"neutral", "light"}),
    "white": ((245, 245, 242), {"neutral", "light"}),
    "off_white": ((238, 234, 222), {"neutral", "light"}),
    "ecru": ((230, 222, 200), {"neutral", "light", "earth"}),
    "cream": ((243, 235, 210), {"neutral", "light"}),
    "navy": ((31, 42, 68), {"neutral", "dark", "blue"}),
    "midnight_blue": ((25, 30, 52), {"dark", "blue"}),
    "royal_blue": ((40, 72, 160), {"bright", "blue"}),
    "cobalt": ((0, 80, 170), {"bright", "blue"}),
    "sky_blue": ((135, 185, 225), {"light", "blue"}),
    "baby_blue": ((184, 208, 232), {"pastel", "light", "blue"}),
    "teal": ((30, 110, 115), {"mid"}),
    "khaki": ((195, 176, 145), {"neutral", "earth", "mid"}),
    "stone": ((200, 190, 172), {"neutral", "earth", "light"}),
    "sand": ((214, 196, 160), {"earth", "light"}),
    "camel": ((193, 154, 107), {"earth", "mid"}),
    "tan": ((170, 130, 90), {"earth", "mid"}),
    "chocolate": ((78, 54, 40), {"earth", "dark"}),
    "coffee_brown": ((105, 78, 56), {"earth", "dark"}),
    "olive": ((95, 100, 60), {"earth", "mid", "green"}),
    "army_green": ((75, 83, 50), {"earth", "dark", "green"}),
    "sage": ((160, 175, 145), {"pastel", "green"}),
    "forest_green": ((35, 75, 50), {"dark", "green"}),
    "bottle_green": ((20, 60, 45), {"dark", "green"}),
    "mint": ((182, 224, 204), {"pastel", "light", "green"}),
    "kelly_green": ((40, 140, 70), {"bright", "green"}),
    "burgundy": ((110, 30, 45), {"dark", "red"}),
    "maroon": ((95, 25, 35), {"dark", "red"}),
    "wine": ((120, 35, 60), {"dark", "red"}),
    "cherry_red": ((180, 28, 40), {"bright", "red"}),
    "scarlet": ((205, 40, 45), {"bright", "red"}),
    "rust": ((168, 80, 45), {"earth", "mid", "red"}),
    "terracotta": ((190, 100, 75), {"earth", "mid"}),
    "coral": ((240, 120, 100), {"bright"}),
    "orange": ((235, 115, 35), {"bright"}),
    "mustard": ((210, 160, 50), {"earth", "mid"}),
    "butter_yellow": ((246, 230, 160), {"pastel", "light"}),
    "lemon": ((245, 215, 70), {"bright"}),
    "pastel_pink": ((242, 200, 208), {"pastel", "light", "pink"}),
    "blush": ((230, 186, 180), {"pastel", "light", "pink"}),
    "dusty_rose": ((200, 140, 145), {"mid", "pink"}),
    "hot_pink": ((225, 60, 130), {"bright", "pink"}),
    "fuchsia": ((190, 40, 120), {"bright", "pink"}),
    "lavender": ((200, 190, 225), {"pastel", "light"}),
    "lilac": ((185, 160, 200), {"pastel"}),
    "plum": ((90, 45, 80), {"dark"}),
    "purple": ((95, 55, 140), {"bright"}),
    # Denim blues, dark rinse to bleached.
    "raw_indigo": ((28, 38, 70), {"denim", "dark", "blue"}),
    "dark_denim": ((40, 56, 92), {"denim", "dark", "blue"}),
    "mid_denim": ((72, 98, 140), {"denim", "mid", "blue"}),
    "stone_wash": ((108, 134, 170), {"denim", "mid", "blue"}),
    "light_wash": ((145, 168, 198), {"denim", "light", "blue"}),
    "bleached_denim": ((182, 198, 216), {"denim", "light", "blue"}),
    "black_denim": ((44, 46, 52), {"denim", "dark"}),
}

# Camouflage colour sets (lightest to darkest, as painted).
CAMO_SETS = {
    "woodland": ["khaki", "olive", "coffee_brown", "black"],
    "desert": ["sand", "stone", "tan", "coffee_brown"],
    "urban": ["light_grey", "heather_grey", "charcoal", "black"],
    "forest": ["sage", "army_green", "forest_green", "chocolate"],
    "navy_camo": ["sky_blue", "mid_denim", "navy", "midnight_blue"],
    "pink_camo": ["pastel_pink", "dusty_rose", "blush", "wine"],
}


def rgb(name):
    """The sRGB triple of a named garment colour, as float32."""
    return np.asarray(GARMENT_COLOURS[name][0], dtype=np.float32)


def luma(colour):
    """Rec. 601 luma of an sRGB triple (0..255)."""
    return float(0.299 * colour[0] + 0.587 * colour[1] + 0.114 * colour[2])


def names_with(*tags, exclude=()):
    """Colour names carrying every tag in `tags` and none in `exclude`."""
    out = []
    for name, (_, colour_tags) in GARMENT_COLOURS.items():
        if all(t in colour_tags for t in tags) and not any(t in colour_tags for t in exclude):
            out.append(name)
    return out


class Palette:
    """Seeded colour picker that records every colour it hands out (for --meta)."""

    def __init__(self, rng):
        self.rng = rng
        self.used = []  # names, in order of first use

    def _record(self, name):
        if name not in self.used:
            self.used.append(name)
        return rgb(name)

    def named(self, name):
        """A specific colour by name."""
        return self._record(name)

    def pick(self, *tags, exclude=(), avoid=()):
        """A random colour carrying all `tags` (any colour if none), not in `avoid`."""
        names = names_with(*tags, exclude=exclude) if tags or exclude else list(GARMENT_COLOURS)
        names = [n for n in names if n not in avoid] or names
        return self._record(names[int(self.rng.integers(len(names)))])

    def pick_name(self, *tags, exclude=(), avoid=()):
        """Like pick(), but returns the name (the colour is recorded too)."""
        names = names_with(*tags, exclude=exclude) if tags or exclude else list(GARMENT_COLOURS)
        names = [n for n in names if n not in avoid] or names
        name = names[int(self.rng.integers(len(names)))]
        self._record(name)
        return name

    def ground_and_accents(self, n_accents):
        """A ground colour plus `n_accents` distinct accents with enough contrast.

        Grounds are mostly neutral (as in real garments); accents are any
        colour at least 60 units (Euclidean, sRGB) away from the ground and
        from each other.
        """
        ground_tags = ("neutral",) if self.rng.random() < 0.6 else ()
        ground_name = self.pick_name(*ground_tags)
        chosen = [ground_name]
        names = list(GARMENT_COLOURS)
        for _ in range(n_accents):
            for _attempt in range(50):
                cand = names[int(self.rng.integers(len(names)))]
                if cand in chosen:
                    continue
                if all(np.linalg.norm(rgb(cand) - rgb(c)) >= 60.0 for c in chosen):
                    break
            chosen.append(cand)
            self._record(cand)
        return [rgb(n) for n in chosen]

    def contrasting(self, reference, n, min_distance=90.0):
        """`n` distinct colours at least `min_distance` (sRGB) from `reference`.

        Falls back to the farthest colours when too few are that far away.
        """
        reference = np.asarray(reference, np.float32)
        names = list(GARMENT_COLOURS)
        far = [c for c in names if np.linalg.norm(rgb(c) - reference) >= min_distance
               and abs(luma(rgb(c)) - luma(reference)) >= 0.4 * min_distance]
        if len(far) < n:
            far = sorted(names, key=lambda c: -np.linalg.norm(rgb(c) - reference))[:max(n, 4)]
        order = self.rng.permutation(len(far))
        chosen = []
        for i in order:
            name = far[int(i)]
            if all(np.linalg.norm(rgb(name) - rgb(c)) >= 40.0 for c in chosen):
                chosen.append(name)
            if len(chosen) == n:
                break
        while len(chosen) < n:
            chosen.append(far[int(order[len(chosen) % len(order)])])
        return [self._record(c) for c in chosen]

    def meta(self):
        """JSON-ready list of the colours used."""
        return [{"name": n, "rgb": list(GARMENT_COLOURS[n][0])} for n in self.used]

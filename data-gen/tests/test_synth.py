"""Unit tests of the texture synthesiser (stdlib unittest, fast).

Run from the repository root with the data-gen virtual environment:
    data-gen/.venv/bin/python -m unittest discover -s data-gen/tests
"""

import contextlib
import io
import json
import sys
import tempfile
import unittest
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

DATA_GEN = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(DATA_GEN))

import compare_renders  # noqa: E402
import synth_texture  # noqa: E402
from texsynth import FAMILY_NAMES, Layout, synthesise, synthesise_float  # noqa: E402

SIZE = 256
# Families whose pattern must vary inside EACH panel (composites may leave one plain).
FABRIC_FAMILIES = ["stripes", "checks", "dots", "floral", "camouflage", "gradient", "knit", "denim"]


def tshirt_polygon(x_offset):
    """A T-shirt-like outline (neck dip, sleeves, body) in a 128-pixel-wide half."""
    points = [(40, 60), (52, 60), (58, 68), (64, 70), (70, 68), (76, 60), (88, 60),
              (118, 88), (106, 104), (94, 94), (94, 190), (34, 190), (34, 94),
              (22, 104), (10, 88)]
    return np.asarray([(x + x_offset, y) for x, y in points], np.int32)


def test_mask():
    """Two panels, front in the left half and back in the right half, 256 x 256."""
    image = np.zeros((SIZE, SIZE), np.uint8)
    cv2.fillPoly(image, [tshirt_polygon(0), tshirt_polygon(128)], 255)
    return image > 127


def png_bytes(array):
    buffer = io.BytesIO()
    Image.fromarray(array, "RGB").save(buffer, format="PNG")
    return buffer.getvalue()


class SynthTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.mask = test_mask()
        cls.front = cls.mask.copy()
        cls.front[:, SIZE // 2:] = False
        cls.back = cls.mask & ~cls.front

    def test_every_family(self):
        for family in FAMILY_NAMES:
            for seed in (1, 2, 3):
                with self.subTest(family=family, seed=seed):
                    rgb, meta, _ = synthesise_float(self.mask, family, seed)
                    self.assertEqual(rgb.shape, (SIZE, SIZE, 3))
                    # Every texel of the square is written, with a finite value.
                    self.assertTrue(np.isfinite(rgb).all())
                    texture, meta = synthesise(self.mask, family, seed)
                    self.assertEqual(texture.dtype, np.uint8)
                    self.assertEqual(texture.shape, (SIZE, SIZE, 3))
                    self.assertEqual(meta["family"], family)
                    json.dumps(meta)  # JSON-ready
                    inside = texture[self.mask].astype(np.float32)
                    if family != "solid":
                        self.assertGreater(inside.std(axis=0).max(), 1.0, "constant panels")
                    if family in FABRIC_FAMILIES:
                        for panel in (self.front, self.back):
                            values = texture[panel].astype(np.float32)
                            self.assertGreater(values.std(axis=0).max(), 0.5, "constant panel")

    def test_solid_is_one_colour(self):
        texture, _ = synthesise(self.mask, "solid", 5)
        self.assertEqual(len(np.unique(texture.reshape(-1, 3), axis=0)), 1)

    def test_deterministic_per_seed(self):
        for family in FAMILY_NAMES + ["random"]:
            with self.subTest(family=family):
                a, meta_a = synthesise(self.mask, family, 7)
                b, meta_b = synthesise(self.mask, family, 7)
                self.assertEqual(png_bytes(a), png_bytes(b))
                self.assertEqual(meta_a, meta_b)

    def test_seeds_differ(self):
        for family in FAMILY_NAMES:
            with self.subTest(family=family):
                a, _ = synthesise(self.mask, family, 1)
                b, _ = synthesise(self.mask, family, 2)
                self.assertFalse(np.array_equal(a, b))

    def test_random_picks_a_family(self):
        picked = {synthesise(self.mask, "random", seed)[1]["family"] for seed in range(12)}
        self.assertTrue(picked <= set(FAMILY_NAMES))
        self.assertGreater(len(picked), 3)

    def test_layout_geometry(self):
        layout = Layout(self.mask)
        self.assertTrue(layout.edges.any())
        classes = layout.edge_classes()
        for kind in ("collar", "hem", "cuff"):
            self.assertTrue(classes[kind].any(), kind)
        self.assertFalse(classes["waistband"].any())
        sleeves = layout.sleeves()
        self.assertTrue(sleeves.any())
        self.assertFalse(sleeves[150:, :].any(), "no sleeve texels below the armpits")
        # Every pixel's nearest panel texel is inside the mask.
        self.assertTrue(self.mask.ravel()[layout.nearest].all())

    def test_stacked_layout_finds_front_on_top(self):
        # The same two panels, each squeezed into a half-height band: front
        # on top, back below, as cloth2tex lays out short, wide garments.
        stacked = np.zeros((SIZE, SIZE), np.uint8)
        for band, panel in ((0, self.front), (1, self.back)):
            half = panel[:, band * SIZE // 2:(band + 1) * SIZE // 2]
            squeezed = cv2.resize(half.astype(np.uint8) * 255, (SIZE, SIZE // 2), interpolation=cv2.INTER_NEAREST)
            stacked[band * SIZE // 2:(band + 1) * SIZE // 2] = squeezed
        stacked[SIZE // 2 - 1:SIZE // 2 + 1] = 0
        stacked = stacked > 127
        layout, side = Layout(stacked), Layout(self.mask)
        self.assertTrue(layout.stacked)
        self.assertFalse(side.stacked)
        self.assertTrue(layout.is_back[SIZE // 2:].all() and not layout.is_back[:SIZE // 2].any())
        front, back = layout.panels["front"], layout.panels["back"]
        self.assertLessEqual(front.y1, SIZE // 2)
        self.assertGreaterEqual(back.y0, SIZE // 2)
        self.assertTrue(layout.edge_classes()["collar"].any())
        texture, _ = synthesise(stacked, "stripes", 3)
        self.assertEqual(texture.shape, (SIZE, SIZE, 3))

    def test_cli_writes_png_and_meta_and_reports_skipped_controlnet(self):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            mask_path = tmp / "uv_mask.png"
            Image.fromarray(self.mask.astype(np.uint8) * 255, "L").save(mask_path)
            stderr = io.StringIO()
            with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
                code = synth_texture.main([
                    "--uv-mask", str(mask_path), "--out", str(tmp / "fine.png"), "--seed", "3",
                    "--family", "stripes", "--size", "128", "--meta", str(tmp / "meta.json"),
                    "--controlnet", str(tmp / "no_such_model")])
            self.assertEqual(code, 0)
            self.assertIn("ControlNet skipped:", stderr.getvalue())
            with Image.open(tmp / "fine.png") as image:
                self.assertEqual(image.mode, "RGB")
                self.assertEqual(image.size, (128, 128))
            meta = json.loads((tmp / "meta.json").read_text())
            self.assertEqual(meta["family"], "stripes")
            self.assertEqual(meta["seed"], 3)
            self.assertIn("palette", meta)
            self.assertIn("params", meta)

    def test_compare_renders(self):
        a = np.zeros((8, 8, 4), np.uint8)
        a[2:6, 2:6] = (100, 150, 200, 255)
        b = a.copy()
        b[2:6, 2:6, 0] += 6
        result = compare_renders.compare(a, b)
        self.assertEqual(result["mask_iou"], 1.0)
        self.assertAlmostEqual(result["mean_abs_diff_255"], 2.0)
        b[2, 2:6, 3] = 0
        self.assertAlmostEqual(compare_renders.compare(a, b)["mask_iou"], 0.75)


if __name__ == "__main__":
    unittest.main()

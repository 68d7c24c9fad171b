"""cloth2tex: the front and back photos of a garment in, a textured 3D
garment out, on the CPU.

>>> import cloth2tex
>>> garment = cloth2tex.fit("front.jpg", "back.jpg", category="tshirt")
>>> garment.texture.shape          # (H, W, 4) uint8
>>> garment.report["iou"]          # as report.json
>>> garment.save("out/tshirt")     # every output, as `cloth2tex fit --out`

Images and masks may be paths, ``PIL.Image`` objects or NumPy
``H x W x 3|4`` (masks ``H x W``) ``uint8`` arrays. Bad input raises
:class:`InputError` (a ``ValueError``) with the message the command line
prints; an output that cannot be written raises :class:`OutputError` (an
``OSError``). The GIL is released while a garment is fitted, so threads
fit in parallel; Ctrl-C stops a fit at its next step.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._native import InputError, OutputError

__all__ = ["fit", "fit_pair_image", "templates", "Garment", "InputError", "OutputError", "Image", "Landmarks"]

#: A photo or mask: a path, a ``PIL.Image`` or a ``uint8`` NumPy array.
Image = Union[str, "os.PathLike[str]", "np.ndarray[Any, Any]", Any]
#: Landmarks: a labelme JSON file or ``{label: (x, y)}`` in pixels.
Landmarks = Union[str, "os.PathLike[str]", Mapping[str, Tuple[float, float]]]

_VIEWS = {"front": 0, "back": 1}


def _pixels(image: Image, what: str, mask: bool = False) -> Union[str, Tuple[bytes, int, int, int]]:
    """A path as text, anything else as (bytes, width, height, channels)."""
    if isinstance(image, (str, os.PathLike)):
        return os.fspath(image)
    if hasattr(image, "convert") and hasattr(image, "mode"):  # a PIL image
        image = np.asarray(image.convert("L" if mask else ("RGBA" if "A" in image.mode else "RGB")))
    array = np.asarray(image)
    if array.dtype != np.uint8:
        raise InputError(f"{what}: a uint8 array is needed, not {array.dtype}")
    if array.ndim == 2:
        array = array[:, :, None]
    if array.ndim != 3 or array.shape[2] not in (1, 3, 4):
        raise InputError(f"{what}: an H x W, H x W x 3 or H x W x 4 array is needed, not {array.shape}")
    height, width, channels = array.shape
    return np.ascontiguousarray(array).tobytes(), width, height, channels


def _points(landmarks: Optional[Landmarks]) -> Union[None, str, Dict[str, Tuple[float, float]]]:
    if landmarks is None:
        return None
    if isinstance(landmarks, (str, os.PathLike)):
        return os.fspath(landmarks)
    return {str(k): (float(v[0]), float(v[1])) for k, v in landmarks.items()}


def _rgba(raw: Tuple[bytes, int, int]) -> "np.ndarray[Any, np.dtype[np.uint8]]":
    data, width, height = raw
    return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 4)


class Garment:
    """A fitted, textured garment (what :func:`fit` returns)."""

    def __init__(self, native: _native.Garment) -> None:
        self._native = native

    @property
    def name(self) -> str:
        """The template's name."""
        return self._native.name

    @property
    def texture(self) -> "np.ndarray[Any, np.dtype[np.uint8]]":
        """The finished UV texture, ``H x W x 4`` RGBA ``uint8``."""
        return _rgba(self._native.texture())

    @property
    def texture_coarse(self) -> "np.ndarray[Any, np.dtype[np.uint8]]":
        """Phase I's texture before inpainting (holes transparent)."""
        return _rgba(self._native.texture_coarse())

    @property
    def vertices(self) -> "np.ndarray[Any, np.dtype[np.float32]]":
        """Vertex positions in metres, ``V x 3`` ``float32`` (Y up)."""
        return np.frombuffer(self._native.vertices(), dtype="<f4").reshape(-1, 3)

    @property
    def faces(self) -> "np.ndarray[Any, np.dtype[np.uint32]]":
        """Triangles as vertex indices, ``F x 3`` ``uint32``."""
        return np.frombuffer(self._native.faces(), dtype="<u4").reshape(-1, 3)

    @property
    def uvs(self) -> "np.ndarray[Any, np.dtype[np.float32]]":
        """Texture coordinates, ``T x 2`` ``float32`` (v up); :attr:`face_uvs` indexes them."""
        return np.frombuffer(self._native.uvs(), dtype="<f4").reshape(-1, 2)

    @property
    def face_uvs(self) -> "np.ndarray[Any, np.dtype[np.uint32]]":
        """Each face's three rows of :attr:`uvs`, ``F x 3`` ``uint32``."""
        return np.frombuffer(self._native.face_uvs(), dtype="<u4").reshape(-1, 3)

    @property
    def report(self) -> Dict[str, Any]:
        """The fit's figures, as ``report.json`` holds them."""
        result: Dict[str, Any] = json.loads(self._native.report_json())
        return result

    def render(self, view: str = "front") -> "np.ndarray[Any, np.dtype[np.uint8]]":
        """The fitted garment seen by the ``"front"`` or ``"back"`` photo's
        camera, at the photo's resolution (RGBA; alpha is the silhouette)."""
        if view not in _VIEWS:
            raise InputError(f"view={view!r}: give 'front' or 'back'")
        return _rgba(self._native.render(_VIEWS[view]))

    def save(self, folder: Union[str, "os.PathLike[str]"]) -> None:
        """Writes every output into ``folder``, all at once, as
        ``cloth2tex fit --out folder`` does."""
        self._native.save(os.fspath(folder))

    def glb(self) -> bytes:
        """The textured garment as binary glTF."""
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "garment.glb")
            self._native.save_glb(path)
            with open(path, "rb") as f:
                return f.read()

    def __repr__(self) -> str:
        return f"<cloth2tex.Garment {self.name}: {len(self.faces)} faces, texture {self.texture.shape[1]}x{self.texture.shape[0]}>"


def fit(
    front: Image,
    back: Image,
    category: str = "tshirt",
    front_mask: Optional[Image] = None,
    back_mask: Optional[Image] = None,
    front_landmarks: Optional[Landmarks] = None,
    back_landmarks: Optional[Landmarks] = None,
    *,
    steps: int = 150,
    texture_size: Union[int, str] = "auto",
    optimizer: str = "regional",
    keep_tilt: bool = False,
    inpaint: str = "pix2pixhd",
    model: Optional[Union[str, "os.PathLike[str]"]] = None,
    keep_light: bool = False,
) -> Garment:
    """Fits the ``category`` template (a name from :func:`templates`, or
    ``"auto"``: the photos choose) to the ``front`` and ``back`` photos and
    completes its texture. The options are those of ``cloth2tex fit``, with
    the same names, defaults and ranges: ``steps`` (0-20000),
    ``texture_size`` (16-4096 or ``"auto"``), ``optimizer``, ``keep_tilt``,
    ``inpaint`` (``"pix2pixhd"``, ``"ns"`` or ``"none"``), ``model`` (a
    Pix2PixHD file of your own) and ``keep_light``. Without masks the
    garment is cut out automatically; without landmarks they are read off
    the fit.
    """
    native = _native.fit(
        _pixels(front, "the front image"),
        _pixels(back, "the back image"),
        category,
        None if front_mask is None else _pixels(front_mask, "the front mask", mask=True),
        None if back_mask is None else _pixels(back_mask, "the back mask", mask=True),
        _points(front_landmarks),
        _points(back_landmarks),
        int(steps),
        str(texture_size),
        optimizer,
        bool(keep_tilt),
        inpaint,
        None if model is None else os.fspath(model),
        bool(keep_light),
    )
    return Garment(native)


def fit_pair_image(path: Union[str, "os.PathLike[str]"], back_left: bool = False, **options: Any) -> Garment:
    """Fits a side-by-side picture (front left, back right; ``back_left``:
    the other way round), cut in two as ``cloth2tex fit --pair`` does; the
    keyword ``options`` are those of :func:`fit`."""
    (front, back) = [_rgb(p) for p in _native.pair_image(os.fspath(path), back_left)]
    return fit(front, back, **options)


def _rgb(raw: Tuple[bytes, int, int]) -> "np.ndarray[Any, np.dtype[np.uint8]]":
    data, width, height = raw
    return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)


def templates() -> List[str]:
    """The built-in template names (``category`` of :func:`fit`)."""
    return list(_native.templates())

"""Seeded noise and antialiasing helpers shared by the pattern families."""

import cv2
import numpy as np


def value_noise(size, rng, cells, anisotropy=1.0, interpolation=cv2.INTER_CUBIC):
    """Smooth random field of shape (size, size), zero mean, unit std.

    A (cells x cells*anisotropy) grid of Gaussian values is upsampled to the
    full image (bicubic by default; INTER_NEAREST gives blocky "digital" noise).
    The grid has a margin so the field has no border artefacts.
    """
    cx = max(2, int(round(cells)))
    cy = max(2, int(round(cells * anisotropy)))
    grid = rng.standard_normal((cy + 3, cx + 3)).astype(np.float32)
    big = cv2.resize(grid, (size * (cx + 3) // cx, size * (cy + 3) // cy),
                     interpolation=interpolation)
    oy = (big.shape[0] - size) // 2
    ox = (big.shape[1] - size) // 2
    field = big[oy:oy + size, ox:ox + size]
    return normalise(field)


def fbm(size, rng, cells, octaves=4, persistence=0.5, anisotropy=1.0,
        interpolation=cv2.INTER_CUBIC):
    """Fractal sum of value-noise octaves (cells doubling), zero mean, unit std."""
    total = np.zeros((size, size), np.float32)
    amplitude = 1.0
    for octave in range(octaves):
        n_cells = cells * (2 ** octave)
        if n_cells > size / 2:
            break
        total += amplitude * value_noise(size, rng, n_cells, anisotropy, interpolation)
        amplitude *= persistence
    return normalise(total)


def normalise(field):
    """Shift and scale to zero mean, unit std (a constant field becomes zeros)."""
    field = field - field.mean()
    std = field.std()
    return (field / std if std > 1e-8 else field).astype(np.float32)


def coverage(signed_distance):
    """Antialiased coverage of a shape from a signed distance in pixels (>0 inside)."""
    return np.clip(signed_distance + 0.5, 0.0, 1.0).astype(np.float32)


def periodic_bands(p, widths, values, half_footprint):
    """Box-filtered value of a periodic sequence of bands along coordinate p.

    p: array of positions (pixels); widths: the band widths of one period;
    values: (len(widths), C) value of each band; half_footprint: half the
    pixel footprint along p (pixels). The result is the exact average of the
    band values over [p - h, p + h] (computed from the cumulative integral),
    i.e. an antialiased stripe pattern. Returns p.shape + (C,), float32.
    """
    widths = np.asarray(widths, np.float64)
    values = np.asarray(values, np.float64).reshape(len(widths), -1)
    period = widths.sum()
    edges = np.concatenate([[0.0], np.cumsum(widths)])
    integral = np.concatenate([np.zeros((1, values.shape[1])),
                               np.cumsum(widths[:, None] * values, axis=0)])
    h = max(float(half_footprint), 1e-3)

    def cumulative(q):
        turns = np.floor(q / period)
        rest = q - turns * period
        out = np.empty(q.shape + (values.shape[1],), np.float64)
        for c in range(values.shape[1]):
            out[..., c] = turns * integral[-1, c] + np.interp(rest, edges, integral[:, c])
        return out

    p = np.asarray(p, np.float64)
    return ((cumulative(p + h) - cumulative(p - h)) / (2.0 * h)).astype(np.float32)


def lerp(a, b, t):
    """Per-pixel linear blend of colours a and b by t (t: HxW or HxWx1)."""
    t = np.asarray(t, np.float32)
    if t.ndim == 2:
        t = t[..., None]
    return a + (b - a) * t


def cell_table(rng, n=64, channels=1):
    """A table of uniform random values addressed by integer cell indices (mod n)."""
    return rng.random((n, n, channels)).astype(np.float32)


def lookup(table, iy, ix):
    """Values of `table` for integer cell indices (wrapping)."""
    n = table.shape[0]
    return table[np.mod(iy, n).astype(np.int64), np.mod(ix, n).astype(np.int64)]

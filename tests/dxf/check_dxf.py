"""Reads a DXF-AAMA pattern with `ezdxf` (PyPI) and prints what it found,
as JSON: ezdxf's audit, the header's units, the style system text, and per
piece block its system text, whether its cut line is closed, its area less
its internal cut-outs (mm²), its grain line, and the length of each sew
line by the seam letter written at its middle (mm).

Usage: check_dxf.py PATTERN.dxf
Exit 2 (the test says SKIPPED) where `ezdxf` cannot be imported.
"""

import json
import math
import sys

try:
    import ezdxf
except ImportError as e:
    print(f"ezdxf is not installed ({e})", file=sys.stderr)
    sys.exit(2)


def ring(polyline):
    """The (x, y) points of a POLYLINE."""
    return [(v.dxf.location.x, v.dxf.location.y) for v in polyline.vertices]


def area(points):
    """Shoelace area of a closed ring (counter-clockwise positive)."""
    n = len(points)
    return 0.5 * sum(points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1] for i in range(n))


def length(points):
    return sum(math.dist(points[i], points[i + 1]) for i in range(len(points) - 1))


def on(points, p, tol=0.01):
    """Whether `p` lies on the open polyline `points` (within `tol` mm)."""
    for (ax, ay), (bx, by) in zip(points, points[1:]):
        dx, dy = bx - ax, by - ay
        t = max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / max(dx * dx + dy * dy, 1e-12)))
        if math.dist(p, (ax + t * dx, ay + t * dy)) < tol:
            return True
    return False


def system_text(entities):
    """`Key: value` TEXT entities on layer 1."""
    out = {}
    for e in entities:
        if e.dxftype() == "TEXT" and e.dxf.layer == "1" and ": " in e.dxf.text:
            key, value = e.dxf.text.split(": ", 1)
            out[key] = value
    return out


def piece(block):
    entities = list(block)
    cut = [e for e in entities if e.dxftype() == "POLYLINE" and e.dxf.layer == "1"]
    holes = [ring(e) for e in entities if e.dxftype() == "POLYLINE" and e.dxf.layer == "11"]
    sew = [ring(e) for e in entities if e.dxftype() == "POLYLINE" and e.dxf.layer == "14"]
    letters = [e for e in entities if e.dxftype() == "TEXT" and e.dxf.layer == "15"]
    seams = {}
    for points in sew:
        named = [t.dxf.text for t in letters if on(points, (t.dxf.insert.x, t.dxf.insert.y))]
        seams[named[0] if len(named) == 1 else f"unlabelled {len(seams)}"] = length(points)
    outline = ring(cut[0]) if cut else []
    grain = [e for e in entities if e.dxftype() == "LINE" and e.dxf.layer == "7"]
    return {
        "block": block.name,
        "text": system_text(entities),
        "cut_lines": len(cut),
        "closed": bool(cut) and cut[0].is_closed,
        "vertices": len(outline),
        "area_mm2": area(outline) - sum(abs(area(h)) for h in holes),
        "holes": len(holes),
        "holes_closed": all(e.is_closed for e in entities if e.dxftype() == "POLYLINE" and e.dxf.layer == "11"),
        "grain_lines": len(grain),
        "turn_points": sum(1 for e in entities if e.dxftype() == "POINT" and e.dxf.layer == "2"),
        "notches": sum(1 for e in entities if e.dxftype() == "LINE" and e.dxf.layer == "4"),
        "seams_mm": seams,
    }


def main(path):
    doc = ezdxf.readfile(path)
    audit = doc.audit()
    inserted = [e.dxf.name for e in doc.modelspace() if e.dxftype() == "INSERT"]
    report = {
        "ezdxf": ezdxf.__version__,
        "audit_errors": [str(e.message) for e in audit.errors],
        "insunits": doc.header.get("$INSUNITS"),
        "style": system_text(doc.modelspace()),
        "inserted": inserted,
        "pieces": [piece(doc.blocks.get(name)) for name in inserted],
    }
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main(*sys.argv[1:])

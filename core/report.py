"""The calibration report: a self-contained HTML page with an SVG picture.

The picture shows, per reference photo, its reference points (footprint
polygon corners or ground control points), where the calibrated model puts
the same pixels on the ground, and the residual vectors between them,
exaggerated by a stated factor, with a scale bar.  Inputs are plain numbers
(UTM metres); nothing here draws with a GUI toolkit, so the same SVG goes into
the HTML report and, rendered to PNG, into the README.
"""

import html
import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

import numpy as np


@dataclass
class PhotoPicture:
    """What to draw for one reference photo (UTM metres, (K, 2) arrays)."""

    photo: str
    reference: np.ndarray            # reference ground points
    predicted: np.ndarray            # the model's ground points of the same pixels
    reference_closed: bool = False   # draw the reference points as a polygon
    outline: Optional[np.ndarray] = None  # the model's footprint outline, if any
    labels: List[str] = field(default_factory=list)


def _nice(value: float) -> float:
    """1, 2 or 5 times a power of ten, at most ``value``."""
    if value <= 0 or not math.isfinite(value):
        return 1.0
    exp = math.floor(math.log10(value))
    for m in (5.0, 2.0, 1.0):
        if m * 10 ** exp <= value:
            return m * 10 ** exp
    return 10 ** exp


def residual_svg(pictures: Sequence[PhotoPicture], panel_px: int = 300,
                 columns: int = 3) -> str:
    """Small multiples, one panel per photo: reference (green), model
    (orange), residual vectors (red, × exaggeration), scale bar."""
    pictures = list(pictures)
    columns = max(1, min(columns, len(pictures)))
    rows = max(1, math.ceil(len(pictures) / columns))
    pad, title_h, foot_h = 22, 22, 26
    width = columns * panel_px
    height = rows * (panel_px + title_h + foot_h)
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
             'viewBox="0 0 %d %d" font-family="sans-serif" font-size="11">'
             % (width, height, width, height),
             '<rect width="100%" height="100%" fill="white"/>']
    for k, pic in enumerate(pictures):
        ox = (k % columns) * panel_px
        oy = (k // columns) * (panel_px + title_h + foot_h)
        pts = [pic.reference, pic.predicted] + ([pic.outline] if pic.outline is not None else [])
        allxy = np.vstack([p for p in pts if p is not None and len(p)])
        lo, hi = allxy.min(axis=0), allxy.max(axis=0)
        span = float(max(hi[0] - lo[0], hi[1] - lo[1], 1.0))
        scale = (panel_px - 2 * pad) / span
        centre = (lo + hi) / 2.0

        def to_px(xy, ox=ox, oy=oy, centre=centre, scale=scale):  # this panel's frame
            xy = np.atleast_2d(xy)
            return np.column_stack([ox + panel_px / 2.0 + (xy[:, 0] - centre[0]) * scale,
                                    oy + title_h + panel_px / 2.0 - (xy[:, 1] - centre[1]) * scale])

        # Exaggerate so the largest residual spans about a fifth of the panel.
        big = float(np.max(np.linalg.norm(pic.predicted - pic.reference, axis=1))) \
            if len(pic.reference) else 0.0
        exaggeration = _nice(0.2 * span / big) if big > 0 else 1.0
        exaggeration = max(exaggeration, 1.0)
        parts.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#ccc"/>'
                     % (ox + 1, oy + 1, panel_px - 2, panel_px + title_h + foot_h - 2))
        parts.append('<text x="%d" y="%d" font-weight="bold">%s</text>'
                     % (ox + 6, oy + 15, html.escape(pic.photo)))
        if pic.outline is not None and len(pic.outline):
            p = to_px(pic.outline)
            parts.append('<polygon points="%s" fill="#f4a342" fill-opacity="0.15" '
                         'stroke="#e07b00" stroke-width="1.2"/>' % _points(p))
        ref = to_px(pic.reference)
        if pic.reference_closed and len(ref) > 2:
            parts.append('<polygon points="%s" fill="none" stroke="#2e8b2e" '
                         'stroke-width="1.5" stroke-dasharray="5 3"/>' % _points(ref))
        for i, (r, q) in enumerate(zip(pic.reference, pic.predicted)):
            a = to_px(r)[0]
            b = to_px(r + (q - r) * exaggeration)[0]
            parts.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#d9413b" '
                         'stroke-width="1.6"/>' % (a[0], a[1], b[0], b[1]))
            parts.append('<circle cx="%.1f" cy="%.1f" r="2.6" fill="#2e8b2e"/>' % (a[0], a[1]))
            if i < len(pic.labels):
                parts.append('<text x="%.1f" y="%.1f" fill="#555">%s</text>'
                             % (a[0] + 4, a[1] - 4, html.escape(pic.labels[i])))
        # Scale bar: ground metres, and what the same length means for residuals.
        bar_m = _nice(span / 4.0)
        bar_px = bar_m * scale
        x0, y0 = ox + pad, oy + title_h + panel_px + 8
        parts.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="black" '
                     'stroke-width="3"/>' % (x0, y0, x0 + bar_px, y0))
        parts.append('<text x="%.1f" y="%.1f">%s m ground · %s m residual (×%g)</text>'
                     % (x0 + bar_px + 8, y0 + 4, _fmt(bar_m), _fmt(bar_m / exaggeration),
                        exaggeration))
    parts.append('</svg>')
    return "\n".join(parts)


def _points(p) -> str:
    return " ".join("%.1f,%.1f" % (x, y) for x, y in p)


def _fmt(v: float) -> str:
    return ("%.3g" % v) if v < 1 else ("%g" % round(v, 2))


def _table(header: Sequence[str], rows: Sequence[Sequence]) -> str:
    out = ["<table><tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(h) for h in header)]
    for row in rows:
        out.append("<tr>%s</tr>" % "".join("<td>%s</td>" % _cell(v) for v in row))
    out.append("</table>")
    return "\n".join(out)


def _cell(v) -> str:
    if isinstance(v, float):
        return "—" if not math.isfinite(v) else ("%.4g" % v if abs(v) < 1e4 else "%.1f" % v)
    return html.escape(str(v))


def stats_text(values) -> str:
    """rms, median and max of distances in metres, as a short text."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not v.size:
        return "—"
    return "rms %.3f m, median %.3f m, max %.3f m" % (
        math.sqrt(float(np.mean(v * v))), float(np.median(v)), float(v.max()))


def html_report(title: str, summary: Sequence[Sequence[str]], parameters: Sequence[Sequence],
                photos: Sequence[Sequence], photo_header: Sequence[str], svg: str,
                notes: Sequence[str] = ()) -> str:
    """The report page: summary, parameters, per-photo residuals, picture."""
    css = ("body{font-family:sans-serif;margin:2em;color:#222}table{border-collapse:collapse;"
           "margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
           "th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}"
           "h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.5em}")
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>%s</title>"
             "<style>%s</style></head><body>" % (html.escape(title), css),
             "<h1>%s</h1>" % html.escape(title),
             _table(("", ""), summary)]
    if notes:
        parts.append("<ul>%s</ul>" % "".join("<li>%s</li>" % html.escape(n) for n in notes))
    parts += ["<h2>Parameters</h2>", _table(("parameter", "value", "σ", "status"), parameters),
              "<h2>Reference photos</h2>", _table(photo_header, photos),
              "<h2>Residuals on the ground</h2>",
              "<p>Green: reference points; orange: the calibrated model's footprint; red: "
              "from each reference point to where the calibrated model puts its pixel, "
              "exaggerated as the scale bar says.</p>", svg, "</body></html>"]
    return "\n".join(parts)

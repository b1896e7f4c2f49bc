"""The text of the photo dock's information panel (HTML), from what the
dock holds: the measurement's points, the map point and where it is in the
open photo.  No widget: ``info_html`` is tested on its own."""

import os

from ..adapter.messages import translate
from ..core.codes import PixelStatus


def info_html(measuring, ground_text: str, target=None, current=None, target_pixel=None) -> str:
    """The panel's HTML: the last point of ``measuring`` (a
    ``core.measurement.MeasurementModel`` of ``GroundPoint``) on the ground
    ``ground_text`` names, the measurement, and the map point ``target``
    (grid x, y) with ``target_pixel`` (col, row, status) in the open photo
    ``current``; a hint when there is nothing to show."""
    parts = []
    points = measuring.points
    if points:
        p = points[-1]
        parts.append("<br>".join([
            translate("PhotoDock", "<b>Point {0}</b> · {1} · col {2:.2f}, row {3:.2f}").format(
                len(points), p.photo, p.col, p.row),
            translate("PhotoDock", "X {0:.3f}, Y {1:.3f}, Z {2:.3f} m · EPSG:{3}").format(
                p.x, p.y, p.z, p.epsg),
            error_text(p),
            translate("PhotoDock", "lat {0:.7f}°, lon {1:.7f}°").format(p.lat, p.lon),
            translate("PhotoDock", "range {0:.1f} m · {1} · {2}").format(
                p.range_m, p.method, ground_text)]))
    m = measuring.measure()
    if m is not None:
        n = len(points)
        total = translate("PhotoDock", "Perimeter") if m.closed else translate("PhotoDock", "Total")
        lines = [translate("PhotoDock", "<b>{0}: {1:.2f} m</b> (grid {2:.2f} m)").format(
            total, m.total_m, m.total_grid_m)]
        if m.area_m2 is not None:
            lines.append(translate("PhotoDock", "<b>Area: {0:.2f} m²</b> (grid {1:.2f} m²)").format(
                m.area_m2, m.area_grid_m2))
        lines += [translate("PhotoDock", "{0}→{1}: {2:.2f} m (grid {3:.2f} m)").format(
            i + 1, (i + 1) % n + 1, d, g)
            for i, (d, g) in enumerate(zip(m.segments_m, m.segments_grid_m))]
        lines.append(translate("PhotoDock", "<i>Horizontal, on the WGS 84 ellipsoid; grid: in "
                               "the UTM plane.</i>"))
        parts.append("<br>".join(lines))
    if target is not None:
        text = translate("PhotoDock", "<b>Map point</b> X {0:.3f}, Y {1:.3f}").format(*target)
        if current is not None and target_pixel is not None:
            col, row, status = target_pixel
            name = os.path.basename(current)
            if status == PixelStatus.INSIDE:
                text += translate("PhotoDock", " → col {0:.2f}, row {1:.2f} of {2}").format(
                    col, row, name)
            else:
                text += " → " + translate("PhotoDock", "not on {0}").format(name)
        parts.append(text)
    if not parts:
        return translate("PhotoDock", "Click the photo: the ground point appears on the map. "
                         "Click again to measure; click the first point again (or Close) for an "
                         "area. The map → photo tool shows a map point in the photos.")
    return "<br><br>".join(parts)


def error_text(p) -> str:
    """A point's error bar: "± 1.30 m (95 %)", with the vertical one on a
    DEM, or why there is none."""
    if p.err_h95_m is None:
        return translate("PhotoDock", "no error bar ({0})").format(
            p.flags or translate("PhotoDock", "not computable"))
    text = translate("PhotoDock", "<b>± {0:.2f} m</b> (95 %, horizontal)").format(p.err_h95_m)
    if p.err_z95_m is not None:
        text += translate("PhotoDock", " · Z ± {0:.2f} m").format(p.err_z95_m)
    return text


def footprint_note(name: str, misses, clipped: bool, range_m: float):
    """What to say of the footprint of the photo ``name``: ``(text, level)``
    or None when it lies whole on the ground.  ``misses`` is the photo's
    ``session.FootprintMisses``; ``clipped``, the footprint's flag."""
    off, horizon = misses.off_dem, misses.horizon
    if misses.hit == 0:
        if off and not horizon:
            text = translate("PhotoDock", "{0} lies off the DEM: no footprint on this ground.")
        elif off:
            text = translate("PhotoDock", "{0} lies off the DEM and sees the horizon: no "
                             "footprint on this ground.")
        else:
            text = translate("PhotoDock", "{0}: no footprint on this ground: its rays miss it "
                             "within {1:.0f} m.")
        return text.format(name, range_m), "warning"
    if off and horizon:
        text = translate("PhotoDock", "{0}: the footprint is partly off the DEM and sees the "
                         "horizon; it is cut at {1:.0f} m.")
    elif off:
        text = translate("PhotoDock", "{0}: the footprint is partly off the DEM; beyond the DEM "
                         "it is drawn on a level plane.")
    elif horizon or clipped:
        text = translate("PhotoDock", "{0}: the footprint sees the horizon; it is cut at "
                         "{1:.0f} m.")
    else:
        return None
    return text.format(name, range_m), "info"


FIXED_Z_WARN_M = 50.0  # a fixed Z this far from a photo's metadata ground is flagged


def fixed_z_note(name: str, z: float, ground_z):
    """A warning ``(text, level)`` when the fixed Z ``z`` is more than
    FIXED_Z_WARN_M from the photo's metadata ground ``ground_z`` (a Z kept
    from another site?), else None."""
    if ground_z is None or abs(z - ground_z) <= FIXED_Z_WARN_M:
        return None
    return translate("PhotoDock", "{0}: the fixed Z ({1:.2f} m) is {2:.0f} m from this photo's "
                     "metadata ground ({3:.2f} m); is it this site's height?").format(
        name, z, abs(z - ground_z), ground_z), "warning"

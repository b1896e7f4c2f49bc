"""The open photo on the map canvas: its footprint (as the ``footprints``
algorithm computes it), camera and heading, and what to say when the
footprint is not whole on the ground (``info_text.footprint_note``)."""

import os
from dataclasses import replace

from ..adapter.messages import translate, user_message
from ..core import mapping
from ..core.errors import DirectGeoError
from ..core.geometry import measure
from .info_text import footprint_note


def draw_photo(session, overlay, path, centre: bool = False):
    """Draw the photo ``path`` of ``session`` on ``overlay`` (None: nothing)
    and, when ``centre``, pan the map to it; returns a note ``(text,
    level)`` when something is amiss, else None."""
    if path is None:
        return None
    name = os.path.basename(path)
    try:
        mapper = session.mapper(path)
        ring, clipped = session.footprint(path)
        misses = session.footprint_misses(path) if ring is None or clipped else None
    except DirectGeoError as err:
        overlay.clear_photo()
        return translate("PhotoDock", "{0} cannot be mapped: {1}").format(
            name, user_message(err)), "error"
    note = None
    if misses is not None:
        if ring is None:
            misses = replace(misses, hit=0)
        elif misses.hit == 0:
            ring = None  # not one border ray on the ground: nothing to draw
        note = footprint_note(name, misses, clipped, mapping.DEFAULT_FOOTPRINT_RANGE_M)
    overlay.set_photo(None if ring is None else ring[:, :2], mapper.position[:2],
                      measure.heading_arrow(mapper))
    if centre:
        overlay.reveal(ring[:, :2] if ring is not None else [mapper.position[:2]])
    return note

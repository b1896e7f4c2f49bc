"""The photo dock's map point: a click of the map → photo tool is shown
where it is in the open photo (a crosshair) and the folder's photos that
see it are listed; a click of the pick tool opens the photo of a camera or
footprint there.

Canvas points reach the session in its UTM grid (``map_point``); the map
point is kept there and follows the grid when a folder of another zone is
opened."""

import math
import os

from qgis.core import QgsPointXY

from ..adapter.messages import translate, user_message
from ..core.codes import PixelStatus
from ..core.errors import DirectGeoError
from .map_point import canvas_to_grid, regrid
from .wait import wait_cursor

PICK_TOLERANCE_PX = 10.0   # a map click this near a camera picks its photo


class MapTarget:
    """The map point (``xy``, grid metres, or None) of ``session`` on
    ``canvas``, drawn on ``overlay`` and in ``view``; the photos that see it
    shown by ``results``; messages through ``say(text, level)``."""

    def __init__(self, session, canvas, overlay, view, results, say):
        self.session, self.canvas, self.overlay = session, canvas, overlay
        self.view, self.results, self.say = view, results, say
        self.xy = None

    def to_grid(self, map_point):
        """A canvas point in the session's grid, or None (with the reason said)."""
        xy, reason = canvas_to_grid(map_point, self.canvas.mapSettings().destinationCrs(),
                                    self.session.epsg)
        if xy is None:
            self.say(reason, "error" if self.session.epsg is not None else "warning")
        return xy

    def show(self, map_point, current) -> bool:
        """The map → photo tool clicked ``map_point`` (canvas CRS); False when
        it has no place in the grid (the reason said)."""
        xy = self.to_grid(map_point)
        if xy is None:
            return False
        self.xy = xy
        self.overlay.set_target(xy)
        self.update_crosshair(current)
        self.list_photos()
        return True

    def clear(self):
        self.xy = None
        self.overlay.set_target(None)
        self.view.set_crosshair(None)
        self.list_photos()

    def regrid(self, old_epsg, new_epsg):
        """The session's grid changed: the map point stays where it is on the
        ground (gone when either grid is unknown)."""
        self.xy = regrid(self.xy, old_epsg, new_epsg)
        self.overlay.set_target(self.xy)

    def list_photos(self):
        """The photos of the folder that see the map point."""
        found = []
        if self.xy is not None:
            with wait_cursor():
                found = self.session.photos_at(*self.xy)
        self.results.show_here(found, self.xy is not None)

    def pixel(self, current):
        """(col, row, status) of the map point in the photo ``current``
        (status as ``PhotoSession.pixel_of``, or an error message)."""
        try:
            return self.session.pixel_of(current, *self.xy)
        except DirectGeoError as err:
            return math.nan, math.nan, user_message(err)

    def update_crosshair(self, current):
        """The crosshair in the photo ``current`` (None: no photo) and what is
        said of it."""
        if self.xy is None or current is None:
            self.view.set_crosshair(None)
            return
        col, row, status = self.pixel(current)
        name = os.path.basename(current)
        if status == PixelStatus.INSIDE:
            self.view.set_crosshair((col, row))
            if not self.view.is_visible_pixel(col, row):
                self.view.center_on(col, row)
            self.say(translate("PhotoDock", "The map point is at col {0:.1f}, row {1:.1f} of {2}.")
                     .format(col, row, name))
            return
        self.view.set_crosshair(None)
        texts = {PixelStatus.OUTSIDE: translate("PhotoDock", "The map point is outside {0} (col "
                                                "{1:.0f}, row {2:.0f})."),
                 PixelStatus.BEHIND: translate("PhotoDock", "The map point is behind the camera "
                                               "of {0}."),
                 PixelStatus.NO_GROUND: translate("PhotoDock", "No ground height at the map point "
                                                  "(off the DEM).")}
        if status in texts:
            self.say(texts[status].format(name, col, row), "warning")
        else:
            self.say(translate("PhotoDock", "{0} cannot be mapped: {1}").format(name, status),
                     "error")

    def pick(self, map_point):
        """The photo the pick tool designates at ``map_point`` (canvas CRS): the
        one whose camera is there, else the nearest-camera photo whose
        footprint contains it; None (the reason said) when there is none."""
        if not self.session.paths:
            self.say(translate("PhotoDock", "Open a folder of photos first."), "warning")
            return None
        xy = self.to_grid(map_point)
        if xy is None:
            return None
        with wait_cursor():
            path = self.session.pick(xy[0], xy[1], self._tolerance_m(map_point, xy))
        if path is None:
            self.say(translate("PhotoDock", "No photo of the folder here (click a camera or a "
                               "footprint)."), "warning")
        return path

    def _tolerance_m(self, map_point, xy) -> float:
        """PICK_TOLERANCE_PX screen pixels at the map point, in grid metres."""
        step = self.canvas.mapUnitsPerPixel() * PICK_TOLERANCE_PX
        other = self.to_grid(QgsPointXY(map_point.x() + step, map_point.y()))
        return math.hypot(other[0] - xy[0], other[1] - xy[1]) if other else 0.0

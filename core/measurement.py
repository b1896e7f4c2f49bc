"""A measurement in progress: ground points in click order, closed or not.

Pure Python (no Qt): the photo dock keeps one and draws what it holds.
Points are any objects with ``x``, ``y`` (metres in the WGS 84 / UTM grid
``epsg``) and ``epsg``, such as the dock's ``GroundPoint``; lengths and
areas are those of ``core.geometry.measure``.
"""

from typing import List, Optional

from .geometry import measure


class MeasurementModel:
    """Points in click order and whether they close a polygon.

    - ``add`` appends a point; after a closed polygon it starts a new
      measurement with that point;
    - ``close`` closes the polygon (three points or more);
    - ``undo`` reopens a closed polygon, else removes the last point;
    - ``replace`` puts the same points mapped again (some may be gone): the
      polygon stays closed while it keeps three points.
    """

    def __init__(self):
        self.points: List = []
        self.closed = False

    def __len__(self) -> int:
        return len(self.points)

    @property
    def can_close(self) -> bool:
        return len(self.points) >= 3 and not self.closed

    def add(self, point):
        if self.closed:
            self.points, self.closed = [], False
        self.points.append(point)

    def close(self) -> bool:
        """Close the polygon; False (nothing changes) under three points."""
        if len(self.points) < 3:
            return False
        self.closed = True
        return True

    def undo(self):
        if self.closed:
            self.closed = False
        elif self.points:
            self.points.pop()

    def clear(self):
        self.points, self.closed = [], False

    def replace(self, points):
        self.points = list(points)
        self.closed = self.closed and len(self.points) >= 3

    @property
    def epsg(self) -> Optional[int]:
        """The grid of the points (that of the first), None without points."""
        return self.points[0].epsg if self.points else None

    def measure(self) -> Optional[measure.Measurement]:
        """Lengths and area of the points (None under two points)."""
        if len(self.points) < 2:
            return None
        return measure.measure([(p.x, p.y) for p in self.points], self.points[0].epsg,
                               self.closed)

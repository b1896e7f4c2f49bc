"""The codes shared across the layers, as enums: the method, the ground
choice, where a ground point falls in a photo, and the kind of a reference
observation.

Their values are the ones written in calibration files, project files,
layers and scripts before the enums existed (Python 3.9 is the floor:
``IntEnum`` and ``(str, Enum)``), so an enum member compares equal to its
old string or integer and stored values keep working.
"""

from enum import Enum, IntEnum


class _Text(str, Enum):
    """A text code: ``str()`` and ``format()`` give the value on every
    Python (3.11 changed them to the member's name for mixed-in enums)."""

    def __str__(self):
        return self.value


class Method(_Text):
    """How a photo is mapped: the rigorous camera model (the default) or
    the paper's method; the calibration file's ``method``."""

    RIGOROUS = "rigorous"
    PAPER = "paper"


class Ground(IntEnum):
    """Which ground pixels are mapped onto: the algorithms' ``KNOWN``
    parameter and the photo dock's ground choice (stored in projects).  The
    metadata plane ``Z = abs_alt − rel_alt``, a DEM, or a fixed Z, X or Y
    (the paper's formulas (9), (7), (8))."""

    PLANE = 0
    DEM = 1
    Z = 2
    X = 3
    Y = 4


class PixelStatus(_Text):
    """Where a ground point falls in a photo."""

    INSIDE = "inside"        # on the image, in front of the camera
    OUTSIDE = "outside"      # in front of the camera, off the image
    BEHIND = "behind"        # behind the camera
    NO_GROUND = "no ground"  # the point has no height (off the DEM)


class ObservationKind(_Text):
    """What a reference observation is: the four corners of a photo's
    footprint, or ground control points."""

    CORNER = "corner"
    GCP = "gcp"

"""The photo dock's entries in the QGIS project (scope ``DirectGeo``): the
one place that reads and writes them.

- ``calibration``: the calibration file (a project-relative path);
- ``points_gpkg``: the GeoPackage the points are appended to;
- ``control_layer``: the id of the control-point layer in use;
- the ground choice, per folder of photos: ``ground_by_folder/<key>/``
  ``folder``, ``mode``, ``dem``, ``z`` (``<key>`` is made from the folder's
  path, which the ``folder`` entry holds, project-relative);
- ``ground_mode``, ``ground_dem``, ``ground_z``: the last ground chosen, the
  choice of folders without their own — and the only ground entries of the
  projects saved before the choice was kept per folder.
"""

import hashlib
import os
from dataclasses import dataclass
from typing import Optional

from qgis.core import QgsProject

from ..core.codes import Ground

PROJECT_SCOPE = "DirectGeo"
BY_FOLDER = "ground_by_folder"


@dataclass(frozen=True)
class GroundChoice:
    """What the ground chooser shows: the mode, the DEM layer's id (DEM
    mode) and the fixed Z in metres (Z mode; None: not chosen yet)."""

    mode: Ground = Ground.PLANE
    dem_id: str = ""
    z: Optional[float] = None


def _norm(folder: str) -> str:
    return os.path.normcase(os.path.normpath(os.path.abspath(folder)))


class ProjectEntries:
    """Reads and writes the dock's entries in the current project."""

    @staticmethod
    def _project():
        return QgsProject.instance()

    # -- files -------------------------------------------------------------------
    def calibration(self) -> Optional[str]:
        project = self._project()
        value, _ = project.readEntry(PROJECT_SCOPE, "calibration", "")
        return project.readPath(value) if value else None

    def set_calibration(self, path: Optional[str]):
        project = self._project()
        project.writeEntry(PROJECT_SCOPE, "calibration", project.writePath(path) if path else "")

    def points_gpkg(self) -> Optional[str]:
        project = self._project()
        value, _ = project.readEntry(PROJECT_SCOPE, "points_gpkg", "")
        return project.readPath(value) if value else None

    def set_points_gpkg(self, path: Optional[str]):
        project = self._project()
        project.writeEntry(PROJECT_SCOPE, "points_gpkg", project.writePath(path) if path else "")

    def control_layer(self) -> str:
        value, _ = self._project().readEntry(PROJECT_SCOPE, "control_layer", "")
        return value

    def set_control_layer(self, layer_id: str):
        self._project().writeEntry(PROJECT_SCOPE, "control_layer", layer_id or "")

    # -- ground ------------------------------------------------------------------
    def ground(self, folder: Optional[str] = None) -> GroundChoice:
        """The ground chosen for ``folder``; for a folder without its own
        (or None), the last one chosen."""
        key = self._folder_key(folder, create=False) if folder else None
        group = "%s/%s/" % (BY_FOLDER, key) if key else None
        return self._read_choice(*((group + "mode", group + "dem", group + "z") if group else
                                   ("ground_mode", "ground_dem", "ground_z")))

    def set_ground(self, choice: GroundChoice, folder: Optional[str] = None):
        """Remember ``choice`` for ``folder`` (when given) and as the last one."""
        self._write_choice(choice, "ground_mode", "ground_dem", "ground_z")
        if folder:
            group = "%s/%s/" % (BY_FOLDER, self._folder_key(folder, create=True))
            self._write_choice(choice, group + "mode", group + "dem", group + "z")

    def _read_choice(self, mode_key, dem_key, z_key) -> GroundChoice:
        project = self._project()
        mode, _ = project.readNumEntry(PROJECT_SCOPE, mode_key, Ground.PLANE)
        dem_id, _ = project.readEntry(PROJECT_SCOPE, dem_key, "")
        z, has_z = project.readDoubleEntry(PROJECT_SCOPE, z_key, 0.0)
        if mode not in (Ground.PLANE, Ground.DEM, Ground.Z):
            mode = Ground.PLANE
        return GroundChoice(Ground(mode), dem_id if mode == Ground.DEM else "",
                            z if has_z and mode == Ground.Z else None)

    def _write_choice(self, choice: GroundChoice, mode_key, dem_key, z_key):
        project = self._project()
        project.writeEntry(PROJECT_SCOPE, mode_key, int(choice.mode))
        project.writeEntry(PROJECT_SCOPE, dem_key,
                           choice.dem_id if choice.mode == Ground.DEM else "")
        if choice.mode == Ground.Z and choice.z is not None:
            project.writeEntryDouble(PROJECT_SCOPE, z_key, float(choice.z))
        else:
            project.removeEntry(PROJECT_SCOPE, z_key)

    def _folder_key(self, folder: str, create: bool) -> Optional[str]:
        """The subkey of ``folder`` under BY_FOLDER (found by the folder path
        it holds); a new one when ``create``, else None when there is none."""
        project = self._project()
        wanted = _norm(folder)
        for key in project.subkeyList(PROJECT_SCOPE, BY_FOLDER):
            stored, _ = project.readEntry(PROJECT_SCOPE, "%s/%s/folder" % (BY_FOLDER, key), "")
            if stored and _norm(project.readPath(stored)) == wanted:
                return key
        if not create:
            return None
        key = "f" + hashlib.sha1(wanted.encode("utf-8")).hexdigest()[:16]
        project.writeEntry(PROJECT_SCOPE, "%s/%s/folder" % (BY_FOLDER, key),
                           project.writePath(folder))
        return key

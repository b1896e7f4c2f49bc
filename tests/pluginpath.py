"""Where things are, for the tests and the benchmarks alike: the plugin is
imported as the package ``directgeo`` from ``.build/plugins`` (a link to the
repository root), as QGIS imports it; the real drone data is in
``../shared/data``.  Importing this module sets that up (no QGIS needed)."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLUGINS = os.path.join(ROOT, ".build", "plugins")
SHARED_DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data"))

os.makedirs(PLUGINS, exist_ok=True)
if not os.path.exists(os.path.join(PLUGINS, "directgeo")):
    os.symlink(os.path.join("..", ".."), os.path.join(PLUGINS, "directgeo"))
if PLUGINS not in sys.path:
    sys.path.insert(0, PLUGINS)
os.environ.setdefault("PROJ_DATA", "/usr/share/proj")  # pyproj inside a venv

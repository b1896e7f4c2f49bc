"""Import set-up shared by the benchmark scripts: the plugin as the package
``directgeo`` (from ``.build/plugins``, as QGIS and the tests import it) and
the test helpers (photofactory, virtualdrone, scenarios)."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLUGINS = os.path.join(ROOT, ".build", "plugins")
SHARED_DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data"))

os.makedirs(PLUGINS, exist_ok=True)
if not os.path.exists(os.path.join(PLUGINS, "directgeo")):
    os.symlink(os.path.join("..", ".."), os.path.join(PLUGINS, "directgeo"))
for path in (PLUGINS, os.path.join(ROOT, "tests")):
    if path not in sys.path:
        sys.path.insert(0, path)
os.environ.setdefault("PROJ_DATA", "/usr/share/proj")  # pyproj inside a venv

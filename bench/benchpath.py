"""Import set-up shared by the benchmark scripts: the test helpers
(photofactory, virtualdrone, scenarios) on the path, and through
``tests/pluginpath.py`` the plugin as the package ``directgeo``."""

import os
import sys

_TESTS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests")
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)

from pluginpath import PLUGINS, ROOT, SHARED_DATA  # noqa: E402,F401  (re-exported)

"""Shared fixtures.  pytest-qgis starts a headless QgsApplication for the
session; the plugin is imported as the package ``directgeo`` from
``.build/plugins`` (a link to the repository root), as QGIS imports it
(``pluginpath``)."""

import json
import os
import re
import shutil
import subprocess
import tempfile
import traceback
import warnings

import pytest
from pluginpath import PLUGINS, ROOT, SHARED_DATA  # noqa: F401  (ROOT for the tests)
from qgis.core import QgsProcessingFeedback


def shared_path(*parts):
    """A path under ../shared/data, or skip the test when it is absent."""
    path = os.path.join(SHARED_DATA, *parts)
    if not os.path.exists(path):
        pytest.skip("shared test data not present: %s" % path)
    return path


_LOADED_PLUGINS = []

# The plugin's own code (not its tests): a DeprecationWarning raised while
# one of these is on the stack is ours to fix.
_PLUGIN_CODE = tuple(os.path.join(os.path.realpath(ROOT), name)
                     for name in ("core", "adapter", "algorithms", "gui", "plugin.py",
                                  "__init__.py"))
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                       "deprecations_allowed.txt"), encoding="utf-8") as _fh:
    _ALLOWED_DEPRECATIONS = [re.compile(line.strip()) for line in _fh
                             if line.strip() and not line.startswith("#")]


@pytest.fixture(autouse=True)
def no_deprecation_from_our_code():
    """Fail a test on any DeprecationWarning whose traceback passes through
    the plugin's code (QGIS and Qt APIs deprecated on newer QGIS, NumPy's
    through pyproj…), but those in tests/deprecations_allowed.txt."""
    found = []
    with warnings.catch_warnings():
        warnings.simplefilter("always", DeprecationWarning)
        warnings.simplefilter("always", PendingDeprecationWarning)
        shown = warnings.showwarning

        def check(message, category, filename, lineno, file=None, line=None):
            if issubclass(category, (DeprecationWarning, PendingDeprecationWarning)):
                text = "%s: %s" % (category.__name__, message)
                ours = [f for f in traceback.extract_stack()[:-1]
                        if os.path.realpath(f.filename).startswith(_PLUGIN_CODE)]
                if ours and not any(p.search(text) for p in _ALLOWED_DEPRECATIONS):
                    found.append("%s (from %s:%d)" % (text, ours[-1].filename,
                                                      ours[-1].lineno))
            shown(message, category, filename, lineno, file, line)

        warnings.showwarning = check
        yield found
    assert found == [], "deprecated calls in DirectGeo's code:\n" + "\n".join(found)


@pytest.fixture
def provider(qgis_processing):
    """The DirectGeo provider (``register_provider``)."""
    return register_provider()


def register_provider():
    """The DirectGeo provider, registered through the plugin's own
    initProcessing as qgis_process does (no iface) when it is not already."""
    from qgis.core import QgsApplication

    import directgeo

    registry = QgsApplication.processingRegistry()
    if registry.providerById("directgeo") is None:
        plugin = directgeo.classFactory(None)
        plugin.initProcessing()
        # As QGIS does, keep the plugin (and so the provider's Python half) alive.
        _LOADED_PLUGINS.append(plugin)
    return registry.providerById("directgeo")


@pytest.fixture
def run_alg(provider):
    """Run ``directgeo:<name>`` in-process; returns the results dict."""
    import processing
    from qgis.core import QgsProcessingContext, QgsProcessingFeedback

    def run(name, params, feedback=None):
        context = QgsProcessingContext()
        feedback = feedback or QgsProcessingFeedback()
        return processing.run("directgeo:" + name, params, context=context, feedback=feedback)

    return run


class RecordingFeedback(QgsProcessingFeedback):
    """A processing feedback that keeps what it was told."""

    def __init__(self):
        super().__init__()
        self.errors, self.warnings, self.infos = [], [], []

    def reportError(self, error, fatalError=False):
        self.errors.append(error)

    def pushWarning(self, warning):
        self.warnings.append(warning)

    def pushInfo(self, info):
        self.infos.append(info)


@pytest.fixture
def feedback():
    return RecordingFeedback()


def qgis_process_executable():
    """Debian's /usr/bin/qgis_process wrapper of QGIS 3.22 passes an option
    the binary rejects; call the binary when it is there."""
    for name in ("qgis_process.bin", "qgis_process"):
        exe = shutil.which(name) or ("/usr/bin/" + name if os.path.exists("/usr/bin/" + name)
                                     else None)
        if exe:
            return exe
    pytest.skip("qgis_process is not installed")


def qgis_process(*args, timeout=300):
    """Run qgis_process headless with the plugin enabled; returns the
    CompletedProcess (stdout, stderr as text)."""
    exe = qgis_process_executable()
    env = dict(os.environ)
    env.update(QGIS_PLUGINPATH=PLUGINS, QT_QPA_PLATFORM="offscreen",
               PROJ_DATA="/usr/share/proj",
               QGIS_CUSTOM_CONFIG_PATH=tempfile.mkdtemp(prefix="directgeo-qp-"))
    env.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="directgeo-xdg-"))
    enable = subprocess.run([exe, "plugins", "enable", "directgeo"], env=env,
                            capture_output=True, text=True, timeout=timeout)
    assert enable.returncode == 0, enable.stdout + enable.stderr
    return subprocess.run([exe, *args], env=env, capture_output=True, text=True, errors="replace",
                          timeout=timeout)


def qgis_process_json(*args, timeout=300):
    """``qgis_process --json run …``: the parsed JSON document."""
    proc = qgis_process("--json", *args, timeout=timeout)
    assert proc.returncode == 0, "qgis_process failed:\n%s\n%s" % (proc.stdout, proc.stderr)
    start = proc.stdout.find("{")
    return json.loads(proc.stdout[start:])


def pytest_addoption(parser):
    parser.addoption("--repeat", type=int, default=1, metavar="N",
                     help="run each selected test N times (to catch a rare crash)")


def pytest_generate_tests(metafunc):
    repeat = metafunc.config.getoption("--repeat")
    if repeat > 1:  # each run a test of its own, [run0] … [runN-1]
        metafunc.fixturenames.append("repeat_run")
        metafunc.parametrize("repeat_run", range(repeat), ids=lambda i: "run%d" % i)

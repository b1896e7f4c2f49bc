"""core/ is the pure library: no QGIS, Qt or GDAL anywhere under it."""

import ast
import os
import subprocess
import sys

from conftest import PLUGINS, ROOT

FORBIDDEN = ("qgis", "PyQt5", "PyQt6", "qgis.PyQt", "osgeo", "gdal", "ogr", "sip")


def test_no_forbidden_import_statement_under_core():
    offenders = []
    for folder, _, files in os.walk(os.path.join(ROOT, "core")):
        for name in files:
            if not name.endswith(".py"):
                continue
            path = os.path.join(folder, name)
            tree = ast.parse(open(path, encoding="utf-8").read(), path)
            for node in ast.walk(tree):
                modules = []
                if isinstance(node, ast.Import):
                    modules = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0:
                    modules = [node.module or ""]
                elif isinstance(node, ast.Call) and getattr(node.func, "id", "") == "__import__":
                    modules = [getattr(node.args[0], "value", "")] if node.args else []
                for module in modules:
                    if module.split(".")[0] in FORBIDDEN:
                        offenders.append("%s: %s" % (os.path.relpath(path, ROOT), module))
    assert offenders == []


def test_importing_all_of_core_loads_no_qgis_qt_or_gdal():
    code = (
        "import sys, pkgutil, importlib\n"
        "sys.path.insert(0, %r)\n"
        "import directgeo.core as core\n"
        "for m in pkgutil.iter_modules(core.__path__):\n"
        "    importlib.import_module('directgeo.core.' + m.name)\n"
        "bad = sorted(n for n in sys.modules if n.split('.')[0] in %r)\n"
        "print(','.join(bad))\n" % (PLUGINS, FORBIDDEN))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, PROJ_DATA="/usr/share/proj"))
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ""

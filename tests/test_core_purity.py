"""core/ is the pure library: no QGIS, Qt or GDAL anywhere under it, in any
of its subpackages."""

import ast
import os
import subprocess
import sys

from conftest import PLUGINS, ROOT

FORBIDDEN = ("qgis", "PyQt5", "PyQt6", "qgis.PyQt", "osgeo", "gdal", "ogr", "sip")


def forbidden_imports(top):
    """``path: module`` of every import statement under ``top`` (recursively)
    that names a forbidden module."""
    offenders = []
    for folder, _, files in os.walk(top):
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
                        offenders.append("%s: %s" % (os.path.relpath(path, top), module))
    return offenders


def test_no_forbidden_import_statement_under_core():
    assert forbidden_imports(os.path.join(ROOT, "core")) == []


def test_a_planted_import_deep_in_a_subpackage_is_found(tmp_path):
    deep = tmp_path / "core" / "geometry" / "inner"
    deep.mkdir(parents=True)
    (deep / "planted.py").write_text("def f():\n    import qgis.core\n")
    (tmp_path / "core" / "clean.py").write_text("import numpy\n")
    assert forbidden_imports(str(tmp_path / "core")) == [
        os.path.join("geometry", "inner", "planted.py") + ": qgis.core"]


def test_importing_all_of_core_loads_no_qgis_qt_or_gdal():
    code = (
        "import sys, pkgutil, importlib\n"
        "sys.path.insert(0, %r)\n"
        "import directgeo.core as core\n"
        "names = [m.name for m in pkgutil.walk_packages(core.__path__, 'directgeo.core.')]\n"
        "for name in names:\n"
        "    importlib.import_module(name)\n"
        "assert len(names) > 20, names\n"
        "bad = sorted(n for n in sys.modules if n.split('.')[0] in %r)\n"
        "print(','.join(bad))\n" % (PLUGINS, FORBIDDEN))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, PROJ_DATA="/usr/share/proj"))
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ""

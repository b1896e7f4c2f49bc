"""Ready for QGIS 4 (Qt 6): every Qt name the plugin imports through
``qgis.PyQt`` exists in PyQt6 under the module QGIS's Qt 6 shim takes it
from (``qgis/PyQt/PyQt6/<Module>.py``: ``from PyQt6.<Module> import *``), and
every attribute chain on a Qt name (``Qt.ItemDataRole.UserRole``,
``QFileDialog.Option.DontConfirmOverwrite``) resolves there — so an
unscoped enum (``Qt.UserRole``) or a Qt 5-only method (``exec_``) fails.
An import inside ``try … except ImportError`` passes when one of its
alternatives does; a line marked ``# Qt 5 only`` (a branch Qt 6 never takes)
is not checked.  PyQt6 comes from .venv-qt6 (``make setup``)."""

import ast
import json
import os
import subprocess

import pytest
from conftest import ROOT

PLUGIN_CODE = ("adapter", "algorithms", "gui", "plugin.py", "__init__.py")
QT6_PYTHON = os.path.join(ROOT, ".venv-qt6", "bin", "python")


def plugin_files():
    for name in PLUGIN_CODE:
        path = os.path.join(ROOT, name)
        if os.path.isfile(path):
            yield path
        for folder, _, files in os.walk(path):
            yield from (os.path.join(folder, f) for f in sorted(files) if f.endswith(".py"))


def qt_uses(path):
    """(imports, chains): imports as [(alternatives [(module, name)], line)];
    chains as [(module, name, attributes, line)] of attribute access on an
    imported Qt name."""
    text = open(path, encoding="utf-8").read()
    qt5_only = {i + 1 for i, line in enumerate(text.splitlines()) if "# Qt 5 only" in line}
    tree = ast.parse(text, path)
    fallback = {}  # ImportFrom node → its try's alternatives
    for node in ast.walk(tree):
        if isinstance(node, ast.Try) and any(
                getattr(h.type, "id", "") == "ImportError" for h in node.handlers):
            group = [n for part in [node.body] + [h.body for h in node.handlers] for n in part
                     if isinstance(n, ast.ImportFrom)]
            for n in group:
                fallback[n] = group
    names, imports = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("qgis.PyQt"):
            module = node.module[len("qgis.PyQt"):].lstrip(".")
            for alias in node.names:
                names[alias.asname or alias.name] = (module, alias.name)
            group = fallback.get(node, [node])
            alternatives = [(g.module[len("qgis.PyQt"):].lstrip("."), a.name)
                            for g in group for a in g.names
                            if any(a.name == b.name for b in node.names)]
            imports += [([alt for alt in alternatives if alt[1] == alias.name], node.lineno)
                        for alias in node.names]
    chains = []
    for node in ast.walk(tree):  # every chain and its prefixes: each must resolve
        if isinstance(node, ast.Attribute):
            attrs, base = [], node
            while isinstance(base, ast.Attribute):
                attrs.insert(0, base.attr)
                base = base.value
            if isinstance(base, ast.Name) and base.id in names and node.lineno not in qt5_only:
                chains.append((*names[base.id], attrs, node.lineno))
    return imports, chains


CHECK = r"""
import importlib, json, sys
problems = []
def resolve(module, name):
    mod = importlib.import_module("PyQt6" + ("." + module if module else ""))
    return getattr(mod, name)
for item in json.load(sys.stdin):
    if item["kind"] == "import":
        ok = False
        for module, name in item["alternatives"]:
            try:
                resolve(module, name); ok = True
            except (ImportError, AttributeError):
                pass
        if not ok:
            problems.append("%s:%d: %s" % (item["path"], item["line"], item["alternatives"]))
    else:
        try:
            obj = resolve(item["module"], item["name"])
        except (ImportError, AttributeError):
            continue  # the import check reports it
        for attr in item["attrs"]:
            if not hasattr(obj, attr):
                problems.append("%s:%d: %s.%s has no %s" % (item["path"], item["line"],
                                item["module"], item["name"], ".".join(item["attrs"])))
                break
            obj = getattr(obj, attr)
            if callable(obj) and not isinstance(obj, type) and not hasattr(obj, "__members__"):
                break  # a method: what it returns is not known here
print(json.dumps(problems))
"""


def test_every_qt_name_exists_in_pyqt6():
    if not os.path.exists(QT6_PYTHON):
        pytest.skip("no .venv-qt6 (make setup makes it)")
    items = []
    for path in plugin_files():
        imports, chains = qt_uses(path)
        rel = os.path.relpath(path, ROOT)
        items += [{"kind": "import", "path": rel, "line": line, "alternatives": alts}
                  for alts, line in imports]
        items += [{"kind": "chain", "path": rel, "line": line, "module": m, "name": n,
                   "attrs": attrs} for m, n, attrs, line in chains]
    assert len(items) > 50
    out = subprocess.run([QT6_PYTHON, "-c", CHECK], input=json.dumps(items),
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == []


def test_the_check_finds_a_qt5_only_idiom(tmp_path):
    """The same check on planted Qt 5 code: an unscoped enum, exec_, a
    class that moved."""
    if not os.path.exists(QT6_PYTHON):
        pytest.skip("no .venv-qt6 (make setup makes it)")
    planted = tmp_path / "old.py"
    planted.write_text("from qgis.PyQt.QtCore import Qt\n"
                       "from qgis.PyQt.QtWidgets import QAction, QDialog\n"
                       "x = Qt.UserRole\ny = Qt.ItemDataRole.UserRole\nQDialog.exec_\n")
    imports, chains = qt_uses(str(planted))
    items = [{"kind": "import", "path": "old.py", "line": line, "alternatives": alts}
             for alts, line in imports]
    items += [{"kind": "chain", "path": "old.py", "line": line, "module": m, "name": n,
               "attrs": attrs} for m, n, attrs, line in chains]
    out = subprocess.run([QT6_PYTHON, "-c", CHECK], input=json.dumps(items),
                         capture_output=True, text=True)
    problems = json.loads(out.stdout)
    assert len(problems) == 3, problems
    assert any("QAction" in p for p in problems)
    assert any("UserRole" in p and "ItemDataRole" not in p for p in problems)
    assert any("exec_" in p for p in problems)

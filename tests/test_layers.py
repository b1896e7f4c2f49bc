"""The layers are folders, and each imports only what is below it
(core/__init__.py states them):

- core: ``errors``/``codes`` ← ``geometry`` ← ``io`` (of geometry only
  ``geodesy``), ``rigorous``, ``paper`` (geometry only) ← the top modules
  (``mapping``, ``georeference``, ``report``, ``calibration_run``);
- ``adapter`` (QGIS helpers) on core; ``algorithms`` and ``gui`` on adapter
  and core, never on each other, and no algorithm module on another (the
  provider registers them all; ``base`` is their shared base class);
- ``plugin.py`` on top of everything.
"""

import ast
import os

from conftest import ROOT

CODE_FOLDERS = ("core", "adapter", "algorithms", "gui")
CORE_BASE = ("core.errors", "core.codes")
CORE_MIDDLE = ("geometry", "io", "rigorous", "paper")


def layer(module: str) -> str:
    """The layer of a plugin module given by its dotted name below the
    package (``core.io.jpeg``, ``algorithms.base``, ``plugin``)."""
    parts = module.split(".")
    if module in CORE_BASE:
        return "core.base"
    if parts[0] == "core":
        return "core." + parts[1] if len(parts) > 1 and parts[1] in CORE_MIDDLE else "core.top"
    if parts[0] in ("adapter", "algorithms", "gui"):
        return parts[0]
    return "plugin"


ALLOWED = {
    "core.base": {"core.base"},
    "core.geometry": {"core.base", "core.geometry"},
    "core.io": {"core.base", "core.io"},           # and core.geometry.geodesy, see below
    "core.rigorous": {"core.base", "core.geometry", "core.rigorous"},
    "core.paper": {"core.base", "core.geometry", "core.paper"},
    "core.top": {"core.base", "core.geometry", "core.io", "core.rigorous", "core.paper",
                 "core.top"},
}
CORE = set(ALLOWED)
ALLOWED.update({
    "adapter": CORE | {"adapter"},
    "algorithms": CORE | {"adapter", "algorithms"},
    "gui": CORE | {"adapter", "gui"},
    "plugin": CORE | {"adapter", "algorithms", "gui", "plugin"},
})


def module_name(root, path) -> str:
    rel = os.path.relpath(path, root)[:-3].replace(os.sep, ".")
    return rel[:-len(".__init__")] if rel.endswith(".__init__") else rel


def imports_of(root, path):
    """The plugin modules ``path`` imports, as dotted names below the package."""
    here = module_name(root, path)
    package = here if path.endswith("__init__.py") else here.rpartition(".")[0]
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".") if package else []
                base = base[:len(base) - (node.level - 1)] if node.level > 1 else base
                target = ".".join(base + ([node.module] if node.module else []))
            elif (node.module or "").startswith("directgeo."):
                target = node.module[len("directgeo."):]
            else:
                continue
            # ``from .x import a``: a may be a module of x (``from . import mapping``).
            for alias in node.names:
                candidate = (target + "." if target else "") + alias.name
                exists = any(os.path.exists(os.path.join(root, *candidate.split(".")) + ext)
                             for ext in (".py", os.sep + "__init__.py"))
                found.append(candidate if exists else target)
        elif isinstance(node, ast.Import):
            found += [a.name[len("directgeo."):] for a in node.names
                      if a.name.startswith("directgeo.")]
    return here, [m for m in found if m]


def violations(root):
    """``importer -> imported`` for every import that breaks the layers."""
    bad = []
    paths = [os.path.join(root, "plugin.py")]
    for folder in CODE_FOLDERS:
        for dirpath, _, files in os.walk(os.path.join(root, folder)):
            paths += [os.path.join(dirpath, f) for f in files if f.endswith(".py")]
    for path in paths:
        if not os.path.exists(path):
            continue
        here, targets = imports_of(root, path)
        source = layer(here)
        for target in targets:
            kind = layer(target)
            ok = kind in ALLOWED[source]
            if source == "core.io" and kind == "core.geometry":
                ok = target == "core.geometry.geodesy"
            if source == "algorithms" and kind == "algorithms" and here != "algorithms.provider":
                ok = target in ("algorithms", "algorithms.base")
            if not ok:
                bad.append("%s -> %s" % (here, target))
    return sorted(set(bad))


def test_every_import_respects_the_layers():
    assert violations(ROOT) == []


def test_a_planted_import_across_the_layers_is_found(tmp_path):
    def plant(rel, text):
        path = tmp_path.joinpath(*rel.split("/"))
        path.parent.mkdir(parents=True, exist_ok=True)
        for parent in list(path.parents)[:-1]:
            if parent != tmp_path and str(parent).startswith(str(tmp_path)):
                init = parent / "__init__.py"
                if not init.exists():
                    init.write_text("")
        path.write_text(text)

    plant("core/rigorous/calibration.py", "x = 1\n")
    plant("core/geometry/geodesy.py", "x = 1\n")
    plant("core/geometry/camera.py", "x = 1\n")
    plant("core/mapping.py", "x = 1\n")
    plant("core/io/metadata.py", "from ..geometry import geodesy\n"
          "from ..rigorous import calibration\nfrom ..geometry.camera import x\n")
    plant("core/paper/views.py", "from .. import mapping\n")
    plant("algorithms/footprints.py", "from .base import x\nfrom .calibrate import y\n")
    plant("algorithms/calibrate.py", "y = 1\n")
    plant("algorithms/base.py", "x = 1\n")
    plant("gui/photo_dock.py", "from ..algorithms import base\n")
    plant("plugin.py", "from .gui import photo_dock\n")
    assert violations(str(tmp_path)) == [
        "algorithms.footprints -> algorithms.calibrate",
        "core.io.metadata -> core.geometry.camera",
        "core.io.metadata -> core.rigorous.calibration",
        "core.paper.views -> core.mapping",
        "gui.photo_dock -> algorithms.base",
    ]

"""The installable ZIP: plugin files only, and a working bundled exifread."""

import configparser
import os
import re
import subprocess
import sys
import zipfile

from conftest import ROOT

HIDE_SYSTEM_EXIFREAD = """
import importlib.abc, importlib.machinery, sys
class HideSystemExifread(importlib.abc.MetaPathFinder):
    # Find 'exifread' only outside the system site-packages, as on a QGIS without it.
    def find_spec(self, name, path=None, target=None):
        if name != "exifread":
            return None
        dirs = [p for p in sys.path if "-packages" not in p]
        return importlib.machinery.PathFinder.find_spec(name, dirs) or _missing(name)
def _missing(name):
    raise ModuleNotFoundError("No module named %r" % name)
sys.meta_path.insert(0, HideSystemExifread())
"""


def test_zip_contents_and_bundled_exifread(tmp_path):
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "make_zip.py"),
                          "--output", str(tmp_path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    target = out.stdout.strip()
    names = zipfile.ZipFile(target).namelist()
    assert "directgeo/metadata.txt" in names
    assert "directgeo/__init__.py" in names
    assert "directgeo/core/io/metadata.py" in names
    assert "directgeo/adapter/messages.py" in names
    assert "directgeo/ext-libs/exifread/__init__.py" in names
    assert "directgeo/i18n/directgeo_ru.qm" in names  # compiled from i18n/directgeo_ru.ts
    assert not [n for n in names
                if n.startswith(("directgeo/tests", "directgeo/.", "directgeo/tools"))]
    assert not [n for n in names if "__pycache__" in n]

    zipfile.ZipFile(target).extractall(tmp_path / "plugins")
    code = HIDE_SYSTEM_EXIFREAD + (
        "sys.path.insert(0, %r)\n"
        "import directgeo\n"
        "from directgeo.core.io.metadata import read_photo\n"
        "from directgeo.algorithms.provider import DirectGeoProvider\n"
        "import exifread\n"
        "print(exifread.__file__)\n" % str(tmp_path / "plugins"))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, PROJ_DATA="/usr/share/proj"))
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().startswith(str(tmp_path / "plugins" / "directgeo" / "ext-libs"))


# What the QGIS plugin repository (plugins.qgis.org) checks on upload and
# can be checked offline: one top folder named like a Python package, the
# metadata it requires, a licence, nothing compiled or cached, the size.
REQUIRED_METADATA = ("name", "qgisMinimumVersion", "description", "about", "version", "author",
                     "email", "repository", "tracker")
MAX_UPLOAD_BYTES = 25 * 1024 * 1024
COMPILED = (".pyc", ".pyo", ".pyd", ".so", ".dll", ".dylib", ".exe", ".o", ".a", ".class")


def test_the_zip_meets_the_plugin_repository_upload_rules(tmp_path):
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "make_zip.py"),
                          "--output", str(tmp_path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    target = out.stdout.strip()
    assert os.path.getsize(target) < MAX_UPLOAD_BYTES
    archive = zipfile.ZipFile(target)
    names = archive.namelist()
    tops = {n.split("/", 1)[0] for n in names}
    assert tops == {"directgeo"} and re.match(r"^[A-Za-z][A-Za-z0-9_]*$", "directgeo")
    assert "directgeo/LICENSE" in names
    assert "GNU GENERAL PUBLIC LICENSE" in archive.read("directgeo/LICENSE").decode()
    assert "directgeo/ext-libs/exifread/LICENSE.txt" in names
    assert not [n for n in names if n.endswith(COMPILED) or "__pycache__" in n
                or "/." in n or n.startswith("__MACOSX")]
    meta = configparser.ConfigParser()
    meta.read_string(archive.read("directgeo/metadata.txt").decode("utf-8"))
    general = meta["general"]
    assert [k for k in REQUIRED_METADATA if not general.get(k, "").strip()] == []
    assert re.match(r"^\d+\.\d+(\.\d+)?$", general["version"])
    assert general["supportsQt6"] == "True" and general["qgisMaximumVersion"] == "4.99"
    assert general["changelog"].strip().startswith(general["version"])

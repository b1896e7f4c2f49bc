"""Build the installable plugin ZIP: dist/directgeo-<version>.zip.

Contains the plugin as QGIS installs it (a top-level ``directgeo/`` folder)
without tests, tools or development files, the translations compiled from
i18n/*.ts (``lrelease``) as ``directgeo/i18n/*.qm``, and bundles exifread
(pure Python) under ``directgeo/ext-libs`` for QGIS installations that lack it.
"""

import argparse
import configparser
import os
import sys
import tempfile
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import translations  # noqa: E402  (tools/translations.py)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INCLUDE = ("__init__.py", "plugin.py", "metadata.txt", "README.md", "LICENSE",
           "adapter", "algorithms", "core", "gui", "icons")


def plugin_files():
    for name in INCLUDE:
        path = os.path.join(ROOT, name)
        if os.path.isfile(path):
            yield path, name
        elif os.path.isdir(path):
            for folder, dirs, files in os.walk(path):
                dirs[:] = sorted(d for d in dirs if d != "__pycache__")
                for f in sorted(files):
                    if not f.endswith((".pyc", ".pyo")):
                        full = os.path.join(folder, f)
                        yield full, os.path.relpath(full, ROOT)


EXIFREAD_LICENSE = os.path.join(ROOT, "tools", "licenses", "exifread-LICENSE.txt")


def exifread_files():
    """The bundled exifread and its licence (BSD-3-clause), which it must travel with."""
    import exifread
    yield EXIFREAD_LICENSE, os.path.join("ext-libs", "exifread", "LICENSE.txt")
    base = os.path.dirname(exifread.__file__)
    for folder, dirs, files in os.walk(base):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for f in sorted(files):
            if f.endswith(".py"):
                full = os.path.join(folder, f)
                yield full, os.path.join("ext-libs", "exifread", os.path.relpath(full, base))


def build(output_dir: str) -> str:
    meta = configparser.ConfigParser()
    meta.read(os.path.join(ROOT, "metadata.txt"))
    version = meta["general"]["version"]
    os.makedirs(output_dir, exist_ok=True)
    target = os.path.join(output_dir, "directgeo-%s.zip" % version)
    with tempfile.TemporaryDirectory() as qm_dir, \
            zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as zf:
        qm_files = [(qm, os.path.join("i18n", os.path.basename(qm)))
                    for qm in translations.release_all(qm_dir)]
        for full, rel in list(plugin_files()) + qm_files + list(exifread_files()):
            zf.write(full, os.path.join("directgeo", rel))
    return target


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", default=os.path.join(ROOT, "dist"))
    print(build(parser.parse_args().output))

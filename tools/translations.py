"""The plugin's translations: which sources hold its strings, extracting them
(``pylupdate5``, Debian's pyqt5-dev-tools) into a .ts and compiling a .ts to
the .qm QGIS loads (``lrelease``, qttools5-dev-tools).

    python tools/translations.py update   # make ts: refresh i18n/*.ts, translations kept
    python tools/translations.py release OUT_DIR   # the .qm files into OUT_DIR
    python tools/translations.py status   # per .ts: source strings now, translated

Used by ``make ts``, ``tools/make_zip.py`` and tests/test_translations.py.
"""

import glob
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
I18N_DIR = os.path.join(ROOT, "i18n")
SOURCE_DIRS = ("adapter", "algorithms", "core", "gui")
# pylupdate5 encodes paths with the locale's encoding: "C" is not one.
TOOL_ENV = dict(os.environ, LC_ALL="C.UTF-8", LANG="C.UTF-8")


def sources():
    """Every Python file of the plugin, relative to ROOT, sorted."""
    files = ["plugin.py"]
    for folder in SOURCE_DIRS:
        files += sorted(os.path.relpath(p, ROOT) for p in
                        glob.glob(os.path.join(ROOT, folder, "**", "*.py"), recursive=True))
    return files


def ts_files():
    return sorted(glob.glob(os.path.join(I18N_DIR, "directgeo_*.ts")))


def tool(name: str):
    """The path of a tool, or None; lrelease also where Debian keeps Qt 5's."""
    found = shutil.which(name)
    if found is None and name == "lrelease" and os.path.exists("/usr/lib/qt5/bin/lrelease"):
        found = "/usr/lib/qt5/bin/lrelease"
    return found


def extract(ts_path: str, no_obsolete: bool = True):
    """Run pylupdate5 over the sources into ``ts_path`` (an existing file keeps
    its translations; strings gone from the sources are dropped)."""
    command = [tool("pylupdate5") or "pylupdate5"] + (["-noobsolete"] if no_obsolete else []) \
        + sources() + ["-ts", ts_path]
    subprocess.run(command, cwd=ROOT, env=TOOL_ENV, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def release(ts_path: str, qm_path: str):
    """Compile ``ts_path`` into ``qm_path`` (unfinished messages left out)."""
    subprocess.run([tool("lrelease") or "lrelease", "-silent", ts_path, "-qm", qm_path],
                   env=TOOL_ENV, check=True)


def release_all(out_dir: str):
    """Every i18n/*.ts compiled into ``out_dir``; the .qm paths."""
    os.makedirs(out_dir, exist_ok=True)
    done = []
    for ts in ts_files():
        qm = os.path.join(out_dir, os.path.splitext(os.path.basename(ts))[0] + ".qm")
        release(ts, qm)
        done.append(qm)
    return done


def messages(ts_path: str):
    """{(context, source): (translation, finished)} of a .ts file."""
    found = {}
    for context in ET.parse(ts_path).getroot().iter("context"):
        name = context.findtext("name")
        for message in context.iter("message"):
            translation = message.find("translation")
            finished = translation.get("type") not in ("unfinished", "obsolete", "vanished")
            found[(name, message.findtext("source"))] = (translation.text or "", finished)
    return found


def status():
    """Lines "<file>: N source strings, M translated": N what pylupdate5 finds
    in the sources now, M those the file translates (finished, not empty)."""
    with tempfile.TemporaryDirectory() as folder:
        extracted = os.path.join(folder, "extracted.ts")
        extract(extracted)
        sources = set(messages(extracted))
    lines = []
    for ts in ts_files():
        known = messages(ts)
        done = [key for key in sources if known.get(key, ("", False))[1] and known[key][0]]
        lines.append("%s: %d source strings (%d distinct texts), %d translated" % (
            os.path.relpath(ts, ROOT), len(sources), len({s for _, s in sources}), len(done)))
    return lines


if __name__ == "__main__":
    if sys.argv[1:2] == ["update"]:
        for ts in ts_files():
            extract(ts)
            print(os.path.relpath(ts, ROOT))
    elif sys.argv[1:2] == ["release"] and len(sys.argv) == 3:
        print("\n".join(release_all(sys.argv[2])))
    elif sys.argv[1:2] == ["status"]:
        print("\n".join(status()))
    else:
        sys.exit(__doc__)

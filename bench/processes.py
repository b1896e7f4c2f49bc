"""Timing whole processes for the benchmarks that race ``qgis_process``
against another program (bench_vs_orthority, bench_scaling,
bench_streaming)."""

import compileall
import os
import shutil
import subprocess
import sys
import tempfile
import time


def timed(command, env=None, cwd=None):
    """Run a command: (wall seconds, peak RSS MB, CPU seconds: user + system,
    all its threads); exits with its output's tail when it fails."""
    start = time.perf_counter()
    proc = subprocess.Popen(command, env=env, cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    proc.stdout.close()
    if os.waitstatus_to_exitcode(status):
        sys.exit("%s failed:\n%s" % (" ".join(command[:3]),
                                     out.decode(errors="replace")[-3000:]))
    return elapsed, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime


def qgis_process_binary():
    """The working qgis_process (Debian 12's wrapper needs ``.bin``), or None."""
    for name in ("qgis_process.bin", "qgis_process"):
        path = shutil.which(name) or ("/usr/bin/" + name if os.path.exists("/usr/bin/" + name)
                                      else None)
        if path:
            return path
    return None


def compile_plugins(plugins):
    """Compile the Python of the plugins in the folder ``plugins`` into
    their ``__pycache__``, as QGIS does into a user's profile the first
    time it imports them: a sandbox may set PYTHONDONTWRITEBYTECODE, and
    then every qgis_process would compile the plugin from source (0.07–0.1 s
    of each start here) while orthority's venv was compiled by pip.  QGIS's
    own Processing stays as Debian ships it, uncompiled in a folder its
    users cannot write (0.15 s of each start, theirs too).  Hidden folders
    (a venv, the build) are left out."""
    for name in sorted(os.listdir(plugins)):
        for folder, dirs, files in os.walk(os.path.join(plugins, name)):
            dirs[:] = [d for d in dirs if not d.startswith(".") and d != "__pycache__"]
            for f in files:
                if f.endswith(".py"):
                    compileall.compile_file(os.path.join(folder, f), quiet=1)


def qgis_env(plugins):
    """The environment of a headless qgis_process with ``plugins`` on its
    plugin path (compiled: ``compile_plugins``) and a fresh profile."""
    env = dict(os.environ)
    env.update(QGIS_PLUGINPATH=plugins,
               QT_QPA_PLATFORM="offscreen", PROJ_DATA="/usr/share/proj",
               QGIS_CUSTOM_CONFIG_PATH=tempfile.mkdtemp(prefix="directgeo-bench-qgis-"))
    env.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="directgeo-bench-xdg-"))
    compile_plugins(plugins)
    return env

"""Timing whole processes for the benchmarks that race ``qgis_process``
against another program (bench_vs_orthority, bench_scaling,
bench_streaming)."""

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


def as_installed(env):
    """``env`` with Python's bytecode cached, as on a user's machine: pip
    compiles a venv's modules (orthority's) when it installs them and
    QGIS compiles a plugin's into its profile on first import, but a
    sandbox may set PYTHONDONTWRITEBYTECODE, and then every qgis_process
    compiles the plugin and QGIS's Processing from source (0.2–0.25 s of
    each start here).  The cache goes to a folder of its own
    (PYTHONPYCACHEPREFIX), filled by each benchmark's untimed first run."""
    env = {k: v for k, v in env.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = tempfile.mkdtemp(prefix="directgeo-bench-pycache-")
    return env


def qgis_env(plugins):
    """The environment of a headless qgis_process with ``plugins`` on its
    plugin path, a fresh profile and the bytecode cached (``as_installed``)."""
    env = dict(os.environ)
    env.update(QGIS_PLUGINPATH=plugins,
               QT_QPA_PLATFORM="offscreen", PROJ_DATA="/usr/share/proj",
               QGIS_CUSTOM_CONFIG_PATH=tempfile.mkdtemp(prefix="directgeo-bench-qgis-"))
    env.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="directgeo-bench-xdg-"))
    return as_installed(env)

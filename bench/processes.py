"""Timing whole processes for the benchmarks that race ``qgis_process``
against another program (bench_vs_orthority, bench_scaling,
bench_streaming)."""

import os
import shutil
import subprocess
import sys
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

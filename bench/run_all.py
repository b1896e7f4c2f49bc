"""`make bench`: every benchmark in bench/, one after the other.

Each script prints its figures and exits non-zero when it misses its
target.  bench_projection.py runs in .venv-bench (cameratransform's venv,
made by `make bench`); the others in the interpreter running this script
(bench_vs_orthority.py runs orthority from .venv-orthority itself).
"""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BENCH_VENV_PYTHON = os.path.join(ROOT, ".venv-bench", "bin", "python")
SCRIPTS = ["bench_metadata.py", "bench_footprints.py", "bench_projection.py",
           "bench_calibration.py", "bench_paper.py", "bench_georeference.py",
           "bench_photo_dock.py", "accuracy.py", "p4rtk_attitudes.py", "flight_biases.py",
           "uncertainty.py", "bench_vs_orthority.py", "bench_scaling.py",
           "bench_streaming.py"]
OWN_VENV = {"bench_projection.py"}


def main():
    failed = []
    for name in SCRIPTS:
        python = sys.executable
        if name in OWN_VENV and os.path.exists(BENCH_VENV_PYTHON):
            python = BENCH_VENV_PYTHON
        print("== %s" % name, flush=True)
        if subprocess.run([python, os.path.join(HERE, name)]).returncode:
            failed.append(name)
    if failed:
        sys.exit("missed their targets or failed: %s" % ", ".join(failed))


if __name__ == "__main__":
    main()

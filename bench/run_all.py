"""`make bench`: every benchmark in bench/, one after the other."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = ["bench_paper.py", "accuracy.py", "bench_metadata.py"]


def main():
    failed = []
    for name in SCRIPTS:
        print("== %s" % name, flush=True)
        if subprocess.run([sys.executable, os.path.join(HERE, name)]).returncode:
            failed.append(name)
    if failed:
        sys.exit("failed: %s" % ", ".join(failed))


if __name__ == "__main__":
    main()

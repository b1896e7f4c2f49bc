"""Writing a run's files: all of them or none.

Each text goes to a temporary file beside its target (same folder, so the
rename cannot cross file systems), flushed to disk; only when every one is
written are they renamed over their targets, each rename atomic.  A failure
before that leaves every target as it was and removes the temporaries: no
half-written calibration, no report without its calibration.
"""

import os
import tempfile
from typing import Sequence, Tuple

from ..errors import QT_TRANSLATE_NOOP, OutputError


def write_texts(files: Sequence[Tuple[str, str]]) -> None:
    """Write each ``(path, text)`` (UTF-8) so that all land or none does;
    OutputError names the file that could not be written."""
    written = []
    try:
        for path, text in files:
            folder = os.path.dirname(os.path.abspath(path))
            try:
                fd, tmp = tempfile.mkstemp(prefix=".directgeo-", suffix=".tmp", dir=folder)
                written.append((tmp, path))
                os.chmod(tmp, _new_file_mode())  # mkstemp's 0600 would hide it from others
                with os.fdopen(fd, "w", encoding="utf-8") as fh:
                    fh.write(text)
                    fh.flush()
                    os.fsync(fh.fileno())
            except OSError as err:
                raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot write {0}: {1}"), path,
                                  err.strerror or err) from None
        for tmp, path in written:
            try:
                os.replace(tmp, path)
            except OSError as err:
                raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot write {0}: {1}"), path,
                                  err.strerror or err) from None
    finally:
        for tmp, _ in written:
            if os.path.exists(tmp):
                os.unlink(tmp)


def _new_file_mode() -> int:
    """The mode a new file gets from open(): 0666 less the process's umask
    (read from /proc where it can be, as setting it to read it would race
    with other threads)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return 0o666 & ~int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask

"""Finding photos on disk and matching them by name.

Photos are matched to reference features and pixel rows by file name,
case-insensitively and with or without the extension (``DJI_0001.JPG``,
``dji_0001`` and ``DJI_0001.jpeg`` are the same photo).
"""

import os
from typing import Dict, Iterable, List, Tuple

from ..errors import QT_TRANSLATE_NOOP, PhotoFolderError

PHOTO_EXTENSIONS = (".jpg", ".jpeg")


def photo_key(name: str) -> str:
    """The matching key of a photo name or path: base name, lower case,
    without a JPEG extension."""
    base = os.path.basename(str(name).strip().replace("\\", "/"))
    stem, ext = os.path.splitext(base)
    if ext.lower() in PHOTO_EXTENSIONS:
        base = stem
    return base.lower()


def list_photos(path: str, recursive: bool = False) -> List[str]:
    """JPEG files of a folder (sorted, optionally with sub-folders), or
    ``[path]`` when ``path`` is not a folder.  Every entry named like a JPEG
    that is not a folder is listed, also one that cannot be a photo (a broken
    link, a pipe): reading it then says why, instead of the photo silently
    missing.  Raises ``PhotoFolderError`` (a ``FileNotFoundError``) naming
    the path when it does not exist."""
    if os.path.isdir(path):
        found = []
        if recursive:
            for root, dirs, files in os.walk(path):
                dirs.sort()
                found.extend(os.path.join(root, f) for f in sorted(files) if _is_photo(f))
        else:
            with os.scandir(path) as entries:
                found = sorted(e.path for e in entries if _is_photo(e.name) and not e.is_dir())
        return found
    if os.path.lexists(path):
        return [path]
    raise PhotoFolderError(QT_TRANSLATE_NOOP("core", "no such photo or folder: {0}"), path)


def _is_photo(name: str) -> bool:
    return name.lower().endswith(PHOTO_EXTENSIONS) and not name.startswith("._")


def index_by_key(paths: Iterable[str]) -> Tuple[Dict[str, str], List[Tuple[str, str]]]:
    """``{photo_key: path}`` for the paths and the list of (dropped, kept)
    pairs whose keys collide (the same name in two sub-folders): the first
    path in sorted order is kept."""
    index: Dict[str, str] = {}
    duplicates = []
    for path in paths:
        key = photo_key(path)
        if key in index:
            duplicates.append((path, index[key]))
        else:
            index[key] = path
    return index, duplicates


def common_folder(paths) -> str:
    """The folder holding all ``paths`` ("" when there is none, e.g. paths
    on two Windows drives), for naming photos by relative path."""
    try:
        return os.path.commonpath({os.path.dirname(p) for p in paths}) if paths else ""
    except ValueError:  # os.path.commonpath: no common folder (other drives, relative paths)
        return ""

"""Finding photos on disk and matching them by name.

Photos are matched to reference features and pixel rows by file name,
case-insensitively and with or without the extension (``DJI_0001.JPG``,
``dji_0001`` and ``DJI_0001.jpeg`` are the same photo).
"""

import os
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from ..errors import QT_TRANSLATE_NOOP, DirectGeoError, PhotoFolderError

PHOTO_EXTENSIONS = (".jpg", ".jpeg")


def photo_key(name: str) -> str:
    """The matching key of a photo name or path: base name, lower case,
    without a JPEG extension."""
    base = os.path.basename(str(name).strip().replace("\\", "/"))
    stem, ext = os.path.splitext(base)
    if ext.lower() in PHOTO_EXTENSIONS:
        base = stem
    return base.lower()


def list_photos(path: str, recursive: bool = False, skipped: Optional[list] = None) -> List[str]:
    """JPEG files of a folder (sorted by name; with ``recursive`` the
    sub-folders' after the folder's own, depth first), or ``[path]`` when
    ``path`` is not a folder.  Every entry named like a JPEG that is not a
    folder is listed, also one that cannot be a photo (a broken link, a
    pipe): reading it then says why, instead of the photo silently missing.

    The walk never dies because of one entry: a sub-folder that cannot be
    read, or a link back to a folder already searched (a loop), is left out
    and appended to ``skipped`` as ``(path, reason)`` (a ``DirectGeoError``);
    it is iterative, so a tree of any depth is walked.  Raises
    ``PhotoFolderError`` (a ``FileNotFoundError``) naming the path when it
    does not exist or the folder itself cannot be read."""
    if os.path.isdir(path):
        return _walk(path, recursive, [] if skipped is None else skipped)
    if os.path.lexists(path):
        return [path]
    raise PhotoFolderError(QT_TRANSLATE_NOOP("core", "no such photo or folder: {0}"), path)


def _walk(top: str, recursive: bool, skipped: list) -> List[str]:
    found = []
    seen = set()       # (device, inode) of the folders searched: links may loop
    stack = [top]
    while stack:
        folder = stack.pop()
        try:
            status = os.stat(folder)
            with os.scandir(folder) as listing:
                entries = sorted(listing, key=lambda e: e.name)
        except OSError as err:
            if folder == top:
                raise PhotoFolderError(QT_TRANSLATE_NOOP(
                    "core", "cannot read the folder {0} ({1})"), top, err.strerror or err) from None
            skipped.append((folder, DirectGeoError(QT_TRANSLATE_NOOP(
                "core", "cannot read the folder ({0})"), err.strerror or err)))
            continue
        key = (status.st_dev, status.st_ino)
        if key in seen:
            skipped.append((folder, DirectGeoError(QT_TRANSLATE_NOOP(
                "core", "a link to a folder already searched (not searched again)"))))
            continue
        seen.add(key)
        subfolders = []
        for entry in entries:
            try:
                is_folder = entry.is_dir()  # follows links
            except OSError:
                is_folder = False           # unreadable: listed when named like a photo
            if is_folder:
                if recursive:
                    subfolders.append(entry.path)
            elif _is_photo(entry.name):
                found.append(entry.path)
        stack.extend(reversed(subfolders))  # depth first, in name order
    return found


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


def output_names(paths: Sequence[str], suffix: str) -> Dict[str, str]:
    """A file name per photo path for outputs written side by side (one
    GeoTIFF per photo): ``<stem><suffix>``, or, where stems collide
    (``X.JPG`` and ``X.jpeg``, or one name in two sub-folders; compared
    without case, as Windows and macOS file systems do), the photo's path
    relative to the photos' common folder with separators and the extension's
    dot as underscores (``a_X_JPG.tif``); a number is appended should even
    those collide."""
    stems = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    counts = {}
    for stem in stems:
        counts[stem.lower()] = counts.get(stem.lower(), 0) + 1
    root = common_folder(paths)
    names, taken = {}, set()
    for path, stem in zip(paths, stems):
        name = stem
        if counts[stem.lower()] > 1:
            relative = os.path.relpath(path, root) if root else os.path.basename(path)
            name = relative.replace(os.sep, "_").replace("/", "_").replace(".", "_")
        unique, n = name, 1
        while unique.lower() in taken:
            n += 1
            unique = "%s_%d" % (name, n)
        taken.add(unique.lower())
        names[path] = unique + suffix
    return names

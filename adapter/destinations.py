"""Where a run reads and writes, as files: nothing a run creates or
replaces may be one of its inputs.

A place is ``(path, layer)``: a file and, inside a multi-layer file (a
GeoPackage), the layer read or written, or None for the whole file (a
plain output path replaces the file whole; an input read without a layer
name reads its first layer).  Writing a new layer into a GeoPackage the run
also reads is fine, as long as it is not the layer read.
"""

import os
import re
from typing import NamedTuple, Optional

from qgis.core import QgsProviderRegistry

from ..core.errors import QT_TRANSLATE_NOOP, OutputError

# QGIS's form for "a new layer in an existing GeoPackage" as an output.
_OGR_TABLE = re.compile(r"^ogr:dbname='((?:[^']|'')*)' table=\"([^\"]*)\"")


class Place(NamedTuple):
    """A file a run reads or writes, for messages named by its parameter."""

    parameter: str
    path: str
    layer: Optional[str]


def layer_place(parameter: str, layer) -> Optional[Place]:
    """The file behind a map layer (None for memory layers, databases…)."""
    if layer is None:
        return None
    parts = QgsProviderRegistry.instance().decodeUri(layer.providerType(), layer.source())
    path = parts.get("path") or ""
    if not path or not os.path.exists(path):
        return None
    return Place(parameter, path, parts.get("layerName") or None)


def destination_place(parameter: str, destination: str) -> Optional[Place]:
    """The file a sink or file destination writes (None for memory and
    database outputs)."""
    if not destination or destination.startswith("memory:"):
        return None
    match = _OGR_TABLE.match(destination)
    if match:
        return Place(parameter, match.group(1).replace("''", "'"), match.group(2))
    if re.match(r"^[a-z]+:", destination) and not re.match(r"^[A-Za-z]:[\\/]", destination):
        return None  # another provider's URI (postgres:, spatialite: …), not a file
    path, _, layer = destination.partition("|layername=")
    return Place(parameter, path, layer or None)


def refuse_overwriting(inputs, outputs) -> None:
    """OutputError naming both when an output would replace an input: same
    file (``os.path.samefile``, so links and other spellings count) and the
    whole file or the very layer read.  Also refuses an output whose folder
    does not exist, before anything is computed."""
    for out in outputs:
        folder = os.path.dirname(os.path.abspath(out.path))
        if not os.path.isdir(folder):
            raise OutputError(QT_TRANSLATE_NOOP(
                "core", "{0}: the folder of {1} does not exist"), out.parameter, out.path)
        if not os.path.exists(out.path):
            continue
        for inp in inputs:
            if not os.path.samefile(out.path, inp.path):
                continue
            if out.layer is not None and inp.layer is not None and out.layer != inp.layer:
                continue  # a new layer beside the one read
            raise OutputError(QT_TRANSLATE_NOOP(
                "core", "{0} ({1}) is also the input {2} ({3}): writing it would destroy the "
                "input; choose another output"), out.parameter, out.path, inp.parameter,
                inp.path)

"""Property-based fuzzing of the calibration file reader, as
tests/test_fuzz.py fuzzes the photo parsers: a calibration file may come
from anyone.

Inputs are valid documents — the fixture files of tests/fixtures (both
methods, versions 1 and 2) and small generated ones (version 3 with the
fit's uncertainty: a covariance of the fitted parameters, the photos' σ) —
mutated structurally
(a value at a random place replaced by a random JSON value: huge, tiny or
negative numbers, numbers beyond a float, NaN and infinities, strings,
lists, objects, null, booleans, deep nesting; keys deleted; keys added) and
their serialized bytes mutated (flips, bytes, truncations, inserted pieces,
deleted and duplicated slices).

The properties: ``read_calibration`` returns a document or raises
CalibrationFileError naming the file, in bounded time; a document it
returns is usable — ``mapping.check_calibration`` passes or raises
CalibrationError, and then the photo's mapper (a real photo from
``photofactory``) maps pixels and its footprint to finite numbers, a miss
flagged as such, its error bars finite or NaN (never infinite), raising
nothing but a DirectGeoError and warning nothing.

Deterministic (``derandomize``); ``DIRECTGEO_FUZZ_EXAMPLES`` inputs per test
(300 by default, ``make fuzz`` runs 20 000).
"""

import json
import math
import os
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from photofactory import PhotoSpec, write_photo

from directgeo.core import mapping
from directgeo.core.codes import Ground
from directgeo.core.errors import CalibrationError, CalibrationFileError, DirectGeoError
from directgeo.core.geometry import terrain
from directgeo.core.io import calibration_file as cf
from directgeo.core.io.metadata import read_photo

EXAMPLES = int(os.environ.get("DIRECTGEO_FUZZ_EXAMPLES", "300"))
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
# Reading and mapping one input is a matter of milliseconds; this catches
# loops and quadratic blow-ups, not slowness.
MAX_SECONDS = 2.0

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")
FIXTURE_NAMES = ("calibration_v1_paper.json", "calibration_v1_rigorous.json",
                 "calibration_v2_rigorous.json")


def _fixture(name):
    with open(os.path.join(HERE, name), encoding="utf-8") as fh:
        return json.load(fh)


FIXTURES = {name: _fixture(name) for name in FIXTURE_NAMES}
CAMERA = {"make": "DJI", "model": "FC6310R", "width": 400, "height": 300}
# A DEM of the photo's metadata plane (PhotoSpec: 186.57 − 99.96 m) under it.
FLAT_DEM = terrain.Dem(np.full((50, 50), 86.61), 292200.0, 2731600.0, 20.0, 20.0)

# -- small valid documents ----------------------------------------------------
finite = st.floats(allow_nan=False, allow_infinity=False)


def within(bound):
    return st.floats(-bound, bound) | st.sampled_from((-bound, 0.0, bound))


@st.composite
def rigorous_docs(draw):
    """A rigorous document whose parameters are any within the file's
    bounds, some left out (their defaults)."""
    p = {"mounting": draw(st.integers(0, 23)),
         "yaw_source": draw(st.sampled_from(cf.YAW_SOURCES)),
         "boresight_rad": draw(st.lists(within(math.pi), min_size=3, max_size=3)),
         "focal_scale": draw(st.floats(0.2, 5.0)),
         "k1_delta": draw(within(1.0)),
         "position_offset_m": draw(st.lists(within(1e4), min_size=3, max_size=3)),
         "level_tilt_rad": draw(st.lists(within(0.5), min_size=2, max_size=2)),
         "gimbal_follow": draw(within(1.0)),
         "time_offset_s": draw(within(10.0)),
         "reference_size": draw(st.none() | st.lists(st.integers(1, 10 ** 6), min_size=2,
                                                      max_size=2))}
    keep = draw(st.sets(st.sampled_from(sorted(p) + ["principal_offset_px"])))
    size = (p["reference_size"] if "reference_size" in keep else None) or (
        CAMERA["width"], CAMERA["height"])
    p["principal_offset_px"] = [draw(within(side / 2.0)) for side in size]
    doc = {"format": cf.FORMAT, "version": draw(st.sampled_from((1, 2, 3))),
           "method": "rigorous", "camera": CAMERA,
           "parameters": {k: v for k, v in p.items() if k in keep},
           "rmse_m": draw(st.none() | finite), "photos": []}
    if doc["version"] == 3:
        doc.update(draw(uncertainties()))
    return doc


@st.composite
def uncertainties(draw):
    """``free`` and a version 3 ``uncertainty`` within the file's bounds:
    any fitted parameters, a covariance B·Bᵀ (positive semi-definite, of
    any rank), the photos' σ and degrees of freedom."""
    names = draw(st.lists(st.sampled_from(cf.PARAMETER_NAMES), unique=True, max_size=6))
    n = len(names)
    b = np.array(draw(st.lists(st.floats(-0.1, 0.1), min_size=n * n, max_size=n * n)))
    b = b.reshape(n, n) * draw(st.sampled_from((1e-6, 1e-3, 1.0, 30.0)))
    sigma = st.floats(0.0, 0.5)
    dof = st.none() | st.floats(0.0, 1e6)
    held = [n for n in cf.PARAMETER_NAMES if n not in names]
    k = draw(st.lists(st.floats(-1e3, 1e3), min_size=n * len(held), max_size=n * len(held)))
    return {"free": names, "uncertainty": {
        "covariance": {"names": names, "matrix": (b @ b.T).tolist()},
        "held_sensitivity": {"names": held, "matrix": np.reshape(
            np.array(k, dtype=float), (n, len(held))).tolist()},
        "held_sigma": draw(st.dictionaries(st.sampled_from(cf.PARAMETER_NAMES),
                                           st.floats(0.0, 1.0), max_size=3)),
        "photo_sigma": {"attitude_rad": draw(st.lists(sigma, min_size=3, max_size=3)),
                        "attitude_dof": draw(dof),
                        "tilt_dof": draw(dof), "heading_dof": draw(dof),
                        "position_m": draw(st.none() | st.lists(st.floats(0.0, 1e4),
                                                                min_size=3, max_size=3)),
                        "position_dof": draw(dof)}}}


@st.composite
def paper_docs(draw):
    """A paper document with any view and fields of view."""
    angle = st.sampled_from([k * math.pi / 2 for k in range(-3, 4)]) | within(10 * math.pi)
    fov = st.floats(1e-3, 1.57)
    return {"format": cf.FORMAT, "version": 1, "method": "paper", "camera": CAMERA,
            "view": {"d": draw(st.lists(angle, min_size=3, max_size=3)),
                     "s": draw(st.lists(st.sampled_from((-1, 1)), min_size=3, max_size=3)),
                     "c": draw(st.permutations([0, 1, 2]))},
            "tx_rad": draw(fov), "ty_rad": draw(fov), "photos": []}


valid_docs = st.sampled_from(FIXTURE_NAMES).map(FIXTURES.get) | rigorous_docs() | paper_docs()

# -- structural mutations -----------------------------------------------------
# Values as JSON text, so that numbers beyond what Python writes (a 5000-digit
# integer) and NaN or Infinity reach the reader as a file would hold them.
ODD_NUMBERS = (
    "0", "-0", "-0.0", "1", "-1", "1.0001", "2", "3", "23", "24", "-24", "0.2", "0.19999999",
    "5", "5.0000001", "10", "-10.5", "0.5", "0.50001", "3.141592653589793", "3.1415926535897936",
    "150", "-200.5", "1500", "2000.01", "10000", "-10001", "1000000", "1000001", "1e-300",
    "-1e-300", "5e-324", "1e-400", "1e300", "-1e300", "1.7976931348623157e308", "1e309",
    "1e400", "-1e400",
    "9" * 20, "9" * 309, "9" * 310, "9" * 400, "-" + "9" * 400, "9" * 5000, "NaN",
    "Infinity", "-Infinity", "1.0e+2", "1E2", "2147483648", "-9223372036854775809")
json_leaves = (st.none() | st.booleans() | st.integers() | st.floats()
               | st.text(max_size=12) | st.sampled_from(("gimbal", "flight", "paper",
                                                         "rigorous", cf.FORMAT)))
json_trees = st.recursive(json_leaves, lambda children: st.lists(children, max_size=4)
                          | st.dictionaries(st.text(max_size=6), children, max_size=4),
                          max_leaves=12).map(lambda v: json.dumps(v))
odd_numbers = st.sampled_from(ODD_NUMBERS)
vectors = st.integers(0, 4).flatmap(lambda n: st.lists(odd_numbers | json_trees, min_size=n,
                                                       max_size=n)).map(
    lambda items: "[" + ", ".join(items) + "]")
deep = st.tuples(st.integers(1, 200), st.sampled_from(("[", '{"a": '))).map(
    lambda nd: nd[1] * nd[0] + "0" + ("]" if nd[1] == "[" else "}") * nd[0])
json_texts = odd_numbers | json_trees | vectors | deep

# Keys a mutation adds: the readers' own, so that a field is added where it
# means something, and odd ones.
KEYS = ("format", "version", "method", "camera", "width", "height", "make", "model",
        "parameters", "mounting", "yaw_source", "boresight_rad", "focal_scale",
        "principal_offset_px", "k1_delta", "position_offset_m", "level_tilt_rad",
        "gimbal_follow", "time_offset_s", "reference_size", "view", "d", "s", "c", "tx_rad",
        "ty_rad", "photos", "rmse_m", "sigma", "notes", "uncertainty", "covariance", "names",
        "matrix", "held_sigma", "photo_sigma", "attitude_rad", "position_m", "attitude_dof",
        "tilt_dof", "heading_dof", "position_dof", "free", "", "\u0000", "k" * 300)


def places(node, trail=()):
    """Every (path, value) of a document: paths as tuples of keys and indices."""
    yield trail, node
    if isinstance(node, dict):
        for key, value in node.items():
            yield from places(value, trail + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from places(value, trail + (i,))


def at(doc, trail):
    for key in trail:
        doc = doc[key]
    return doc


@st.composite
def mutated_docs(draw):
    """The JSON text of a valid document with 1 to 4 structural mutations."""
    doc = json.loads(json.dumps(draw(valid_docs)))  # a copy
    texts = {}
    for _ in range(draw(st.integers(1, 4))):
        paths = [p for p, _ in places(doc) if not (p and str(p[-1]).startswith("@"))]
        # The fields the readers use are few among the photos' residuals:
        # most mutations go to the first levels.
        shallow = [p for p in paths if len(p) <= 3 and "photos" not in p[:1]] or paths
        path = draw(st.sampled_from(shallow) | st.sampled_from(paths))
        op = draw(st.sampled_from(("replace", "replace", "delete", "add")))
        if not path:
            op = "add" if op == "delete" else op
        if op == "replace" and path:
            marker = "@%d" % len(texts)
            texts[marker] = draw(json_texts)
            at(doc, path[:-1])[path[-1]] = marker
        elif op == "replace":
            return draw(json_texts).encode("utf-8")  # the whole document
        elif op == "delete":
            parent = at(doc, path[:-1])
            del parent[path[-1]]
        else:
            parent = at(doc, path)
            if isinstance(parent, dict):
                marker = "@%d" % len(texts)
                texts[marker] = draw(json_texts)
                parent[draw(st.sampled_from(KEYS) | st.text(max_size=8))] = marker
            elif isinstance(parent, list):
                marker = "@%d" % len(texts)
                texts[marker] = draw(json_texts)
                parent.insert(draw(st.integers(0, len(parent))), marker)
    text = json.dumps(doc)
    for marker, value in texts.items():
        text = text.replace(json.dumps(marker), value, 1)
    return text.encode("utf-8")


# -- byte mutations -----------------------------------------------------------
PIECES = (b"\xef\xbb\xbf", b"[", b"]", b"{", b"}", b'"', b"\\", b",", b":", b"\x00", b"\xff",
          b"\xed\xa0\x80", b"NaN", b"Infinity", b"1e400", b"9" * 400, b"-", b".", b"e",
          b"null", b"true", b"[" * 100, b'{"a":' * 50, b"\\u0000", b"\\ud800", b" " * 50)


@st.composite
def mutated_bytes(draw):
    """The serialized bytes of a valid document with 1 to 8 byte mutations."""
    data = bytearray(json.dumps(draw(valid_docs), indent=draw(st.sampled_from((None, 1))))
                     .encode("utf-8"))
    for _ in range(draw(st.integers(1, 8))):
        at_ = draw(st.integers(0, max(len(data) - 1, 0)))
        op = draw(st.sampled_from(("flip", "byte", "truncate", "insert", "delete",
                                   "duplicate")))
        if op == "flip" and data:
            data[at_] ^= 1 << draw(st.integers(0, 7))
        elif op == "byte" and data:
            data[at_] = draw(st.integers(0, 255))
        elif op == "truncate":
            del data[at_:]
        elif op == "insert":
            data[at_:at_] = draw(st.sampled_from(PIECES) | st.binary(min_size=1, max_size=16))
        elif op == "delete":
            del data[at_:at_ + draw(st.integers(1, 64))]
        elif op == "duplicate":
            piece = bytes(data[at_:at_ + draw(st.integers(1, 256))])
            spot = draw(st.integers(0, len(data)))
            data[spot:spot] = piece
    return bytes(data)


# -- the property ---------------------------------------------------------------
@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """The calibration file, rewritten for each input, and a real photo."""
    folder = tmp_path_factory.mktemp("calfuzz")
    meta = read_photo(write_photo(folder / "DJI_0001.JPG", PhotoSpec()))
    return str(folder / "cal.json"), meta


def timed(call, *args):
    start = time.process_time()  # not the wall clock: a busy machine is no loop
    try:
        return call(*args)
    finally:
        assert time.process_time() - start < MAX_SECONDS


def read_and_map(data: bytes, scratch) -> str:
    """The property, on the file holding ``data``; says how far the input got."""
    path, meta = scratch
    with open(path, "wb") as fh:
        fh.write(data)
    try:
        doc = timed(cf.read_calibration, path)
    except CalibrationFileError as err:
        assert str(err).startswith(path + ": "), str(err)
        return "refused by the reader"
    assert isinstance(doc, dict)
    try:
        mapping.check_calibration(doc)
    except CalibrationError:
        return "refused for use"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            mapper = timed(mapping.mapper_for, meta, doc, mapping.GroundSpec(), meta.utm_epsg)
        except DirectGeoError:
            return "no model"
        width, height = mapper.image_size
        col = np.array([0.0, width / 2.0, width, 0.0, width, width / 3.0])
        row = np.array([0.0, height / 2.0, height, height, 0.0, height * 0.9])
        points, ok, range_m = timed(mapper.pixel_to_ground, col, row)
        assert np.all(np.isfinite(points[ok])) and np.all(np.isfinite(range_m[ok]))
        assert np.all(np.isnan(points[~ok])) and np.all(np.isnan(range_m[~ok]))
        # NaN vertices are a footprint that misses the ground (pixels beyond
        # the lens model's fold radius): then it is clipped, and the callers
        # refuse it (algorithms/footprints.py).
        vertices, clipped = timed(mapper.footprint)
        assert not np.isinf(vertices).any(), vertices
        assert clipped or np.all(np.isfinite(vertices)), vertices
        assert isinstance(mapper.attributes(), dict)
        for known in (Ground.PLANE, Ground.DEM):
            ground = mapping.GroundSpec(known, dem=FLAT_DEM)
            errors = timed(mapping.ground_errors, mapper, doc, ground, col, row)
            for values in (errors.h95_m, errors.major_m, errors.minor_m, errors.azimuth_deg,
                           errors.z95_m):
                assert not np.isinf(values).any(), values
            assert np.all(np.isnan(errors.h95_m[~ok])), errors.h95_m
    return "mapped"


@pytest.fixture(scope="module")
def outcomes():
    """How far the inputs got, printed at the end (``-s``)."""
    counts = {}
    yield counts
    print("\ncalibration fuzz: %s" % ", ".join("%s %d" % kv for kv in sorted(counts.items())))


@FUZZ
@given(data=mutated_docs())
def test_structurally_mutated_documents(data, scratch, outcomes):
    outcome = read_and_map(data, scratch)
    outcomes[outcome] = outcomes.get(outcome, 0) + 1


@FUZZ
@given(data=mutated_bytes())
def test_byte_mutated_files(data, scratch, outcomes):
    outcome = read_and_map(data, scratch)
    outcomes[outcome] = outcomes.get(outcome, 0) + 1


@FUZZ
@given(doc=valid_docs)
def test_every_valid_document_is_read_and_maps(doc, scratch, outcomes):
    data = json.dumps(doc).encode("utf-8")
    assert read_and_map(data, scratch) in ("mapped", "no model")

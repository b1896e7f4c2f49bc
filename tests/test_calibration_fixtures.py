"""Calibration files written by earlier DirectGeo versions (tests/fixtures:
version 1 of both methods, version 2 with flight biases) still read and map
every pixel exactly as the version that wrote them did."""

import json
import os

import calibration_fixtures as fx
import numpy as np
import pytest

from directgeo.core.io.calibration_file import read_calibration

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")


@pytest.fixture(scope="module")
def golden():
    with open(os.path.join(HERE, fx.GOLDEN), encoding="utf-8") as fh:
        return json.load(fh)


def _as_array(rows):
    return np.array([[np.nan if v is None else v for v in r] for r in rows], dtype=float)


@pytest.mark.parametrize("name", sorted(fx.FIXTURES))
def test_an_old_calibration_file_maps_as_when_it_was_written(name, golden, tmp_path):
    doc = read_calibration(os.path.join(HERE, fx.FIXTURES[name]))
    assert doc["version"] == (2 if name.endswith("v2") else 1)
    if name == "paper_v1":
        metas = fx.paper_photos()
        epsg = metas[0].utm_epsg
    else:
        drone, _ = fx.rigorous_flights()[name]
        metas, epsg = fx.read_flight(drone, tmp_path), drone.epsg
    got = fx.mapped(doc, metas, epsg)
    assert sorted(got) == sorted(golden[name])
    for photo, rows in golden[name].items():
        want, have = _as_array(rows), _as_array(got[photo])
        assert np.array_equal(np.isnan(want), np.isnan(have)), photo
        np.testing.assert_allclose(have, want, rtol=0, atol=1e-6, equal_nan=True,
                                   err_msg=photo)


@pytest.mark.parametrize("name", sorted(fx.FIXTURES))
def test_both_methods_give_a_mapper(name, tmp_path):
    from directgeo.core import mapping
    doc = read_calibration(os.path.join(HERE, fx.FIXTURES[name]))
    meta = fx.paper_photos()[0] if name == "paper_v1" else fx.read_flight(
        fx.rigorous_flights()[name][0], tmp_path)[0]
    mapper = mapping.mapper_for(meta, doc, mapping.GroundSpec(), meta.utm_epsg)
    assert isinstance(mapper, mapping.Mapper)
    assert mapper.method == doc["method"]

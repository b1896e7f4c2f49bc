"""core.measurement: the measurement in progress, without Qt."""

from collections import namedtuple

import pytest

from directgeo.core.geometry import measure
from directgeo.core.measurement import MeasurementModel

P = namedtuple("P", "x y epsg")
SQUARE = [P(500000.0, 5000000.0, 32632), P(500010.0, 5000000.0, 32632),
          P(500010.0, 5000010.0, 32632), P(500000.0, 5000010.0, 32632)]


def test_points_measure_and_close_into_a_polygon():
    m = MeasurementModel()
    assert m.measure() is None and m.epsg is None
    m.add(SQUARE[0])
    assert m.measure() is None and m.epsg == 32632
    for p in SQUARE[1:3]:
        m.add(p)
    assert m.can_close
    assert m.measure().total_grid_m == pytest.approx(20.0)
    assert m.close() and m.closed and not m.can_close
    got = m.measure()
    want = measure.measure([(p.x, p.y) for p in SQUARE[:3]], 32632, True)
    assert got == want and got.area_grid_m2 == pytest.approx(50.0)


def test_a_polygon_needs_three_points():
    m = MeasurementModel()
    m.add(SQUARE[0])
    m.add(SQUARE[1])
    assert not m.can_close and not m.close() and not m.closed


def test_undo_reopens_then_removes_and_a_click_after_closing_starts_anew():
    m = MeasurementModel()
    for p in SQUARE[:3]:
        m.add(p)
    m.close()
    m.undo()
    assert not m.closed and len(m) == 3
    m.undo()
    assert len(m) == 2
    m.add(SQUARE[2])
    m.close()
    m.add(SQUARE[3])
    assert m.points == [SQUARE[3]] and not m.closed
    m.undo()
    m.undo()  # nothing left: nothing happens
    assert len(m) == 0


def test_replace_keeps_the_polygon_closed_only_with_three_points():
    m = MeasurementModel()
    for p in SQUARE:
        m.add(p)
    m.close()
    m.replace(SQUARE[:3])
    assert m.closed and len(m) == 3
    m.replace(SQUARE[:2])
    assert not m.closed
    m.clear()
    assert not m.points and not m.closed

"""The deprecation hook of tests/conftest.py catches what it must: a
DeprecationWarning raised while plugin code is on the stack fails the test;
one raised by the tests themselves or QGIS alone does not."""

import os
import warnings

import numpy as np
from conftest import ROOT


def test_a_deprecation_through_plugin_code_is_caught(no_deprecation_from_our_code):
    found = no_deprecation_from_our_code
    # Code compiled as if it were a module of core/: its frames are the plugin's.
    planted = compile("import warnings\nwarnings.warn('old call', DeprecationWarning)\n",
                      os.path.join(ROOT, "core", "planted.py"), "exec")
    exec(planted, {})
    warnings.warn("a test's own old call", DeprecationWarning, stacklevel=1)
    assert len(found) == 1 and "old call" in found[0] and "planted.py" in found[0]
    found.clear()  # caught as it should be: let the test pass


def test_pyproj_is_given_plain_floats_by_measure():
    """NumPy ≥ 1.25 deprecates the conversion of 1-element arrays to
    scalars, which pyproj 3.7 does inside ``Geod.inv``: measuring must hand
    it plain floats (the hook would fail this test on a newer NumPy)."""
    from directgeo.core.geometry import measure
    one = measure.measure(np.array([[500000.0, 2700000.0], [500100.0, 2700000.0]]), 32651)
    assert one.segments_grid_m == (100.0,) and abs(one.segments_m[0] - 100.0) < 0.1
    two = measure.measure(np.array([[500000.0, 2700000.0], [500100.0, 2700000.0],
                                    [500100.0, 2700050.0]]), 32651)
    assert two.total_grid_m == 150.0

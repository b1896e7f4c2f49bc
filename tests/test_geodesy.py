"""UTM zones, the paper's Table 5 positions, meridian convergence."""

import numpy as np
import pytest

from directgeo.core.geometry import geodesy


def test_table5_camera_positions():
    # Richter & Chuklin (2024), Table 5, rows 3-4: lat/lon -> UTM 47N.
    rows = [((29.888487527777777, 98.54814977777778), (456371.22165586567, 3306514.7000242453)),
            ((29.888483416666666, 98.54785216666666), (456342.483470789, 3306514.3574492577)),
            ((29.888479916666665, 98.54765394444445), (456323.34222900425, 3306514.044904919))]
    for (lat, lon), (x, y) in rows:
        epsg = geodesy.utm_epsg(lon, lat)
        assert epsg == 32647
        ux, uy = geodesy.lonlat_to_utm(lon, lat, epsg)
        assert ux == pytest.approx(x, abs=0.002)
        assert uy == pytest.approx(y, abs=0.002)
        back = geodesy.utm_to_lonlat(ux, uy, epsg)
        assert back == pytest.approx((lon, lat), abs=1e-10)


@pytest.mark.parametrize("lon, lat, zone", [
    (-180.0, 0.0, 1), (179.999, 0.0, 60), (180.0, 0.0, 1), (0.0, 0.0, 31),
    (5.0, 60.0, 32),     # south-west Norway is in zone 32, not 31
    (5.0, 55.0, 31),
    (8.0, 78.0, 31), (10.0, 78.0, 33), (25.0, 78.0, 35), (40.0, 78.0, 37),  # Svalbard
    (120.95, 24.68, 51),
])
def test_utm_zones(lon, lat, zone):
    assert geodesy.utm_zone(lon, lat) == zone


def test_epsg_north_and_south_vectorised():
    epsg = geodesy.utm_epsg(np.array([120.95, -70.6, 34.69]), np.array([24.68, -33.4, 28.07]))
    assert epsg.tolist() == [32651, 32719, 32636]


@pytest.mark.parametrize("lon, lat, epsg", [(120.95, 24.68, 32651), (124.5, 24.68, 32651),
                                            (-70.6, -33.4, 32719), (-67.0, -33.4, 32719)])
def test_meridian_convergence_sign_and_size(lon, lat, epsg):
    gamma = geodesy.meridian_convergence_deg(lon, lat, epsg)
    central = -183.0 + 6.0 * ((epsg % 100))
    # Spherical approximation: gamma ≈ (lon − lon0)·sin(lat).
    assert gamma == pytest.approx((lon - central) * np.sin(np.radians(lat)), abs=0.01)
    # A point due true north lies at grid azimuth −gamma.
    x0, y0 = geodesy.lonlat_to_utm(lon, lat, epsg)
    x1, y1 = geodesy.lonlat_to_utm(lon, lat + 0.01, epsg)
    assert np.degrees(np.arctan2(x1 - x0, y1 - y0)) == pytest.approx(-gamma, abs=1e-3)

"""DirectGeo's pure library: numpy, pyproj, exifread and the standard library.

Nothing here imports QGIS, Qt or GDAL, so the geometry can be used, tested and
benchmarked without a QGIS installation.
"""

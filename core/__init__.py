"""DirectGeo's pure library: numpy, pyproj, exifread and the standard library
(no QGIS, Qt or GDAL), in layers, each using only those above it in this list:

- ``errors``, ``codes``: the error family and the shared codes;
- ``geometry``: rotations, geodesy, the camera and lens, terrain, measuring;
- ``io``: untrusted bytes → records (JPEG, EXIF, XMP, metadata, photo folders,
  calibration files), using only ``geometry.geodesy``;
- ``rigorous`` (the photo model, adjustment, calibration) and ``paper`` (the
  published method, step by step), each on ``geometry`` alone;
- ``mapping``, ``georeference``, ``report``: both methods behind one interface.
"""

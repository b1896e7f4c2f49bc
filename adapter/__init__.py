"""The QGIS side shared by the Processing algorithms and the photo dock:
fields and values for layers (``fields``), layers and files to core's
records (``qgis_io``), layer styles (``styles``) and the one way a
``DirectGeoError`` reaches the user (``messages``).  Uses ``core`` and QGIS;
neither ``algorithms`` nor ``gui``."""

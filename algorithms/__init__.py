"""QGIS Processing algorithms of DirectGeo: thin shells over ``core``."""

"""The hardened boundary for untrusted bytes: photo files (JPEG segments,
EXIF, XMP) and calibration files become checked records, or a clear
``DirectGeoError``; nothing here trusts a length, an offset or a number."""

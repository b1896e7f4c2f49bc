"""`make demo`: DirectGeo on the sample data shipped in sample_data/.

Reads the metadata of the paper's four photos into a GeoPackage and prints
where the outputs are.
"""

import argparse
import os

from qgis_app import ROOT, start_qgis

SAMPLE = os.path.join(ROOT, "sample_data", "paper")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", default="demo_output")
    out = os.path.abspath(parser.parse_args().output)
    os.makedirs(out, exist_ok=True)
    app, plugin = start_qgis()
    import processing

    meta = processing.run("directgeo:photometadata", {
        "INPUT": SAMPLE, "OUTPUT": os.path.join(out, "photo_metadata.gpkg")})
    print("Photo metadata: %s (%d photos, %d skipped)"
          % (meta["OUTPUT"], meta["COUNT"], meta["SKIPPED"]))
    plugin.unload()
    app.exitQgis()


if __name__ == "__main__":
    main()

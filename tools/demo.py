"""`make demo`: the paper's experiment (Richter & Chuklin 2024) with DirectGeo.

On the sample photos of sample_data/paper (the paper's three training
photos and its test photo, rebuilt as real JPEGs from its tables):
reads their metadata, calibrates the camera with the paper's method and the
view the paper keeps (its Table 6, view 4), writes every photo's footprint
and the ground points A and B of the paper's worked example, prints AB's
length, and draws the training footprints against their reference polygons.
"""

import argparse
import math
import os
import shutil

from qgis_app import ROOT, start_qgis

SAMPLE = os.path.join(ROOT, "sample_data", "paper")
PAPER_VIEW_4 = "d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2)"
FIGURE = os.path.join(ROOT, "docs", "paper_training_footprints.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", default="demo_output")
    parser.add_argument("--update-figure", action="store_true",
                        help="also copy the figure to %s (for the README)" % FIGURE)
    args = parser.parse_args()
    out = os.path.abspath(args.output)
    os.makedirs(out, exist_ok=True)
    app, plugin = start_qgis()
    import processing
    from qgis.core import QgsVectorLayer

    def path(name):
        return os.path.join(out, name)

    meta = processing.run("directgeo:photometadata", {
        "INPUT": SAMPLE, "OUTPUT": path("photo_metadata.gpkg")})
    cal = processing.run("directgeo:calibrate", {
        "PHOTOS": SAMPLE, "REFERENCE": os.path.join(SAMPLE, "reference.geojson"),
        "METHOD": 1, "PAPER_VIEW": PAPER_VIEW_4, "OUTPUT": path("paper_calibration.json"),
        "REPORT": path("paper_calibration.html")})
    fp = processing.run("directgeo:footprints", {
        "PHOTOS": SAMPLE, "CALIBRATION": cal["OUTPUT"], "OUTPUT": path("footprints.gpkg")})
    pts = processing.run("directgeo:pixelstoground", {
        "PHOTOS": SAMPLE, "CALIBRATION": cal["OUTPUT"],
        "PIXELS": os.path.join(SAMPLE, "pixels.csv"), "OUTPUT": path("points_ab.gpkg")})
    points = {f["point"]: f for f in QgsVectorLayer(pts["OUTPUT"], "ab", "ogr").getFeatures()}
    a, b = points["A"], points["B"]
    ab = math.hypot(a["x"] - b["x"], a["y"] - b["y"])

    from svg_to_png import render, svg_of
    figure = path("paper_training_footprints.png")
    with open(cal["REPORT"], encoding="utf-8") as fh:
        render(svg_of(fh.read()), figure)
    if args.update_figure:
        os.makedirs(os.path.dirname(FIGURE), exist_ok=True)
        shutil.copyfile(figure, FIGURE)

    print("Photo metadata:  %s (%d photos)" % (meta["OUTPUT"], meta["COUNT"]))
    print("Calibration:     %s (paper method, RMS corner residual %.3f m)"
          % (cal["OUTPUT"], cal["RMSE_M"]))
    print("Report:          %s" % cal["REPORT"])
    print("Footprints:      %s (%d photos)" % (fp["OUTPUT"], fp["COUNT"]))
    print("Points A and B:  %s" % pts["OUTPUT"])
    for label, f in (("A", a), ("B", b)):
        print("  %s  x %.3f  y %.3f  z %.3f  lat %.7f  lon %.7f"
              % (label, f["x"], f["y"], f["z"], f["lat"], f["lon"]))
    print("AB = %.2f m (the paper: 10.22 m)" % ab)
    print("Figure:          %s" % figure)
    plugin.unload()
    app.exitQgis()


if __name__ == "__main__":
    main()

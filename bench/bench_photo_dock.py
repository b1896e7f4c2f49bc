"""Photo dock: time from opening a 20 MP photo to its first image on screen.

Two 5472 × 3648 photos with DJI metadata: photofactory's flat 8 × 8 blocks
(cheap to decode) and a photo with real texture (painted shapes, gradients
and noise, saved by Qt as JPEG quality 90, then given the same metadata).
For each: the time from ``PhotoDock.open_photo`` (metadata, camera model,
footprint, preview decode) to the end of the first paint — the first open
of the session and the median of re-opens —, the time the full resolution
then takes in the background once zoomed in, and for reference a plain full
decode; and the first draw of the photo on the map (its mesh mapped, the
canvas painted).  Budget: the first image and the photo on the map each in
under a second (exit status 1 if not).

Run: ``.venv/bin/python bench/bench_photo_dock.py`` (headless).
"""

import os
import shutil
import sys
import tempfile
import time

import benchpath  # noqa: F401  (the plugin and the test helpers on sys.path)
import numpy as np

WIDTH, HEIGHT = 5472, 3648
BUDGET_S = 1.0


def textured_jpeg(path, spec):
    """A photo with real texture, as a camera's JPEG would be costly to
    decode, carrying the metadata of ``spec``."""
    from photofactory import app1, exif_ifds, tiff_block, xmp_packet
    from qgis.PyQt.QtCore import QPointF, QRectF, Qt
    from qgis.PyQt.QtGui import QColor, QImage, QLinearGradient, QPainter, QPen

    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, 14.0, (HEIGHT, WIDTH, 1))
    base = np.linspace(70, 170, WIDTH)[None, :, None] + np.array([0.0, 12.0, -10.0])
    pixels = np.ascontiguousarray(np.clip(base + noise, 0, 255).astype(np.uint8))
    image = QImage(pixels.data, WIDTH, HEIGHT, 3 * WIDTH, QImage.Format.Format_RGB888).copy()
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    for _ in range(1500):
        x, y = rng.uniform(0, WIDTH), rng.uniform(0, HEIGHT)
        w, h = rng.uniform(20, 400, 2)
        color = QColor(*(int(c) for c in rng.integers(20, 235, 3)), 200)
        gradient = QLinearGradient(QPointF(x, y), QPointF(x + w, y + h))
        gradient.setColorAt(0.0, color)
        gradient.setColorAt(1.0, color.darker(160))
        painter.setBrush(gradient)
        painter.setPen(QPen(QColor(30, 30, 30), rng.uniform(1, 6)))
        if rng.random() < 0.5:
            painter.drawEllipse(QRectF(x, y, w, h))
        else:
            painter.drawRect(QRectF(x, y, w, h))
    painter.setPen(QPen(Qt.GlobalColor.white, 3))
    for _ in range(3000):
        x, y = rng.uniform(0, WIDTH, 2), rng.uniform(0, HEIGHT, 2)
        painter.drawLine(QPointF(x[0], y[0]), QPointF(x[1], y[1]))
    painter.end()
    plain = path + ".plain.jpg"
    if not image.save(plain, "JPG", 90):
        raise OSError("cannot write %s" % plain)
    data = open(plain, "rb").read()
    os.unlink(plain)
    metadata = app1(b"Exif\x00\x00" + tiff_block(exif_ifds(spec))) + \
        app1(b"http://ns.adobe.com/xap/1.0/\x00" + xmp_packet(spec))
    with open(path, "wb") as fh:
        fh.write(data[:2] + metadata + data[2:])  # right after SOI
    return path


class _Iface:
    """What the dock uses of QGIS's interface."""

    def __init__(self, canvas):
        self._canvas = canvas

    def mapCanvas(self):
        return self._canvas


def time_first_image(dock, path) -> float:
    """Seconds from ``open_photo`` to the end of the first paint."""
    dock.view.clear()
    start = time.perf_counter()
    assert dock.open_photo(path), dock.message
    dock.view.repaint()  # the first paint, synchronous
    return time.perf_counter() - start


def time_photo_on_map(dock, path) -> float:
    """Seconds from switching "photo on the map" on (the photo open) to the
    end of the canvas paint that draws it."""
    assert dock.open_photo(path), dock.message
    dock.bar.on_map_button.setChecked(False)
    start = time.perf_counter()
    dock.bar.on_map_button.setChecked(True)
    dock.canvas.zoomToFeatureExtent(dock.photo_on_map.rect())  # the whole photo on screen
    dock.canvas.viewport().repaint()  # the canvas items' paint, synchronous
    elapsed = time.perf_counter() - start
    assert dock.photo_on_map.isVisible()
    dock.bar.on_map_button.setChecked(False)
    return elapsed


def time_photo(dock, path, repeats=3):
    """(first open, median of re-opens, full resolution in the background,
    plain full decode) in seconds, and the preview's size."""
    from qgis.PyQt.QtGui import QImageReader

    first = time_first_image(dock, path)
    again = float(np.median([time_first_image(dock, path) for _ in range(repeats)]))
    preview = dock.view.shown_resolution()
    start = time.perf_counter()
    dock.view.zoom_to(1.0, WIDTH / 2.0, HEIGHT / 2.0)
    assert dock.view.wait_for_full_resolution(60000)
    dock.view.repaint()
    full = time.perf_counter() - start
    start = time.perf_counter()
    reader = QImageReader(path)
    reader.setAutoTransform(False)
    assert not reader.read().isNull()
    plain = time.perf_counter() - start
    return first, again, full, plain, preview


def main():
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from qgis.core import QgsApplication, QgsCoordinateReferenceSystem
    from qgis.gui import QgsMapCanvas
    from qgis.PyQt.QtCore import QCoreApplication, QEvent

    app = QgsApplication([], True)
    app.initQgis()
    from photofactory import PhotoSpec, write_photo

    from directgeo.gui.photo_dock import PhotoDock

    folder = tempfile.mkdtemp(prefix="directgeo-bench-dock-")
    spec = PhotoSpec(width=WIDTH, height=HEIGHT, model="FC6310R", pitch=-90.0,
                     grey=np.random.default_rng(3).integers(40, 220, (HEIGHT // 8, WIDTH // 8)))
    flat = write_photo(os.path.join(folder, "flat_20mp.jpg"), spec)
    print("writing a textured 20 MP JPEG…", flush=True)
    textured = textured_jpeg(os.path.join(folder, "textured_20mp.jpg"), spec)

    canvas = QgsMapCanvas()
    canvas.resize(800, 600)
    canvas.show()  # shown (offscreen), so that painting the photo on the map is timed
    canvas.setDestinationCrs(QgsCoordinateReferenceSystem("EPSG:3857"))
    dock = PhotoDock(_Iface(canvas))
    dock.resize(440, 820)
    dock.show()
    app.processEvents()
    slow = []
    print("%-18s %6s %11s %11s %13s %12s %13s" % ("photo", "MB", "first open", "re-open",
                                                "full res (bg)", "full decode", "photo on map"))
    for path in (flat, textured):
        first, again, full, plain, preview = time_photo(dock, path)
        on_map = time_photo_on_map(dock, path)
        name = os.path.basename(path)
        print("%-18s %6.1f %10.3fs %10.3fs %12.3fs %11.3fs %12.3fs   (preview %d × %d)" % (
            name, os.path.getsize(path) / 1e6, first, again, full, plain, on_map, *preview),
            flush=True)
        if max(first, again, on_map) >= BUDGET_S:
            slow.append(name)
    dock.shutdown()
    dock.deleteLater()
    canvas.deleteLater()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    app.exitQgis()
    shutil.rmtree(folder)
    if slow:
        sys.exit("first image over %.1f s budget: %s" % (BUDGET_S, ", ".join(slow)))
    print("first image and first photo on the map under %.1f s for both" % BUDGET_S)


if __name__ == "__main__":
    main()

"""Render an SVG file (or the first <svg> of an HTML report) to PNG with QtSvg."""

import re
import sys


def render(svg_text: str, png_path: str, scale: float = 1.0) -> None:
    from qgis.PyQt.QtCore import QByteArray, QRectF
    from qgis.PyQt.QtGui import QColor, QImage, QPainter
    from qgis.PyQt.QtSvg import QSvgRenderer

    renderer = QSvgRenderer(QByteArray(svg_text.encode("utf-8")))
    size = renderer.defaultSize()
    image = QImage(int(size.width() * scale), int(size.height() * scale),
                   QImage.Format.Format_ARGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    renderer.render(painter, QRectF(0, 0, image.width(), image.height()))
    painter.end()
    if not image.save(png_path, "PNG"):
        raise OSError("cannot write %s" % png_path)


def svg_of(text: str) -> str:
    match = re.search(r"<svg.*?</svg>", text, re.S)
    if not match:
        raise ValueError("no <svg> element")
    return match.group(0)


if __name__ == "__main__":
    import os
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from qgis.PyQt.QtWidgets import QApplication
    app = QApplication([])
    render(svg_of(open(sys.argv[1], encoding="utf-8").read()), sys.argv[2])

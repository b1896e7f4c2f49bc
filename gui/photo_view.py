"""A zoomable, pannable view of one photo, fast even for 45 MP files.

Pixel convention (as everywhere in DirectGeo): ``(col, row)`` in pixels of
the full image as stored in the file — col right, row down, origin at the
image's top-left *corner*, the centre of the top-left pixel at (0.5, 0.5).
The EXIF orientation is deliberately not applied: pixels stay those of the
file, as the camera model's.

Opening decodes a downscaled preview (the JPEG decoder's own 1/2, 1/4 or
1/8 scaling, a fraction of the cost of a full decode); the full resolution is
decoded in a worker thread once the view is zoomed past the preview's
resolution, and replaces it when ready.
"""

import math

from qgis.PyQt.QtCore import (
    QObject,
    QPointF,
    QRectF,
    QRunnable,
    QSize,
    Qt,
    QThreadPool,
    pyqtSignal,
    pyqtSlot,
)
from qgis.PyQt.QtGui import (
    QColor,
    QFont,
    QImage,
    QImageReader,
    QPainter,
    QPainterPath,
    QPen,
    QTextOption,
)
from qgis.PyQt.QtWidgets import QApplication, QSizePolicy, QWidget

PREVIEW_MAX_PX = 2048   # long side of the preview, at most (before the 1/8 limit)
MAX_ZOOM = 32.0         # view pixels per image pixel
WHEEL_NOTCH = 120       # angleDelta of one wheel step; each step zooms by √2
MARK_RADIUS_PX = 5.0
# Larger than any camera's frame: a header claiming more is refused before
# anything is allocated (untrusted files; 250 MP is a gigabyte decoded).
MAX_IMAGE_PIXELS = 250_000_000


def event_position(event) -> QPointF:
    """The position of a mouse or wheel event in widget coordinates (Qt 6's
    and Qt 5's wheel events' ``position()``, Qt 5's mouse events' ``localPos()``)."""
    if hasattr(event, "position"):
        return QPointF(event.position())
    return QPointF(event.localPos())


def preview_denominator(width: int, height: int, max_px: int = PREVIEW_MAX_PX) -> int:
    """The JPEG scaling (1, 2, 4 or 8) that brings the long side to at most
    ``max_px`` (or as near as 1/8 allows)."""
    denom = 1
    while max(width, height) > max_px * denom and denom < 8:
        denom *= 2
    return denom


# Qt 6 refuses to decode images over 256 MB (a 64 MP photo as RGB32) unless
# told more; a 150 MP medium-format frame is 600 MB.  Qt 5 has no limit.
ALLOCATION_LIMIT_MB = 1024


def _reader(path: str) -> QImageReader:
    if hasattr(QImageReader, "setAllocationLimit") \
            and QImageReader.allocationLimit() < ALLOCATION_LIMIT_MB:
        QImageReader.setAllocationLimit(ALLOCATION_LIMIT_MB)
    reader = QImageReader(path)
    reader.setAutoTransform(False)  # the file's pixels: the camera model's convention
    return reader


class _DecodeSignals(QObject):
    decoded = pyqtSignal(int, QImage)


class _FullDecode(QRunnable):
    """Decodes the full image in a pool thread; reports through ``signals``
    (a QObject of the GUI thread, so the slot runs there)."""

    def __init__(self, path: str, generation: int, signals: _DecodeSignals):
        super().__init__()
        self.path = path
        self.generation = generation
        self.signals = signals

    def run(self):
        self.signals.decoded.emit(self.generation, _reader(self.path).read())


class PhotoView(QWidget):
    """One photo with overlay marks.

    Wheel: zoom about the cursor; drag (left or middle button): pan; a left
    click that did not drag emits ``pixelClicked(col, row)`` when it is on
    the image.  Marks (numbered points, optionally a closed polygon) and a
    crosshair are given in image pixels.
    """

    pixelClicked = pyqtSignal(float, float)  # noqa: N815 (Qt's signal naming)
    pixelShiftClicked = pyqtSignal(float, float)  # noqa: N815 (a click with Shift held)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(160, 90)
        self.setCursor(Qt.CursorShape.CrossCursor)
        self._path = None
        self._size = QSize(0, 0)
        self._preview = QImage()
        self._full = QImage()
        self._full_pending = False
        self._generation = 0
        self._scale = 1.0                 # view px per image px
        self._origin = QPointF(0.0, 0.0)  # view position of the image's top-left corner
        self._fitted = True               # follow the widget size until the user zooms
        self._press = None                # (view pos, origin, button) of a left/middle press
        self._dragging = False
        self._marks = []                  # [(col, row, label)]
        self._marks_closed = False
        self._marks_joined = True
        self._crosshair = None            # (col, row)
        self._control_marks = []          # [(col, row, label)] of control points
        self._control_selected = None     # index into _control_marks
        self._placeholder = ""
        self._pool = QThreadPool(self)
        self._pool.setMaxThreadCount(1)
        self._signals = _DecodeSignals()
        self._signals.decoded.connect(self._on_full_decoded)

    # -- photo ----------------------------------------------------------------
    def load(self, path: str):
        """Show the photo at ``path``; returns None, or the reason it cannot
        be decoded (the view is then empty)."""
        self.clear()
        reader = _reader(path)
        size = reader.size()
        if not size.isValid() or size.isEmpty():
            return reader.errorString() or self.tr("not an image")
        if size.width() * size.height() > MAX_IMAGE_PIXELS:
            return self.tr("{0} × {1} pixels: too large to show").format(size.width(),
                                                                           size.height())
        denom = preview_denominator(size.width(), size.height())
        if denom > 1:
            reader.setScaledSize(QSize(math.ceil(size.width() / denom),
                                       math.ceil(size.height() / denom)))
        preview = reader.read()
        if preview.isNull():
            return reader.errorString() or self.tr("cannot decode the image")
        self._path = path
        self._size = size
        self._preview = preview
        if denom == 1:
            self._full = preview
        self.fit()
        return None

    def clear(self):
        """Forget the photo and its marks (a full decode still running is
        ignored when it ends)."""
        self._generation += 1
        self._path = None
        self._size = QSize(0, 0)
        self._preview = QImage()
        self._full = QImage()
        self._full_pending = False
        self._marks = []
        self._crosshair = None
        self.update()

    def set_placeholder(self, text: str):
        """What the view says while it has no photo."""
        self._placeholder = text
        self.update()

    def image_size(self):
        """(width, height) of the full image in pixels; (0, 0) when empty."""
        return self._size.width(), self._size.height()

    def preview_image(self) -> QImage:
        """The downscaled decode shown until zoomed in (null when empty)."""
        return self._preview

    def has_full_resolution(self) -> bool:
        return not self._full.isNull()

    def shown_resolution(self):
        """(width, height) of the decoded image drawn at the current zoom."""
        image = self._image_for_zoom()
        return image.width(), image.height()

    def wait_for_full_resolution(self, timeout_ms: int = 30000) -> bool:
        """Block until a pending full decode has been delivered (for tests
        and benchmarks); True when the full image is there."""
        self._pool.waitForDone(timeout_ms)
        QApplication.processEvents()
        return self.has_full_resolution()

    def shutdown(self):
        """Wait for the decoding thread (call before the view goes away)."""
        self._generation += 1
        self._pool.waitForDone()

    # -- marks ----------------------------------------------------------------
    def set_marks(self, marks, closed: bool = False, joined: bool = True):
        """Numbered points ``[(col, row, label)]``, joined in order when
        ``joined`` (and back to the first when ``closed``)."""
        self._marks = list(marks)
        self._marks_closed = closed
        self._marks_joined = joined
        self.update()

    def set_crosshair(self, pixel):
        """A crosshair at ``(col, row)``, or none (None)."""
        self._crosshair = None if pixel is None else (float(pixel[0]), float(pixel[1]))
        self.update()

    def set_control_marks(self, marks, selected=None):
        """Control points ``[(col, row, label)]``, drawn as squares; the one at
        index ``selected`` highlighted."""
        self._control_marks = list(marks)
        self._control_selected = selected
        self.update()

    @property
    def control_marks(self):
        return list(self._control_marks), self._control_selected

    @property
    def marks(self):
        """``(marks, closed, joined)`` as last set."""
        return list(self._marks), self._marks_closed, self._marks_joined

    @property
    def crosshair(self):
        return self._crosshair

    # -- coordinates ----------------------------------------------------------
    def image_to_view(self, col: float, row: float) -> QPointF:
        return QPointF(self._origin.x() + col * self._scale, self._origin.y() + row * self._scale)

    def view_to_image(self, pos: QPointF):
        """(col, row) under a view position."""
        return ((pos.x() - self._origin.x()) / self._scale,
                (pos.y() - self._origin.y()) / self._scale)

    @property
    def scale(self) -> float:
        """View pixels per full-image pixel."""
        return self._scale

    def fit(self):
        """Show the whole photo, centred, and keep doing so on resize."""
        self._fitted = True
        self._fit_now()

    def _fit_scale(self) -> float:
        w, h = self.image_size()
        if not w or not h:
            return 1.0
        return min(self.width() / w, self.height() / h)

    def _fit_now(self):
        w, h = self.image_size()
        if not w:
            return
        self._scale = self._fit_scale()
        self._origin = QPointF((self.width() - w * self._scale) / 2.0,
                               (self.height() - h * self._scale) / 2.0)
        self.update()

    def zoom_at(self, pos: QPointF, factor: float):
        """Zoom by ``factor`` keeping the image point under ``pos`` in place."""
        if not self.image_size()[0]:
            return
        low = min(self._fit_scale(), 1.0) / 2.0
        scale = min(max(self._scale * factor, low), MAX_ZOOM)
        col, row = self.view_to_image(pos)
        self._scale = scale
        self._origin = QPointF(pos.x() - col * scale, pos.y() - row * scale)
        self._fitted = False
        self._request_full_if_needed()
        self.update()

    def zoom_to(self, scale: float, col: float, row: float):
        """Zoom to ``scale`` view px per image px, centred on (col, row)."""
        self._scale = min(max(scale, 1e-6), MAX_ZOOM)
        self._fitted = False
        self.center_on(col, row)
        self._request_full_if_needed()

    def center_on(self, col: float, row: float):
        self._origin = QPointF(self.width() / 2.0 - col * self._scale,
                               self.height() / 2.0 - row * self._scale)
        self._fitted = False
        self.update()

    def is_visible_pixel(self, col: float, row: float) -> bool:
        """True when (col, row) is inside the widget at the current zoom."""
        p = self.image_to_view(col, row)
        return 0.0 <= p.x() <= self.width() and 0.0 <= p.y() <= self.height()

    # -- full resolution ------------------------------------------------------
    def _preview_magnified(self) -> bool:
        """One preview pixel spans more than one view pixel."""
        return (not self._preview.isNull()
                and self._scale * self._size.width() / self._preview.width() > 1.0)

    def _request_full_if_needed(self):
        if self._full_pending or not self._full.isNull() or not self._preview_magnified():
            return
        self._full_pending = True
        self.update()
        self._pool.start(_FullDecode(self._path, self._generation, self._signals))

    @pyqtSlot(int, QImage)
    def _on_full_decoded(self, generation: int, image: QImage):
        if generation != self._generation:
            return  # another photo since
        self._full_pending = False
        self.update()
        if image.isNull():
            return  # a truncated file: the preview is all there is
        self._full = image

    def _image_for_zoom(self) -> QImage:
        """The full image when zoomed past the preview and decoded, else the
        preview (cheaper to draw)."""
        if not self._full.isNull() and self._preview_magnified():
            return self._full
        return self._preview

    # -- events ---------------------------------------------------------------
    def resizeEvent(self, event):
        if self._fitted:
            self._fit_now()
        super().resizeEvent(event)

    def wheelEvent(self, event):
        steps = event.angleDelta().y() / WHEEL_NOTCH
        if steps:
            self.zoom_at(event_position(event), 2.0 ** (steps / 2.0))
        event.accept()

    def mousePressEvent(self, event):
        if event.button() in (Qt.MouseButton.LeftButton, Qt.MouseButton.MiddleButton):
            self._press = (event_position(event), QPointF(self._origin), event.button())
            self._dragging = event.button() == Qt.MouseButton.MiddleButton
        event.accept()

    def mouseMoveEvent(self, event):
        if self._press is not None:
            self._drag_to(event_position(event))

    def _drag_to(self, pos: QPointF):
        """Pan with the pointer once it has moved past the drag distance."""
        start, origin, _ = self._press
        delta = pos - start
        if not self._dragging and delta.manhattanLength() >= QApplication.startDragDistance():
            self._dragging = True
            self.setCursor(Qt.CursorShape.ClosedHandCursor)
        if self._dragging:
            self._origin = origin + delta
            self._fitted = False
            self.update()

    def mouseReleaseEvent(self, event):
        if self._press is None or event.button() != self._press[2]:
            return
        self._drag_to(event_position(event))
        was_drag = self._dragging
        self._press = None
        self._dragging = False
        self.setCursor(Qt.CursorShape.CrossCursor)
        if was_drag or event.button() != Qt.MouseButton.LeftButton:
            return
        col, row = self.view_to_image(event_position(event))
        w, h = self.image_size()
        if 0.0 <= col <= w and 0.0 <= row <= h:
            shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            (self.pixelShiftClicked if shift else self.pixelClicked).emit(col, row)

    # -- painting -------------------------------------------------------------
    def paintEvent(self, event):
        painter = QPainter(self)
        painter.fillRect(self.rect(), QColor(48, 48, 48))
        w, h = self.image_size()
        if not w:
            painter.setPen(QColor(200, 200, 200))
            option = QTextOption(Qt.AlignmentFlag.AlignCenter)
            option.setWrapMode(QTextOption.WrapMode.WordWrap)
            painter.drawText(QRectF(self.rect()).adjusted(12, 12, -12, -12), self._placeholder,
                             option)
            painter.end()
            return
        self._paint_image(painter, w, h)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        self._paint_marks(painter)
        paint_control_marks(painter, [self.image_to_view(c, r) for c, r, _ in
                                      self._control_marks],
                            [m[2] for m in self._control_marks], self._control_selected)
        if self._crosshair is not None:
            paint_crosshair(painter, self.image_to_view(*self._crosshair))
        self._paint_status(painter)
        painter.end()

    def _paint_image(self, painter, w, h):
        """Draw only the visible part of the image (a 45 MP image scaled whole
        would cost far more than the pixels on screen)."""
        image = self._image_for_zoom()
        c0, r0 = self.view_to_image(QPointF(0.0, 0.0))
        c1, r1 = self.view_to_image(QPointF(self.width(), self.height()))
        c0, r0 = max(c0, 0.0), max(r0, 0.0)
        c1, r1 = min(c1, float(w)), min(r1, float(h))
        if c1 <= c0 or r1 <= r0:
            return
        kx, ky = image.width() / w, image.height() / h
        source = QRectF(c0 * kx, r0 * ky, (c1 - c0) * kx, (r1 - r0) * ky)
        top_left = self.image_to_view(c0, r0)
        target = QRectF(top_left.x(), top_left.y(), (c1 - c0) * self._scale,
                        (r1 - r0) * self._scale)
        # Smooth when reducing or mildly enlarging; sharp pixels when zoomed far in.
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform,
                              self._scale / kx < 3.0)
        painter.drawImage(target, image, source)

    def _paint_marks(self, painter):
        if not self._marks:
            return
        points = [self.image_to_view(c, r) for c, r, _ in self._marks]
        if self._marks_joined and len(points) > 1:
            path = QPainterPath(points[0])
            for p in points[1:]:
                path.lineTo(p)
            if self._marks_closed and len(points) > 2:
                path.closeSubpath()
                painter.fillPath(path, QColor(255, 210, 0, 50))
            for width, color in ((4.0, QColor(0, 0, 0, 160)), (2.0, QColor(255, 210, 0))):
                painter.setPen(QPen(color, width))
                painter.drawPath(path)
        font = QFont(painter.font())
        font.setBold(True)
        painter.setFont(font)
        for p, (_, _, label) in zip(points, self._marks):
            painter.setPen(QPen(QColor(255, 255, 255), 1.5))
            painter.setBrush(QColor(217, 65, 59))
            painter.drawEllipse(p, MARK_RADIUS_PX, MARK_RADIUS_PX)
            text_pos = p + QPointF(MARK_RADIUS_PX + 2.0, -MARK_RADIUS_PX - 2.0)
            painter.setPen(QColor(0, 0, 0))
            painter.drawText(text_pos + QPointF(1.0, 1.0), label)
            painter.setPen(QColor(255, 255, 255))
            painter.drawText(text_pos, label)

    def _paint_status(self, painter):
        text = "%.0f %%" % (self._scale * 100.0)
        if self._full_pending and self._preview_magnified():
            text += " · " + self.tr("loading full resolution…")
        rect = QRectF(6.0, self.height() - 22.0, self.width() - 12.0, 18.0)
        painter.setPen(QColor(0, 0, 0))
        option = QTextOption(Qt.AlignmentFlag.AlignLeft)
        painter.drawText(rect.translated(1.0, 1.0), text, option)
        painter.setPen(QColor(235, 235, 235))
        painter.drawText(rect, text, option)


def paint_crosshair(painter, p: QPointF):
    """The map point's (or a predicted point's) crosshair at view position ``p``."""
    gap, arm = 4.0, 16.0
    painter.setBrush(Qt.BrushStyle.NoBrush)
    for width, color in ((4.0, QColor(0, 0, 0, 180)), (2.0, QColor(0, 230, 255))):
        painter.setPen(QPen(color, width))
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            painter.drawLine(p + QPointF(dx * gap, dy * gap), p + QPointF(dx * arm, dy * arm))
        painter.drawEllipse(p, arm * 0.6, arm * 0.6)


def paint_control_marks(painter, points, labels, selected):
    """Control points at view positions ``points``: green squares with their
    labels, the ``selected`` one (an index, or None) larger and yellow."""
    for i, (p, label) in enumerate(zip(points, labels)):
        half = MARK_RADIUS_PX + (3.0 if i == selected else 0.0)
        painter.setPen(QPen(QColor(0, 0, 0), 3.0))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawRect(QRectF(p.x() - half, p.y() - half, 2 * half, 2 * half))
        painter.setPen(QPen(QColor(255, 230, 0) if i == selected else QColor(40, 220, 90), 1.5))
        painter.drawRect(QRectF(p.x() - half, p.y() - half, 2 * half, 2 * half))
        painter.drawLine(p + QPointF(-2.0, 0.0), p + QPointF(2.0, 0.0))
        painter.drawLine(p + QPointF(0.0, -2.0), p + QPointF(0.0, 2.0))
        text_pos = p + QPointF(half + 2.0, half + 12.0)
        painter.setPen(QColor(0, 0, 0))
        painter.drawText(text_pos + QPointF(1.0, 1.0), label)
        painter.setPen(QColor(255, 255, 255))
        painter.drawText(text_pos, label)

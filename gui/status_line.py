"""The photo dock's status line: one message at a time, in a fixed place
of a fixed height, so that nothing around it moves as messages come and
go (a message longer than its lines is cut with "…" and whole in the
tooltip)."""

from qgis.PyQt.QtCore import Qt
from qgis.PyQt.QtWidgets import QLabel, QSizePolicy

COLOURS = {"info": "#2e6b2a", "warning": "#a05a00", "error": "#b02020"}
LEVELS = ("info", "warning", "error")
LINES = 2


class StatusLine(QLabel):
    """``say(text, level)`` shows a message (info, warning or error); ``""``
    empties the line, which keeps its place."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.message = ""
        self.level = "info"
        self.setWordWrap(True)
        self.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.setFixedHeight(LINES * self.fontMetrics().lineSpacing() + 4)

    def say(self, text: str, level: str = "info"):
        self.message, self.level = text, level
        self.setStyleSheet("color: %s;" % COLOURS[level])
        self.setToolTip(text)
        self._show()

    def _show(self):
        """The message cut with "…" to what LINES lines hold at this width
        (wrapping leaves part of each line empty: a fifth is kept spare), so
        that no sliver of a further line shows; whole in the tooltip."""
        width = max(self.contentsRect().width(), 1)
        self.setText(self.fontMetrics().elidedText(
            self.message, Qt.TextElideMode.ElideRight, int(LINES * width * 0.8)))

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._show()

    def say_all(self, notes):
        """Several ``(text, level)`` notes in one message, at the level of
        the worst."""
        level = max((lv for _, lv in notes), key=LEVELS.index, default="info")
        self.say(" ".join(text for text, _ in notes), level)

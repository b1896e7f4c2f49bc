"""The dock's compact buttons: QGIS theme icons, the name and what they do
in the tooltip (the text stays the button's accessible name)."""

import os

from qgis.core import QgsApplication
from qgis.PyQt.QtCore import Qt
from qgis.PyQt.QtGui import QIcon
from qgis.PyQt.QtWidgets import QToolButton


def tool_button(icon_name: str, text: str, tip: str, slot=None) -> QToolButton:
    """An icon-only tool button with QGIS's theme icon ``icon_name`` (e.g.
    "mActionUndo.svg"; an absolute path: that file), ``text`` as its name
    and "text: tip" as tooltip."""
    button = QToolButton()
    button.setIcon(QIcon(icon_name) if os.path.isabs(icon_name)
                   else QgsApplication.getThemeIcon("/" + icon_name))
    button.setText(text)
    button.setToolTip("%s: %s" % (text, tip) if tip else text)
    button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonIconOnly)
    button.setAutoRaise(True)
    if slot is not None:
        button.clicked.connect(slot)
    return button

"""Translations that work: every string the user reads is one ``pylupdate5``
extracts (a literal under a fixed context), the Russian file translates each
of them — finished, not left in English (names and units aside), with the
same ``{…}`` fields — and with the Russian translator installed the
Processing algorithms and the dock speak Russian.  pylupdate5 and lrelease
come from Debian's pyqt5-dev-tools and qttools5-dev-tools (``make setup``)."""

import collections
import os
import re
import sys

import pytest
from conftest import ROOT
from qgis.core import QgsProcessingParameterEnum, QgsSettings
from qgis.PyQt.QtCore import QCoreApplication, QTranslator

sys.path.insert(0, os.path.join(ROOT, "tools"))
import translations  # noqa: E402  (tools/translations.py)

import directgeo.plugin as plugin  # noqa: E402
from directgeo.algorithms.provider import DirectGeoProvider  # noqa: E402

RUSSIAN = os.path.join(ROOT, "i18n", "directgeo_ru.ts")
# Sources whose Russian is the same text: names, units, symbols, file filters.
SAME_IN_RUSSIAN = {"DirectGeo", "&DirectGeo", "ID", "X", "Y", "Z", "{0}: {1}", "{0}; {1}",
                   "GeoPackage (*.gpkg)"}
# What is not yet translated: the count of test_every_string_translated's
# xfail; 0 once the file is complete (the test then fails on any new string).
KNOWN_UNTRANSLATED = 0
FIELD = re.compile(r"\{[^{}]*\}")

needs_tools = pytest.mark.skipif(
    translations.tool("pylupdate5") is None or translations.tool("lrelease") is None,
    reason="pylupdate5/lrelease not installed (make setup installs them)")


read_ts = translations.messages


@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    """The (context, source) pairs pylupdate5 finds in the tree now."""
    if translations.tool("pylupdate5") is None:
        pytest.skip("pylupdate5 not installed (make setup installs it)")
    path = str(tmp_path_factory.mktemp("ts") / "extracted.ts")
    translations.extract(path)
    return set(read_ts(path))


@pytest.fixture(scope="module")
def russian_qm(tmp_path_factory):
    if translations.tool("lrelease") is None:
        pytest.skip("lrelease not installed (make setup installs it)")
    folder = str(tmp_path_factory.mktemp("qm"))
    translations.release(RUSSIAN, os.path.join(folder, "directgeo_ru.qm"))
    return folder


@pytest.fixture
def russian(russian_qm):
    translator = QTranslator()
    assert translator.load(os.path.join(russian_qm, "directgeo_ru.qm"))
    QCoreApplication.installTranslator(translator)
    yield read_ts(RUSSIAN)
    QCoreApplication.removeTranslator(translator)


def untranslated(extracted, russian):
    """The extracted strings the Russian file lacks, leaves unfinished or in English."""
    missing = []
    for key in sorted(extracted):
        text, finished = russian.get(key, ("", False))
        if not finished or not text or (text == key[1] and key[1] not in SAME_IN_RUSSIAN):
            missing.append(key)
    return missing


def test_strings_extracted_from_every_layer(extracted):
    """The markers are found: core's messages, the algorithms' constants and
    help, the dock's translate("PhotoDock", …) and the plugin's."""
    contexts = collections.Counter(context for context, _ in extracted)
    for context in ("core", "messages", "DirectGeoAlgorithm", "MappingAlgorithm",
                    "CalibrateAlgorithm", "PhotoDock", "DirectGeoPlugin", "ControlPanel"):
        assert contexts[context] > 0, context
    assert "@default" not in contexts  # a tr() outside a class: no context to find it by
    sources = {source for _, source in extracted}
    assert "Calibrate camera from reference photos" in sources  # a class constant
    assert "Photos folder" in sources                           # written in a base class


def test_every_string_translated(extracted):
    missing = untranslated(extracted, read_ts(RUSSIAN))
    report = "\n".join("%s: %s" % key for key in missing)
    if missing and len(missing) == KNOWN_UNTRANSLATED:
        pytest.xfail("%d strings not yet translated:\n%s" % (len(missing), report))
    assert not missing, "%d strings not translated in %s (make ts, then translate):\n%s" % (
        len(missing), RUSSIAN, report)


def test_translations_keep_the_fields():
    """{0}, {1:.2f} … as in the source: str.format would fail or say the wrong thing."""
    wrong = [(source, text) for (_, source), (text, finished) in read_ts(RUSSIAN).items()
             if finished and text and sorted(FIELD.findall(source)) != sorted(FIELD.findall(text))]
    assert not wrong


def shown_strings(algorithm):
    """What the Processing dialog and Toolbox show of an algorithm."""
    algorithm.initAlgorithm()
    shown = [algorithm.displayName(), algorithm.group()]
    for parameter in algorithm.parameterDefinitions():
        shown += [parameter.description(), parameter.help()]
        if isinstance(parameter, QgsProcessingParameterEnum):
            shown += parameter.options()
    shown += [output.description() for output in algorithm.outputDefinitions()]
    return [s for s in shown if s]


@needs_tools
def test_algorithm_strings_are_extracted(extracted):
    """Each string an algorithm shows reaches tr() as a literal pylupdate5 sees
    (a bare help text or an option list passed as a variable would not)."""
    sources = {source for _, source in extracted}
    for cls in DirectGeoProvider.ALGORITHMS:
        hidden = [s for s in shown_strings(cls()) if s not in sources]
        assert not hidden, (cls.__name__, hidden)


@needs_tools
def test_algorithms_speak_russian(russian):
    translations_ = {text for text, finished in russian.values() if finished}
    algorithm = DirectGeoProvider.ALGORITHMS[1]()
    assert algorithm.displayName() == "Калибровка камеры по эталонным снимкам"
    for cls in DirectGeoProvider.ALGORITHMS:
        shown = shown_strings(cls())
        english = [s for s in shown if s not in translations_ and s not in SAME_IN_RUSSIAN]
        if KNOWN_UNTRANSLATED == 0:
            assert not english, (cls.__name__, english)
        assert "Параметры" in cls().shortHelpString()


@needs_tools
def test_an_algorithm_speaks_russian(russian):
    """Its constants, its own strings and those its base class writes
    (context DirectGeoAlgorithm, found through the class's ancestry)."""
    from directgeo.algorithms.calibrate import CalibrateAlgorithm

    algorithm = CalibrateAlgorithm()
    algorithm.initAlgorithm()
    assert algorithm.displayName() == "Калибровка камеры по эталонным снимкам"
    assert algorithm.group() == "Калибровка"
    pattern = algorithm.parameterDefinition("PHOTO_PATTERN")
    assert pattern.description() == russian[("DirectGeoAlgorithm", "Photo name or pattern")][0]
    assert pattern.description() != "Photo name or pattern"
    assert algorithm.parameterDefinition("METHOD").options()[1] == \
        "По статье (Рихтер и Чуклин, 2024)"
    assert "<b>Параметры</b>" in algorithm.shortHelpString()


@needs_tools
def test_dock_speaks_russian(russian, qgis_iface):
    from directgeo.gui.photo_dock import PhotoDock

    dock = PhotoDock(qgis_iface)
    try:
        assert dock.windowTitle() == russian[("PhotoDock", "DirectGeo photo")][0]
        assert dock.windowTitle() != "DirectGeo photo"
    finally:
        dock.shutdown()
        dock.deleteLater()


@needs_tools
def test_plugin_installs_the_translator_for_qgis_locale(russian_qm, monkeypatch):
    """QGIS's locale setting "ru_RU" → i18n/directgeo_ru.qm, as qgis_process
    (initProcessing only) loads the plugin; unload removes it."""
    monkeypatch.setattr(plugin, "I18N_DIR", russian_qm)
    settings = QgsSettings()
    before = settings.value("locale/userLocale", None)
    settings.setValue("locale/userLocale", "ru_RU")
    loaded = plugin.DirectGeoPlugin(None)
    try:
        loaded.initProcessing()
        assert loaded.translator is not None
        assert QCoreApplication.translate("DirectGeoPlugin", "Map to photo") != "Map to photo"
    finally:
        loaded.unload()
        if before is None:
            settings.remove("locale/userLocale")
        else:
            settings.setValue("locale/userLocale", before)
    assert loaded.translator is None
    assert QCoreApplication.translate("DirectGeoPlugin", "Map to photo") == "Map to photo"

"""One error family, one way to the user: core's messages are templates
marked for translation; the QGIS layers catch only DirectGeoError; a bug in
one photo ends that photo with one line, its traceback in QGIS's message
log, never in the Processing log."""

import ast
import os

import pytest
from conftest import ROOT, RecordingFeedback
from photofactory import PhotoSpec, write_photo

from directgeo.core import errors
from directgeo.core.errors import QT_TRANSLATE_NOOP, DirectGeoError, ModelError, PhotoError

FAMILY = {name for name, value in vars(errors).items()
          if isinstance(value, type) and issubclass(value, DirectGeoError)} | {
    "JpegError", "XmpError"}
CODE_FOLDERS = ("core", "adapter", "algorithms", "gui")


def sources(*folders):
    for folder in folders:
        for dirpath, _, files in os.walk(os.path.join(ROOT, folder)):
            for name in sorted(files):
                if name.endswith(".py"):
                    path = os.path.join(dirpath, name)
                    with open(path, encoding="utf-8") as fh:
                        yield path, fh.read()


def test_a_message_is_translated_template_first_nested_reasons_too():
    reason = ModelError(QT_TRANSLATE_NOOP("core", "no {0} in the metadata"), "GPS position")
    err = PhotoError("/photos/DJI_0001.JPG", reason)
    assert str(err) == "DJI_0001.JPG: no GPS position in the metadata"
    assert err.reason == "no GPS position in the metadata"
    german = {"{0}: {1}": "{0} – {1}", "no {0} in the metadata": "kein {0} in den Metadaten"}

    def translate(context, text):
        assert context == errors.MESSAGE_CONTEXT
        return german.get(text, text)

    assert err.message(translate) == "DJI_0001.JPG – kein GPS position in den Metadaten"


def test_a_template_without_arguments_is_not_formatted_and_a_bad_translation_falls_back():
    assert str(ModelError("a {photo} name with braces")) == "a {photo} name with braces"
    err = ModelError(QT_TRANSLATE_NOOP("core", "missing {0}"), "yaw")
    assert err.message(lambda c, t: "fehlt {3}") == "missing yaw"
    assert isinstance(err, ValueError)  # callers of the old ModelError relied on it


def test_every_marked_message_has_the_core_context_and_a_literal_text():
    """A literal context and text (what pylupdate5 reads); "core" for every
    marker in core/ and every error template (messages.py translates those
    under "core"); outside core, a class constant is marked under its class."""
    bad = []
    for path, text in sources(*CODE_FOLDERS):
        tree = ast.parse(text, path)
        templates = {id(node.args[0]) for node in ast.walk(tree) if isinstance(node, ast.Call)
                     and getattr(node.func, "id", "") in FAMILY and node.args}
        in_core = os.path.relpath(path, ROOT).startswith("core" + os.sep)
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "QT_TRANSLATE_NOOP":
                args = node.args
                if len(args) != 2 or not all(isinstance(a, ast.Constant)
                                             and isinstance(a.value, str) for a in args) \
                        or ((in_core or id(node) in templates)
                            and args[0].value != errors.MESSAGE_CONTEXT):
                    bad.append("%s:%d" % (os.path.relpath(path, ROOT), node.lineno))
    assert bad == []


def test_every_family_error_is_raised_with_a_marked_template():
    """Never a formatted string as the template (it could not be translated,
    and a photo name's braces would break it)."""
    bad = []
    for path, text in sources(*CODE_FOLDERS):
        for node in ast.walk(ast.parse(text, path)):
            if not (isinstance(node, ast.Call) and getattr(node.func, "id", "") in FAMILY):
                continue
            if node.func.id == "PhotoError":
                continue  # (path, why): ``why`` is itself a family error
            first = node.args[0] if node.args else None
            marked = isinstance(first, ast.Call) and getattr(first.func, "id", "") \
                == "QT_TRANSLATE_NOOP"
            passed_on = isinstance(first, ast.Name) and first.id == "template"
            if not (marked or passed_on):
                bad.append("%s:%d" % (os.path.relpath(path, ROOT), node.lineno))
    assert bad == []


def test_the_qgis_layers_catch_only_the_family():
    """No ``except ValueError`` / ``RuntimeError`` (or Exception outside the
    two boundaries) in algorithms/, adapter/ or gui/, except around parsing
    a user's text or a library reading a user's file, which say
    ``# user text`` / ``# user file``."""
    bad = []
    for path, text in sources("algorithms", "adapter", "gui"):
        lines = text.splitlines()
        for node in ast.walk(ast.parse(text, path)):
            if not isinstance(node, ast.ExceptHandler) or node.type is None:
                continue
            names = [getattr(n, "id", "") for n in (node.type.elts if isinstance(
                node.type, ast.Tuple) else [node.type])]
            line = lines[node.lineno - 1]
            if {"ValueError", "RuntimeError", "TypeError"} & set(names) \
                    and "# user text" not in line and "# user file" not in line:
                bad.append("%s:%d" % (os.path.relpath(path, ROOT), node.lineno))
            if "Exception" in names and "# a bug" not in line:
                bad.append("%s:%d" % (os.path.relpath(path, ROOT), node.lineno))
    assert bad == []


@pytest.fixture
def logged():
    """What QGIS's message log receives under the tag DirectGeo."""
    from qgis.core import QgsApplication
    messages = []

    def keep(message, tag, level):
        if tag == "DirectGeo":
            messages.append(message)

    log = QgsApplication.messageLog()
    log.messageReceived.connect(keep)
    yield messages
    log.messageReceived.disconnect(keep)


def test_a_bug_in_one_photo_ends_that_photo_with_one_line_and_logs_its_traceback(
        run_alg, tmp_path, monkeypatch, logged):
    from directgeo.core import mapping
    folder = tmp_path / "photos"
    folder.mkdir()
    for name in ("a.jpg", "b.jpg", "c.jpg"):
        write_photo(folder / name, PhotoSpec())
    real = mapping.RigorousMapper.__init__

    def broken_for_b(self, meta, *args, **kwargs):  # a planted bug, as a real one would be
        if meta.photo == "b.jpg":
            raise ZeroDivisionError("planted")
        real(self, meta, *args, **kwargs)

    monkeypatch.setattr(mapping.RigorousMapper, "__init__", broken_for_b)
    feedback = RecordingFeedback()
    result = run_alg("footprints", {"PHOTOS": str(folder), "OUTPUT": "memory:"}, feedback)
    assert (result["COUNT"], result["SKIPPED"]) == (2, 1)
    assert feedback.errors == ["Skipped b.jpg: internal error: please report (details in the "
                               "DirectGeo message log)"]
    assert not any("Traceback" in line for line in feedback.errors + feedback.infos)
    assert any("b.jpg" in m and "Traceback" in m and "ZeroDivisionError: planted" in m
               for m in logged)


def test_a_bug_outside_the_photo_loop_ends_the_run_with_one_line(run_alg, tmp_path,
                                                                 monkeypatch, logged):
    from qgis.core import QgsProcessingException

    from directgeo.algorithms import base
    folder = tmp_path / "photos"
    folder.mkdir()
    write_photo(folder / "a.jpg", PhotoSpec())

    def broken(*args, **kwargs):
        raise KeyError("planted")

    monkeypatch.setattr(base.qgis_io, "run_epsg", broken)
    with pytest.raises(QgsProcessingException) as err:
        run_alg("footprints", {"PHOTOS": str(folder), "OUTPUT": "memory:"})
    assert str(err.value) == ("Photo footprints: internal error: please report (details in "
                              "the DirectGeo message log)")
    assert any("KeyError: 'planted'" in m for m in logged)


def test_a_user_error_ends_the_run_with_its_message(run_alg, tmp_path):
    from qgis.core import QgsProcessingException
    with pytest.raises(QgsProcessingException, match="^no such photo or folder: .*nowhere$"):
        run_alg("footprints", {"PHOTOS": str(tmp_path / "nowhere"), "OUTPUT": "memory:"})

"""Finding photos in folders and matching them by name."""

import os
import sys

import pytest

from directgeo.core.io.photos import index_by_key, list_photos, output_names, photo_key


def test_keys_ignore_case_and_extension():
    assert photo_key("DJI_0001.JPG") == photo_key("dji_0001") == photo_key("/a/b/DJI_0001.jpeg")
    assert photo_key(r"C:\flights\DJI_0001.JPG") == "dji_0001"
    assert photo_key("notes.txt") == "notes.txt"


def test_listing(tmp_path):
    for name in ("b.JPG", "a.jpg", "c.jpeg", "d.png", "._a.jpg"):
        (tmp_path / name).write_bytes(b"x")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "e.JPG").write_bytes(b"x")
    names = [p.rsplit("/", 1)[1] for p in list_photos(str(tmp_path))]
    assert names == ["a.jpg", "b.JPG", "c.jpeg"]
    deep = [p.rsplit("/", 1)[1] for p in list_photos(str(tmp_path), recursive=True)]
    assert deep == ["a.jpg", "b.JPG", "c.jpeg", "e.JPG"]
    assert list_photos(str(tmp_path / "a.jpg")) == [str(tmp_path / "a.jpg")]
    with pytest.raises(FileNotFoundError, match="nowhere"):
        list_photos(str(tmp_path / "nowhere"))


def test_duplicate_names_in_subfolders_are_reported():
    index, dups = index_by_key(["/f/a/DJI_0001.JPG", "/f/b/DJI_0001.JPG", "/f/a/DJI_0002.JPG"])
    assert index == {"dji_0001": "/f/a/DJI_0001.JPG", "dji_0002": "/f/a/DJI_0002.JPG"}
    assert dups == [("/f/b/DJI_0001.JPG", "/f/a/DJI_0001.JPG")]


def test_a_link_loop_is_searched_once_and_named(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "x.jpg").write_bytes(b"x")
    os.symlink(str(tmp_path), str(tmp_path / "a" / "back"))   # a → back → top: a loop
    skipped = []
    found = list_photos(str(tmp_path), recursive=True, skipped=skipped)
    assert found == [str(tmp_path / "a" / "x.jpg")]
    assert [p for p, _ in skipped] == [str(tmp_path / "a" / "back")]
    assert "already searched" in str(skipped[0][1])


def test_a_tree_deeper_than_the_recursion_limit_is_walked(tmp_path, monkeypatch):
    depth = sys.getrecursionlimit() + 200
    monkeypatch.chdir(tmp_path)  # built with short relative paths (PATH_MAX)
    for _ in range(depth):
        os.mkdir("d")
        os.chdir("d")
    open("deep.jpg", "wb").close()
    found = list_photos(str(tmp_path), recursive=True)
    assert len(found) == 1 and found[0].endswith("deep.jpg")
    os.remove("deep.jpg")  # pytest's clean-up removes trees recursively: take it down here
    for _ in range(depth):
        os.chdir("..")
        os.rmdir("d")


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads every folder")
def test_an_unreadable_sub_folder_is_named_and_the_rest_listed(tmp_path):
    (tmp_path / "locked").mkdir()
    (tmp_path / "open").mkdir()
    (tmp_path / "open" / "a.jpg").write_bytes(b"x")
    os.chmod(str(tmp_path / "locked"), 0)
    try:
        skipped = []
        found = list_photos(str(tmp_path), recursive=True, skipped=skipped)
    finally:
        os.chmod(str(tmp_path / "locked"), 0o755)
    assert found == [str(tmp_path / "open" / "a.jpg")]
    assert [p for p, _ in skipped] == [str(tmp_path / "locked")]


def test_output_names_are_the_stems_unless_they_collide():
    names = output_names(["/f/DJI_1.JPG", "/f/X.JPG", "/f/x.jpeg", "/f/a/Y.jpg", "/f/b/Y.jpg"],
                         ".tif")
    assert names == {"/f/DJI_1.JPG": "DJI_1.tif", "/f/X.JPG": "X_JPG.tif",
                     "/f/x.jpeg": "x_jpeg.tif", "/f/a/Y.jpg": "a_Y_jpg.tif",
                     "/f/b/Y.jpg": "b_Y_jpg.tif"}
    assert len({n.lower() for n in names.values()}) == len(names)

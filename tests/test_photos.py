"""Finding photos in folders and matching them by name."""

import pytest

from directgeo.core.io.photos import index_by_key, list_photos, photo_key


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

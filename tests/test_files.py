"""Atomic writes (softarm_env.files): a write cut by an error leaves the previous file."""

import pytest

from softarm_env.files import open_atomically, save_atomically, write_text_atomically


def test_a_write_cut_by_an_error_leaves_the_previous_file_and_no_temporary(tmp_path):
    path = tmp_path / "result.json"
    write_text_atomically(path, "old")
    with pytest.raises(RuntimeError):
        with open_atomically(path) as fh:
            fh.write("half of the new")
            raise RuntimeError("killed")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["result.json"]
    write_text_atomically(path, "new")
    assert path.read_text() == "new"


def test_an_atomic_write_keeps_the_file_s_permissions_and_gives_a_new_one_open_s(tmp_path):
    """Not mkstemp's 0600: results and shared depth-table caches stay readable by others."""
    import os
    import stat

    mask = os.umask(0o022)
    try:
        write_text_atomically(tmp_path / "new.md", "x")
        (tmp_path / "plain.md").write_text("x")
        assert stat.S_IMODE((tmp_path / "new.md").stat().st_mode) == stat.S_IMODE((tmp_path / "plain.md").stat().st_mode)
        os.chmod(tmp_path / "new.md", 0o664)
        write_text_atomically(tmp_path / "new.md", "y")
        assert stat.S_IMODE((tmp_path / "new.md").stat().st_mode) == 0o664
    finally:
        os.umask(mask)


def test_save_atomically_keeps_the_suffix_writers_need_and_binary_mode_works(tmp_path):
    seen = []
    save_atomically(lambda tmp: (seen.append(tmp), open(tmp, "w").write("m")), tmp_path / "model.zip")
    assert seen[0].endswith(".zip") and (tmp_path / "model.zip").read_text() == "m"
    with open_atomically(tmp_path / "a.npz", "wb") as fh:
        fh.write(b"\x00\x01")
    assert (tmp_path / "a.npz").read_bytes() == b"\x00\x01"
    with pytest.raises(ValueError, match="'a'"):
        with open_atomically(tmp_path / "x.txt", "a"):
            pass

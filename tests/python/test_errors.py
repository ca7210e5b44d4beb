"""Bad input raises ValueError, damaged files cspz.CorruptionError, newer formats cspz.UnsupportedError."""
import shutil

import numpy as np
import pytest

import cspz


def test_exception_classes():
    assert issubclass(cspz.CorruptionError, OSError)
    assert issubclass(cspz.UnsupportedError, Exception)


def test_bad_queries(map_path):
    m = cspz.open(map_path)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        m.values(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        m.is_free(np.zeros(3))
    with pytest.raises(ValueError, match=r"angles\[1\]"):
        m.values([[0, 0, 0], [0, 0, np.nan]])
    with pytest.raises(ValueError, match=r"angles\[2\]"):
        m.is_free([[0, 0, 0], [0, 0, 0], [0, 91, 0]])
    with pytest.raises(ValueError, match="interpolation"):
        m.values(np.zeros((1, 3)), interpolation="cubic")
    with pytest.raises(ValueError, match="numbers"):
        m.values(np.array([["a", "b", "c"]]))
    with pytest.raises(ValueError):
        m.value([0, 0])
    with pytest.raises(ValueError, match="empty"):
        m.read_box([0, 0, 0], [13, 0, 13])
    with pytest.raises(ValueError):
        m.read_box([0, 0, 0], [14, 13, 13])


def test_bad_compress_arguments(space, tmp_path):
    field, forbidden, axes = space
    path = str(tmp_path / "x.cspz")
    with pytest.raises(ValueError, match="at most one"):
        cspz.compress(field, forbidden, axes, path, max_error=1e-3, rmse=1e-3)
    with pytest.raises(ValueError, match="shape"):
        cspz.compress(field[:, :, :12], forbidden, axes, path)
    with pytest.raises(ValueError, match="float32 or float64"):
        cspz.compress(field.astype(np.int32), forbidden, axes, path)
    with pytest.raises(ValueError, match="bool or uint8"):
        cspz.compress(field, forbidden.astype(np.float32), axes, path)
    with pytest.raises(ValueError, match="axes"):
        cspz.compress(field, forbidden, [(-90, 90)] * 3, path)
    with pytest.raises(ValueError):
        cspz.compress(field, forbidden, axes, path, field_codec="zfp")
    with pytest.raises(ValueError):
        cspz.compress(field, forbidden, axes, path, max_error=-1)
    nan_at_free = field.copy()
    nan_at_free[~forbidden] = np.nan
    with pytest.raises(ValueError):
        cspz.compress(nan_at_free, forbidden, axes, path)
    assert not (tmp_path / "x.cspz").exists()


def test_bad_sample_arguments(tmp_path):
    with pytest.raises(ValueError, match="inchworm"):
        cspz.sample(robot="snake")
    with pytest.raises(ValueError, match="samples"):
        cspz.sample(dof=3, samples=1)
    with pytest.raises(ValueError):
        cspz.sample(dof=3, samples=5, field="speed")
    with pytest.raises(FileNotFoundError):
        cspz.sample_urdf(str(tmp_path / "none.urdf"), "base", "tip")


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        cspz.open(str(tmp_path / "none.cspz"))


def copy_with(map_path, tmp_path, offset, data):
    path = tmp_path / "damaged.cspz"
    shutil.copy(map_path, path)
    raw = bytearray(path.read_bytes())
    raw[offset:offset + len(data)] = data
    path.write_bytes(bytes(raw))
    return str(path)


def test_damaged_block_raises_corruption_error(map_path, tmp_path):
    # Blocks start right after the 32-byte header (doc/format.md); the first one's bytes change.
    m = cspz.open(copy_with(map_path, tmp_path, 34, b"\xff\x00\xff\x00"))
    with pytest.raises(cspz.CorruptionError, match="checksum"):
        m.decompress()


def test_truncated_file_raises_corruption_error(map_path, tmp_path):
    path = tmp_path / "short.cspz"
    path.write_bytes(open(map_path, "rb").read()[:50])
    with pytest.raises(cspz.CorruptionError):
        cspz.open(str(path))


def test_newer_format_raises_unsupported_error(map_path, tmp_path):
    # format_version: the u32 at byte 8 of the header, little-endian.
    with pytest.raises(cspz.UnsupportedError, match="newer"):
        cspz.open(copy_with(map_path, tmp_path, 8, (2).to_bytes(4, "little")))

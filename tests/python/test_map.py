"""cspz.compress and cspz.open: round trips against numpy arrays and the error bound in numpy."""
import numpy as np
import pytest

import cspz
from conftest import random_angles, voxel_angles


def max_error_on_free(field, restored, forbidden):
    free = ~forbidden
    return np.abs(restored[free].astype(np.float64) - field[free]).max() / np.abs(field[free]).max()


@pytest.mark.parametrize("field_codec", ["auto", "tt", "dct"])
def test_round_trip_holds_the_max_error_on_every_free_voxel(space, tmp_path, field_codec):
    field, forbidden, axes = space
    path = str(tmp_path / "m.cspz")
    summary = cspz.compress(field, forbidden, axes, path, max_error=1e-3, field_codec=field_codec)
    m = cspz.open(path)
    assert (m.rank, m.shape, m.axes) == (3, (13, 13, 13), axes)
    restored, restored_forbidden = m.decompress()
    assert restored.dtype == np.float32 and restored.shape == field.shape
    np.testing.assert_array_equal(restored_forbidden, forbidden)  # lossless mask
    assert max_error_on_free(field, restored, forbidden) <= 1e-3 * (1 + 1e-6)
    if field_codec != "auto":
        assert summary["field_codec"] == field_codec


def test_absolute_and_rms_rate_modes(space, tmp_path):
    field, forbidden, axes = space
    free = ~forbidden
    cspz.compress(field, forbidden, axes, str(tmp_path / "a.cspz"), max_abs_error=2e-3, field_codec="dct")
    restored, _ = cspz.open(str(tmp_path / "a.cspz")).decompress()
    assert np.abs(restored[free].astype(np.float64) - field[free]).max() <= 2e-3 * (1 + 1e-6)
    cspz.compress(field, forbidden, axes, str(tmp_path / "r.cspz"), rmse=1e-3, field_codec="dct")
    restored, _ = cspz.open(str(tmp_path / "r.cspz")).decompress()
    rms = np.sqrt(np.mean((restored[free].astype(np.float64) - field[free]) ** 2))
    assert rms / np.abs(field[free]).max() <= 1e-3 * (1 + 1e-6)


def test_float64_field_uint8_mask_and_nan_at_forbidden_voxels(space, tmp_path):
    field, forbidden, axes = space
    f64 = field.astype(np.float64)
    f64[forbidden] = np.nan
    path = str(tmp_path / "nan.cspz")
    cspz.compress(f64, forbidden.astype(np.uint8), axes, path, max_error=1e-3, field_name="torque", field_unit="Nm")
    m = cspz.open(path)
    assert (m.field_name, m.field_unit) == ("torque", "Nm")
    restored, restored_forbidden = m.decompress()
    np.testing.assert_array_equal(restored_forbidden, forbidden)
    assert max_error_on_free(field, restored, forbidden) <= 1e-3 * (1 + 1e-6)


def test_values_at_voxels_are_the_decoded_voxels(space, map_path):
    _, forbidden, axes = space
    m = cspz.open(map_path)
    restored, _ = m.decompress()
    index = np.argwhere(np.ones(forbidden.shape, dtype=bool))
    angles = voxel_angles(axes, index)
    np.testing.assert_array_equal(m.values(angles), restored.reshape(-1))
    np.testing.assert_array_equal(m.is_free(angles), ~forbidden.reshape(-1))
    assert m.value(angles[100]) == restored.reshape(-1)[100]
    assert m.free(angles[100]) == (not forbidden.reshape(-1)[100])


def test_nearest_values_at_random_angles(space, map_path):
    _, forbidden, axes = space
    m = cspz.open(map_path)
    restored, _ = m.decompress()
    angles = random_angles(axes, 5000, seed=1)
    nearest = np.rint((angles + 90.0) / 15.0).astype(int)
    np.testing.assert_array_equal(m.values(angles), restored[tuple(nearest.T)])
    np.testing.assert_array_equal(m.is_free(angles), ~forbidden[tuple(nearest.T)])


def linear_in_numpy(restored, forbidden, angles):
    """Multilinear over the free corners of each cell, weights renormalised; the nearest voxel
    when no corner of nonzero weight is free (cspz/reader.h)."""
    t = (angles + 90.0) / 15.0
    base = np.minimum(np.floor(t).astype(int), 11)
    frac = t - base
    out = np.empty(len(angles))
    for i in range(len(angles)):
        total = weight = 0.0
        for corner in np.ndindex(2, 2, 2):
            w = np.prod(np.where(np.array(corner) == 1, frac[i], 1 - frac[i]))
            voxel = tuple(base[i] + corner)
            if w > 0 and not forbidden[voxel]:
                total += w * restored[voxel]
                weight += w
        out[i] = total / weight if weight > 0 else restored[tuple(np.rint(t[i]).astype(int))]
    return out


def test_linear_interpolation_over_free_corners(space, map_path):
    _, forbidden, axes = space
    m = cspz.open(map_path)
    restored, _ = m.decompress()
    angles = random_angles(axes, 500, seed=2)
    np.testing.assert_allclose(m.values(angles, interpolation="linear"),
                               linear_in_numpy(restored, forbidden, angles), rtol=1e-5, atol=1e-6)


def test_any_dtype_and_strides_match_float64(space, map_path):
    _, _, axes = space
    m = cspz.open(map_path)
    angles = random_angles(axes, 10000, seed=3)  # more rows than one conversion batch
    expected = m.values(angles)
    wide = np.zeros((len(angles), 6))
    wide[:, ::2] = angles  # a strided float64 view, read in place
    np.testing.assert_array_equal(m.values(wide[:, ::2]), expected)
    np.testing.assert_array_equal(m.values(np.asfortranarray(angles)), expected)
    rounded = np.rint(angles)
    np.testing.assert_array_equal(m.values(rounded.astype(np.int32)), m.values(rounded))
    np.testing.assert_array_equal(m.is_free(rounded.astype(np.float32)), m.is_free(rounded))
    np.testing.assert_array_equal(m.values(angles.tolist()), expected)
    assert m.values(np.empty((0, 3))).shape == (0,)


def test_read_box_is_the_slice_of_the_whole_grid(map_path):
    m = cspz.open(map_path)
    restored, forbidden = m.decompress()
    field, box_forbidden = m.read_box([2, 0, 5], [7, 13, 6])
    assert field.shape == (5, 13, 1)
    np.testing.assert_array_equal(field, restored[2:7, 0:13, 5:6])
    np.testing.assert_array_equal(box_forbidden, forbidden[2:7, 0:13, 5:6])


def test_info_describes_the_file(space, map_path):
    field, forbidden, _ = space
    info = cspz.open(map_path).info()
    assert info["rank"] == 3 and info["voxels"] == field.size
    assert info["axes"] == [{"min_deg": -90.0, "max_deg": 90.0, "samples": 13}] * 3
    assert info["forbidden_fraction"] == pytest.approx(forbidden.mean())
    assert info["mask_codec"] and info["field_codec"] in ("tt", "dct")

"""The module and the cspz tool agree on the same file: query values and info."""
import json
import subprocess

import numpy as np

import cspz
from conftest import TOOL, random_angles


def cli(*args):
    return json.loads(subprocess.run([TOOL, *args], check=True, capture_output=True, text=True).stdout)


def test_values_equal_cspz_query(space, map_path, tmp_path):
    _, _, axes = space
    angles = random_angles(axes, 200, seed=4)
    points = tmp_path / "points.txt"
    points.write_text("\n".join(",".join(repr(a) for a in row) for row in angles))
    m = cspz.open(map_path)
    for interp in ("nearest", "linear"):
        answers = cli("query", map_path, "--points", str(points), "--interp", interp, "--json")
        # The tool prints the shortest decimal that reads back to the same float32.
        np.testing.assert_array_equal(m.values(angles, interpolation=interp),
                                      np.array([a["value"] for a in answers], dtype=np.float32))
        np.testing.assert_array_equal(m.is_free(angles), [a["free"] for a in answers])


def test_info_equals_cspz_info_json(map_path):
    assert cspz.open(map_path).info() == cli("info", map_path, "--json")

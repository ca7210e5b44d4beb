"""Shared pieces of the experiments' plots: CSV reading and drawing inchworm poses in a scene.

The poses come from the C++ side (pose_table.h: columns x0, y0, ..., xn, yn from the robot's
forward kinematics) and the scene from its JSON form (scene.h), so nothing here knows the robot.
"""
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402


def read_csv(path):
    """Rows of a CSV file as dicts of strings; [] when the file does not exist."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_json(path, default=None):
    if not os.path.exists(path):
        return default
    with open(path) as f:
        return json.load(f)


def joint_count(row):
    return sum(1 for k in row if k.startswith("q") and k[1:].isdigit())


def pose_points(row):
    """The joint positions P_0..P_n of one pose row as two lists (x, y)."""
    n = joint_count(row)
    xs = [float(row["x%d" % i]) for i in range(n + 1)]
    ys = [float(row["y%d" % i]) for i in range(n + 1)]
    return xs, ys


def draw_scene(ax, scene, x_lo, x_hi, y_lo, y_hi):
    """The truss (x < truss_x) and the obstacle boxes of a scene's JSON form."""
    truss = scene.get("truss_x")
    if truss is not None:
        ax.add_patch(Rectangle((x_lo, y_lo), truss - x_lo, y_hi - y_lo, color="0.75", zorder=0))
        ax.text(truss - 0.01, y_hi - 0.02, "truss", ha="right", va="top", fontsize=8)
    for box in scene.get("boxes", []):
        (x0, x1), (y0, y1) = box["x"], box["y"]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="tab:red", alpha=0.6, zorder=1))
    ax.plot([x_lo, x_hi], [0, 0], color="0.4", lw=0.8, zorder=0)


def draw_poses(ax, rows, scene, title, max_poses=12):
    """Up to max_poses poses evenly spread along the path (always the first and the last),
    coloured from dark purple (start) to yellow (goal), the foot's trace, and the scene."""
    picks = sorted(set([0, len(rows) - 1] +
                       [round(i * (len(rows) - 1) / max(1, max_poses - 1)) for i in range(max_poses)]))
    all_x = [x for r in rows for x in pose_points(r)[0]]
    all_y = [y for r in rows for y in pose_points(r)[1]]
    x_lo, x_hi = min(all_x + [0.0]) - 0.08, max(all_x) + 0.08
    y_lo, y_hi = min(all_y + [0.0]) - 0.08, max(all_y) + 0.08
    draw_scene(ax, scene, x_lo, x_hi, y_lo, y_hi)
    cmap = plt.get_cmap("viridis")
    for k, i in enumerate(picks):
        xs, ys = pose_points(rows[i])
        colour = cmap(k / max(1, len(picks) - 1))
        label = "start" if i == 0 else ("goal" if i == len(rows) - 1 else None)
        ax.plot(xs, ys, "-o", color=colour, lw=2, ms=3, zorder=3, label=label)
    foot = [pose_points(r) for r in rows]
    ax.plot([p[0][-1] for p in foot], [p[1][-1] for p in foot], ":", color="k", lw=1, zorder=2,
            label="free foot's trace")
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(y_lo, y_hi)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="lower right", fontsize=7)

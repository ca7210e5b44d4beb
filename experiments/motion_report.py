"""The main job's report: the planned motion as inchworm poses (motion.png) and report.md.

Usage: motion_report.py DIR
Reads DIR/motion_poses.csv and DIR/motion_scene.json (written by `cspz experiment motion`) and,
when present, DIR/info.txt (`cspz info`), DIR/plan.json (`cspz plan --json`) and DIR/steps.txt
(what the main job ran), and writes DIR/motion.png and DIR/report.md.
"""
import json
import os
import sys

from cspz_plots import draw_poses, plt, read_csv, read_json


def main(out):
    rows = read_csv(os.path.join(out, "motion_poses.csv"))
    scene = read_json(os.path.join(out, "motion_scene.json"), {})
    plan = read_json(os.path.join(out, "plan.json"), {})
    if not rows:
        sys.exit("motion_report.py: %s has no poses" % os.path.join(out, "motion_poses.csv"))
    fig, ax = plt.subplots(figsize=(6, 6))
    cost = plan.get("cost")
    title = "planned motion: %d configurations" % len(rows)
    if cost is not None:
        title += ", cost %.4g %s" % (cost, plan.get("cost_unit", ""))
    draw_poses(ax, rows, scene, title + "\n(purple = start, yellow = goal)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "motion.png"), dpi=110)

    lines = ["# cspz main job", ""]
    steps = os.path.join(out, "steps.txt")
    if os.path.exists(steps):
        lines += ["## Steps", "", "```", open(steps).read().rstrip(), "```", ""]
    info = os.path.join(out, "info.txt")
    if os.path.exists(info):
        lines += ["## `cspz info`", "", "```", open(info).read().rstrip(), "```", ""]
    if plan:
        lines += ["## The plan", "",
                  "Planner %s, %d configurations from %s to %s (degrees), cost %.6g %s." % (
                      plan.get("planner"), len(plan.get("path", [])), plan.get("start"), plan.get("goal"),
                      plan.get("cost", float("nan")), plan.get("cost_unit", ""))]
        if "compare" in plan:
            c = plan["compare"]
            lines += ["", "| raw vs restored | value |", "|---|---|"]
            for key in ("identical", "same_vertices", "cost_raw", "cost_restored", "cost_relative_difference",
                        "summed_abs_field_difference", "cost_restored_path_on_raw"):
                if key in c:
                    lines.append("| %s | %s |" % (key, json.dumps(c[key])))
        lines.append("")
    lines += ["## The motion", "",
              "![planned motion](motion.png)", "",
              "The default inchworm drawn at %d configurations spread evenly along the path, purple at "
              "the start and yellow at the goal; the dotted line is the free foot's trace, grey the "
              "truss (x < 0), red the obstacle box." % min(12, len(rows)), ""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: motion_report.py DIR")
    main(sys.argv[1])

"""The paper experiment's plots and report: reads the CSV files `cspz experiment paper` wrote
into DIR (experiments/sections.h lists their columns) and writes PNGs and DIR/report.md.

Usage: paper_report.py DIR
A section whose CSV is absent is reported as missing, with the reason sections.json gives.
"""
import os
import sys

from cspz_plots import draw_poses, plt, read_csv, read_json

OUT = None


def path(name):
    return os.path.join(OUT, name)


def save(fig, name):
    fig.tight_layout()
    fig.savefig(path(name), dpi=110)
    plt.close(fig)


def fmt_bytes(n):
    n = float(n)
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return ("%d %s" % (n, unit)) if unit == "B" else ("%.3g %s" % (n, unit))
        n /= 1000.0


def section_csv(sections, name, csv):
    """The rows of a section's CSV file, or none when this run did not produce the section (a file
    left by an earlier run in the same folder is not this run's)."""
    return read_csv(path(csv)) if sections.get(name, {}).get("status") == "done" else []


def missing(lines, sections, name, what):
    note = sections.get(name, {}).get("note", "not run")
    lines += ["*%s: not produced in this run (%s).*" % (what, note), ""]


# ---- Tables 1 and 2, Figure 6 ----

def rate_label(row):
    return ("T = %s" % row["rate_value"]) if row["rate_mode"] == "threshold" else ("E = %s" % row["rate_value"])


def tables(lines, sections, options):
    rows = section_csv(sections, "tables", "compression.csv")
    lines += ["## Tables 1 and 2: compressed size and normalised MSE", ""]
    if not rows:
        missing(lines, sections, "tables", "Tables 1 and 2 and Figure 6")
        return
    joints = sorted({int(r["joints"]) for r in rows})
    rates = []
    for r in rows:
        if rate_label(r) not in rates:
            rates.append(rate_label(r))
    cell = {(rate_label(r), int(r["joints"])): r for r in rows}
    head = "| rate | " + " | ".join("%d joints" % j for j in joints) + " |"
    sep = "|---" * (len(joints) + 1) + "|"
    lines += ["Table 1: compressed file bytes (field + mask + index), the field codec (tt or dct, whichever "
              "gave the smaller field at that rate; the threshold rows are the DCT's), and in brackets the ratio "
              "against 8-bit raw samples (one byte a voxel: the paper's 47 MB for 6 joints) / against float32.", "",
              head, sep]
    for rate in rates:
        cells = []
        for j in joints:
            r = cell.get((rate, j))
            cells.append("%s %s (%.3g / %.3g)" % (fmt_bytes(r["file_bytes"]), r.get("field_codec", ""),
                                                   float(r["ratio_vs_8bit"]), float(r["ratio_vs_float32"]))
                         if r else "")
        lines.append("| %s | %s |" % (rate, " | ".join(cells)))
    streamed = sorted({int(r["joints"]) for r in rows if r.get("mask_codec") == "mask-analytic"})
    if streamed:
        lines += ["", "Streamed (never held in memory): %s joints. Their files store the robot and an analytic "
                  "mask (no mask bytes: readers rerun the collision check), so their sizes are the field's "
                  "alone plus the index." % ", ".join(str(j) for j in streamed)]
    lines += ["", "Table 2: normalised MSE (mean over free voxels of (restored - raw)^2 / max|raw|^2), and "
              "in brackets the normalised maximum error.", "", head, sep]
    for rate in rates:
        cells = []
        for j in joints:
            r = cell.get((rate, j))
            cells.append("%.3g (%.3g)" % (float(r["normalised_mse"]), float(r["normalised_max_error"])) if r else "")
        lines.append("| %s | %s |" % (rate, " | ".join(cells)))
    lines.append("")

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for j in joints:
        sel = [r for r in rows if int(r["joints"]) == j and r["rate_mode"] == "threshold"]
        ax[0].loglog([float(r["rate_value"]) for r in sel], [float(r["file_bytes"]) for r in sel], "-o", label="%d joints" % j)
        ax[1].loglog([float(r["rate_value"]) for r in sel], [float(r["normalised_mse"]) for r in sel], "-o", label="%d joints" % j)
    ax[0].set_xlabel("threshold T")
    ax[0].set_ylabel("compressed bytes")
    ax[1].set_xlabel("threshold T")
    ax[1].set_ylabel("normalised MSE")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    save(fig, "tables.png")
    lines += ["![size and error against threshold](tables.png)", "",
              "Tables 1 and 2 as curves: compressed bytes (left) and normalised MSE (right) against the "
              "threshold, one curve per number of joints.", ""]

    t = options.get("figure6_threshold", 1.0)
    sel = sorted([r for r in rows if r["rate_mode"] == "threshold" and float(r["rate_value"]) == t],
                 key=lambda r: int(r["joints"]))
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.semilogy([int(r["joints"]) for r in sel], [float(r["normalised_mse"]) for r in sel], "-o")
    ax.set_xlabel("joints")
    ax.set_ylabel("normalised MSE")
    ax.set_title("normalised MSE against joints at T = %g" % t, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    save(fig, "mse_vs_joints.png")
    lines += ["## Figure 6: error against the number of joints", "",
              "![normalised MSE against joints](mse_vs_joints.png)", "",
              "Normalised MSE against the number of joints at threshold T = %g." % t, ""]


# ---- Figure 4 ----

def entropy(lines, sections, options):
    rows = section_csv(sections, "entropy", "entropy.csv")
    lines += ["## Figure 4: entropy against resolution", ""]
    if not rows:
        missing(lines, sections, "entropy", "Figure 4")
        return
    step = [float(r["step_deg"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(step, [float(r["value_entropy_bits"]) for r in rows], "-o", label="values H_values")
    ax.plot(step, [float(r["difference_entropy_bits"]) for r in rows], "-s", label="neighbour differences H_differences")
    ax.invert_xaxis()
    ax.set_xlabel("sampling step (degrees; resolution rises to the right)")
    ax.set_ylabel("entropy (bits per sample)")
    ax.set_title("%d-joint torque map quantised to 8 bits" % options.get("entropy_joints", 4), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "entropy.png")
    lines += ["![entropy against resolution](entropy.png)", "",
              "Shannon entropy of the %d-joint torque map against the sampling step. The free voxels' torque "
              "tau is quantised to 8-bit levels q = round(127 tau / max|tau|) (max over free voxels of that map); "
              "H_values is the entropy of the histogram of q, H_differences that of q(next) - q between "
              "neighbours along the last joint where both are free (bits per sample). Steps are those of 5..40 "
              "degrees that divide the 180-degree range." % options.get("entropy_joints", 4), "",
              "| step (deg) | samples/joint | free voxels | H_values | H_differences |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %s | %.4f | %.4f |" % (r["step_deg"], r["samples"], r["free_voxels"],
                                                       float(r["value_entropy_bits"]), float(r["difference_entropy_bits"])))
    lines.append("")


# ---- Figure 3 ----

def slices(lines, sections, options):
    levels = section_csv(sections, "slices", "slice_levels.csv")
    rows = section_csv(sections, "slices", "slices.csv")
    lines += ["## Figure 3: the 3-joint torque map at several compression levels", ""]
    if not rows:
        missing(lines, sections, "slices", "Figure 3")
        return
    q1s = []
    for r in rows:
        if r["joint1_deg"] not in q1s:
            q1s.append(r["joint1_deg"])
    vmax = max(abs(float(r["value"])) for r in rows if r["free"] == "1")
    fig, axes = plt.subplots(len(levels), len(q1s), figsize=(3.4 * len(q1s) + 1, 3.2 * len(levels) + 0.4),
                             squeeze=False, layout="constrained")
    import numpy as np
    for li, level in enumerate(levels):
        for si, q1 in enumerate(q1s):
            sel = [r for r in rows if r["level"] == level["level"] and r["joint1_deg"] == q1]
            q2 = sorted({float(r["joint2_deg"]) for r in sel})
            q3 = sorted({float(r["joint3_deg"]) for r in sel})
            img = np.full((len(q2), len(q3)), np.nan)
            for r in sel:
                if r["free"] == "1":
                    img[q2.index(float(r["joint2_deg"])), q3.index(float(r["joint3_deg"]))] = float(r["value"])
            ax = axes[li][si]
            ax.set_facecolor("0.2")
            im = ax.imshow(img, origin="lower", cmap="coolwarm", vmin=-vmax, vmax=vmax,
                           extent=[q3[0], q3[-1], q2[0], q2[-1]], aspect="auto")
            ax.set_xlabel("joint 3 (deg)", fontsize=8)
            ax.set_ylabel("joint 2 (deg)", fontsize=8)
            caption = level["level"] if level["level"] == "raw" else "%s: %s, MSE %.2g" % (
                level["level"], fmt_bytes(level["bytes"]), float(level["normalised_mse"]))
            if level["level"] == "raw":
                caption += " (%s float32)" % fmt_bytes(level["bytes"])
            ax.set_title("%s\njoint 1 = %s deg" % (caption, q1), fontsize=8)
    fig.colorbar(im, ax=axes, shrink=0.6, label="tau1 (N m)")
    fig.savefig(path("slices.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)
    lines += ["![slices of the 3-joint map](slices.png)", "",
              "Slices of the 3-joint torque map tau1 (joint 1 fixed; joint 2 up, joint 3 across); dark grey "
              "voxels are forbidden. Rows: " + "; ".join(
                  "%s (%s, normalised MSE %.3g)" % (l["level"], fmt_bytes(l["bytes"]), float(l["normalised_mse"]))
                  for l in levels) + ".", ""]
    note = sections.get("slices", {}).get("note")
    if note:
        lines += ["*Note: %s.*" % note, ""]


# ---- Figure 7 ----

def roadmap(lines, sections, options):
    rows = section_csv(sections, "roadmap", "roadmap.csv")
    poses = section_csv(sections, "roadmap", "roadmap_path.csv")
    task = read_json(path("roadmap_task.json"), {})
    lines += ["## Figure 7: the roadmap on raw and restored data", ""]
    if not rows:
        missing(lines, sections, "roadmap", "Figure 7")
        return
    labels = []
    for p in poses:
        if p["label"] not in labels:
            labels.append(p["label"])
    fig, axes = plt.subplots(1, len(labels) + 1, figsize=(5 * (len(labels) + 1), 5), squeeze=False)
    first = rows[0]
    for k, label in enumerate(labels):
        sel = [p for p in poses if p["label"] == label]
        cost = first["cost_raw"] if label == "raw" else first["cost_restored"]
        draw_poses(axes[0][k], sel, task.get("scene", {}),
                   "%s data: %d voxels, cost %.4g N m rad (seed %s)" % (label, len(sel), float(cost), first["seed"]))
    ax = axes[0][len(labels)]
    for label, style in zip(labels, ["-o", "--s"]):
        sel = [p for p in poses if p["label"] == label]
        ax.plot([float(p["q1"]) for p in sel], [float(p["q2"]) for p in sel], style, label=label, ms=4)
        verts = [p for p in sel if p["vertex"] == "1"]
        ax.plot([float(p["q1"]) for p in verts], [float(p["q2"]) for p in verts], "k*", ms=9)
    ax.set_xlabel("joint 1 (deg)")
    ax.set_ylabel("joint 2 (deg)")
    ax.set_title("paths projected on joints 1 and 2 (stars: roadmap vertices)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "roadmap.png")
    lines += ["![roadmap paths](roadmap.png)", "",
              "The default climbing step of the %d-joint inchworm (start %s, goal %s, degrees) planned by the "
              "roadmap (%s anchors) on each data set: robot poses along the path (purple = start, yellow = goal) "
              "and the paths projected on joints 1 and 2." % (
                  options.get("roadmap_joints", 6), task.get("start_deg"), task.get("goal_deg"), first["anchors"]), ""]
    restored = task.get("restored")
    if restored:
        lines += ["Restored data: %s (%s)." % (restored.get("rate"), fmt_bytes(restored.get("bytes", 0))), ""]
    lines += ["| seed | found raw/restored | identical | cost raw | cost restored | relative difference | "
              "summed abs torque difference |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s/%s | %s | %s | %s | %s | %s |" % (
            r["seed"], r["found_raw"], r["found_restored"] or "-", r["identical"] or "-", r["cost_raw"],
            r["cost_restored"] or "-", r["cost_relative_difference"] or "-", r["summed_abs_field_difference"] or "-"))
    if rows[0]["identical"]:
        same = sum(1 for r in rows if r["identical"] == "1")
        worst = max(abs(float(r["cost_relative_difference"])) for r in rows)
        lines += ["", "Identical paths in %d of %d runs; largest |relative cost difference| %.3g." % (same, len(rows), worst)]
    lines.append("")
    note = sections.get("roadmap", {}).get("note")
    if note:
        lines += ["*Note: %s.*" % note, ""]


def zfp(lines, sections, options):
    lines += ["## Comparison with zfp", ""]
    rows = section_csv(sections, "zfp", "zfp.csv")
    if not rows:
        missing(lines, sections, "zfp", "The zfp comparison")
        return
    cspz = {(r["joints"], float(r["rate_value"])): r for r in section_csv(sections, "tables", "compression.csv")
            if r["rate_mode"] == "max-error"}
    lines += ["zfp 1.0 (fixed-accuracy mode, the array folded to 4 axes where it has more) on the same raw "
              "arrays, at the largest tolerance (searched up and down from the bound) whose maximum error over free "
              "voxels meets the same normalised bound as cspz's `--max-error`. cspz's field section is the like-for-like figure (zfp stores no "
              "mask); the whole cspz file adds the mask and the index.", "",
              "| joints | max error | zfp bytes | zfp max error | cspz field bytes | cspz max error | "
              "zfp / cspz field | cspz file bytes |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        c = cspz.get((r["joints"], float(r["max_error"])))
        ratio = "%.3g" % (float(r["zfp_bytes"]) / float(c["field_bytes"])) if c and float(c["field_bytes"]) > 0 else "-"
        lines.append("| %s | %s | %s | %.3g | %s | %s | %s | %s |" % (
            r["joints"], r["max_error"], r["zfp_bytes"], float(r["zfp_max_error"]),
            c["field_bytes"] if c else "-", "%.3g" % float(c["normalised_max_error"]) if c else "-", ratio,
            c["file_bytes"] if c else "-"))
    lines.append("")


def main(out):
    global OUT
    OUT = out
    meta = read_json(path("sections.json"), {})
    sections, options = meta.get("sections", {}), meta.get("options", {})
    lines = ["# The paper's experiments, rerun by `cspz experiment paper`", "",
             "Sampling: the default inchworm of doc/design.md (tau1 at joint 1), %s samples per joint unless "
             "stated. Errors are over free voxels, normalised by max |raw| over free voxels." %
             options.get("samples_per_joint", 19), ""]
    for section in (tables, entropy, slices, roadmap, zfp):
        section(lines, sections, options)
    lines += ["## Run", "", "| section | status | seconds |", "|---|---|---|"]
    for name, s in sections.items():
        lines.append("| %s | %s | %s |" % (name, s.get("status"), "%.1f" % s["seconds"] if "seconds" in s else "-"))
    lines.append("")
    with open(path("report.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: paper_report.py DIR")
    main(sys.argv[1])

#!/usr/bin/env python3
"""Plot one `histvs replay --out DIR` as DIR/figure.png (docs/replay.md).

Panels: the commanded velocity per frame; the feature error with the stage
and the frames where the servo stopped or was started again; with poses, the
angle between the command and the true direction to the goal against the
frame and against the distance to the goal; and the predicted against the
measured change of the stage's |e|^2 from each frame to the next.

Usage: /usr/bin/python3 scripts/plot_replay.py DIR [--out FILE]
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    print("plot_replay.py needs matplotlib: apt-get install python3-matplotlib, "
          "and run it with /usr/bin/python3", file=sys.stderr)
    sys.exit(2)

from plot_run import save_atomic  # noqa: E402  (beside this script, installed with it)

NUMERIC = ["frame", "number", "stage", "iteration", "restarted", "feature_error", "vx", "vy", "vz", "wx", "wy", "wz",
           "goal_translation_m", "goal_rotation_deg", "angle_deg", "translation_angle_deg",
           "rotation_angle_deg", "predicted_change", "measured_change"]


def fail(msg):
    print(f"plot_replay.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    """Column -> numpy array (NaN where a cell is empty: unknown), and the statuses."""
    if not os.path.isfile(path):
        fail(f"{path} not found")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in NUMERIC + ["status"] if c not in (reader.fieldnames or [])]
        if missing:
            fail(f"{path}: missing columns {', '.join(missing)}")
        rows = list(reader)
    if not rows:
        fail(f"{path}: no frames")
    cols = {c: np.array([float(r[c]) if r[c] != "" else math.nan for r in rows]) for c in NUMERIC}
    cols["status"] = [r["status"] for r in rows]
    return cols


def read_json(path):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_replay.py: warning: cannot read {path}: {e}", file=sys.stderr)
        return {}
    return j if isinstance(j, dict) else {}


def mark_events(ax, cols):
    """Dotted: a stage switch; red: the servo stopped; green: started again."""
    frame = cols["number"]
    for i in np.nonzero(np.diff(cols["stage"]) > 0)[0]:
        ax.axvline(frame[i + 1], color="0.4", linestyle=":", linewidth=1)
    for f, s, r in zip(frame, cols["status"], cols["restarted"]):
        if s not in ("running", "stage-switched"):
            ax.axvline(f, color="C3", linewidth=0.8, alpha=0.6)
        if r > 0:
            ax.axvline(f, color="C2", linewidth=0.8, alpha=0.6)


def make_figure(cols, summary):
    has_poses = np.isfinite(cols["goal_translation_m"]).any()
    has_changes = np.isfinite(cols["predicted_change"]).any()
    fig = plt.figure(figsize=(15, 9.5 if has_poses else 6.5), constrained_layout=True)
    rows = 2 if has_poses else 1
    grid = fig.add_gridspec(rows, 3)
    frame = cols["number"]

    ax = fig.add_subplot(grid[0, 0])
    for key, label in zip(["vx", "vy", "vz"], ["$v_x$", "$v_y$", "$v_z$"]):
        ax.plot(frame, cols[key], label=label, linewidth=1.2)
    ax.set(title="(a) commanded translation", xlabel="frame", ylabel="m/s")
    ax.legend(fontsize="small")
    axes = [ax]
    ax = fig.add_subplot(grid[0, 1])
    for key, label in zip(["wx", "wy", "wz"], [r"$\omega_x$", r"$\omega_y$", r"$\omega_z$"]):
        ax.plot(frame, cols[key], label=label, linewidth=1.2)
    ax.set(title="(b) commanded rotation", xlabel="frame", ylabel="rad/s")
    ax.legend(fontsize="small")
    axes.append(ax)
    ax = fig.add_subplot(grid[0, 2])
    err = cols["feature_error"]
    ax.plot(frame, err, color="C0", linewidth=1.2, label="feature error")
    if np.all(err > 0):
        ax.set_yscale("log")
    ax.set(title="(c) feature error of the stage", xlabel="frame\n(dotted: next stage; red: stopped; green: restarted)",
           ylabel="error")
    axes.append(ax)
    for a in axes:
        a.grid(True, alpha=0.3)
        a.axhline(0.0, color="0.7", linewidth=0.6)
        mark_events(a, cols)

    if has_poses:
        ax = fig.add_subplot(grid[1, 0])
        for key, label, style in [("angle_deg", "6-D (t / Z, rotation)", "-"),
                                  ("translation_angle_deg", "translation", "--"),
                                  ("rotation_angle_deg", "rotation", ":")]:
            ax.plot(frame, cols[key], style, label=label, linewidth=1.2)
        median = summary.get("goal_angle", {}).get("median_deg")
        if median is not None:
            ax.axhline(median, color="C3", linewidth=0.8, label=f"median {median:.1f} deg")
        ax.axhline(90, color="0.5", linewidth=0.6)
        ax.set(title="(d) angle between the command\nand the way to the goal", xlabel="frame",
               ylabel="deg", ylim=(0, 180))
        ax.legend(fontsize="small")
        ax.grid(True, alpha=0.3)

        ax = fig.add_subplot(grid[1, 1])
        dist = cols["goal_translation_m"] * 1e3
        ok = np.isfinite(cols["angle_deg"])
        sc = ax.scatter(dist[ok], cols["angle_deg"][ok], c=cols["goal_rotation_deg"][ok], cmap="viridis", s=18)
        fig.colorbar(sc, ax=ax, label="rotation to the goal (deg)")
        ax.set(title="(e) angle against the distance to the goal", xlabel="translation to the goal (mm)",
               ylabel="angle (deg)", ylim=(0, 180))
        ax.grid(True, alpha=0.3)

        ax = fig.add_subplot(grid[1, 2])
        if has_changes:
            p, m = cols["predicted_change"], cols["measured_change"]
            ok = np.isfinite(p) & np.isfinite(m)
            ax.scatter(p[ok], m[ok], s=18, c=frame[ok], cmap="plasma")
            lim = max(np.abs(p[ok]).max(), np.abs(m[ok]).max()) * 1.1 if ok.any() else 1
            ax.plot([-lim, lim], [-lim, lim], color="0.5", linewidth=0.8)
            corr = summary.get("predicted_change", {}).get("correlation")
            title = "(f) change of |e|^2 to the next frame"
            if corr is not None:
                title += f"\n(correlation {corr:.2f})"
            ax.set(title=title, xlabel="predicted by the interaction matrix", ylabel="measured")
            ax.grid(True, alpha=0.3)
        else:
            ax.text(0.5, 0.5, "no predicted change\n(consecutive poses needed,\nunweighted stages only)",
                    ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()

    title = (f"histvs replay | {summary.get('method', '?')} | {len(frame)} frames | "
             f"restarts {summary.get('restarts', '?')} | Z = {summary.get('constant_z_m', float('nan')):.3g} m")
    median = summary.get("goal_angle", {}).get("median_deg")
    if median is not None:
        title += f" | median angle to the goal {median:.1f} deg"
    fig.suptitle(title, fontsize="large")
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="the folder histvs replay --out wrote")
    ap.add_argument("--out", help="the figure's file (default DIR/figure.png)")
    args = ap.parse_args()
    cols = read_rows(os.path.join(args.dir, "replay.csv"))
    summary = read_json(os.path.join(args.dir, "replay.json"))
    fig = make_figure(cols, summary)
    out = args.out or os.path.join(args.dir, "figure.png")
    save_atomic(fig, out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Plot one `histvs servo --out DIR` run as DIR/figure.png and DIR/figure.pdf.

Layout follows Fig. 6 of Bateux & Marchand (ICRA 2015): velocities, feature
error, pose errors against iteration, and a row of initial/desired/final and
difference images.

Usage: /usr/bin/python3 scripts/plot_run.py DIR [--out FILE]
"""
import argparse
import csv
import json
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    print("plot_run.py needs matplotlib: apt-get install python3-matplotlib, "
          "and run it with /usr/bin/python3", file=sys.stderr)
    sys.exit(2)

COLUMNS = ["iteration", "time_s", "vx", "vy", "vz", "wx", "wy", "wz", "feature_error",
           "translation_error_m", "rotation_error_deg"]
IMAGES = [("initial.png", "initial I"), ("desired.png", "desired I*"), ("final.png", "final I"),
          ("diff_initial.png", "I - I* at start"), ("diff_final.png", "I - I* at end")]
TRANSLATION_THRESHOLD_MM = 1.0
ROTATION_THRESHOLD_DEG = 0.1


def fail(msg):
    print(f"plot_run.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_trajectory(path):
    """Return a dict column -> numpy array; 'stage' is included when present."""
    if not os.path.isfile(path):
        fail(f"{path} not found")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader, [])]
        if header[:len(COLUMNS)] != COLUMNS:
            fail(f"{path}: unexpected header {header!r}, expected {','.join(COLUMNS)}[,...,stage,...]")
        names = COLUMNS + (["stage"] if "stage" in header else [])
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                fail(f"{path}:{lineno}: expected {len(header)} fields, got {len(row)}")
            try:
                rows.append([float(row[header.index(n)]) for n in names])
            except ValueError as e:
                fail(f"{path}:{lineno}: {e}")
    if not rows:
        fail(f"{path}: no data rows")
    data = np.array(rows)
    return {n: data[:, i] for i, n in enumerate(names)}


def read_summary(path):
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_run.py: warning: cannot read {path}: {e}", file=sys.stderr)
        return {}
    return summary if isinstance(summary, dict) else {}


def read_grey(path):
    """Load an 8-bit grey PNG as values in [0, 255], or None if unreadable."""
    try:
        img = mpimg.imread(path)
    except (OSError, ValueError, SyntaxError):
        return None
    if img.ndim == 3:
        img = img[..., 0]
    # imread returns PNGs as floats in [0, 1]
    return img * 255.0 if img.dtype.kind == "f" else img.astype(float)


def stage_kinds(summary):
    """The kinds of the method's stages ('histogram', 'photometric'), in order."""
    method = summary.get("method", {})
    stages = method.get("stages", []) if isinstance(method, dict) else []
    return [st.get("kind", "?") if isinstance(st, dict) else str(st) for st in stages]


def title_text(summary, traj):
    method = summary.get("method", {})
    name = method.get("name", "?") if isinstance(method, dict) else str(method)
    success = summary.get("success")
    ok = "?" if success is None else ("yes" if success else "no")
    iters = summary.get("iterations", len(traj["iteration"]))
    t_mm = summary.get("final_translation_error_m", traj["translation_error_m"][-1]) * 1e3
    r_deg = summary.get("final_rotation_error_deg", traj["rotation_error_deg"][-1])
    return (f"{summary.get('scenario', '?')} | method: {name} ({'+'.join(stage_kinds(summary))}) | "
            f"converged: {ok} ({summary.get('termination', '?')}) | "
            f"iterations: {iters} | final error: {t_mm:.3g} mm, {r_deg:.3g} deg")


def mark_stages(ax, traj):
    """A dotted line where the servo switched to its next stage."""
    if "stage" not in traj:
        return
    it, stage = traj["iteration"], traj["stage"]
    for i in np.nonzero(np.diff(stage))[0]:
        ax.axvline(it[i + 1], color="0.4", linestyle=":", linewidth=1)


def plot_lines(ax, traj, keys, labels, ylabel, title):
    for key, label in zip(keys, labels):
        ax.plot(traj["iteration"], traj[key], label=label, linewidth=1.2)
    ax.axhline(0.0, color="0.7", linewidth=0.6)
    ax.set(title=title, xlabel="iteration", ylabel=ylabel)
    ax.legend(loc="best", fontsize="small")


def plot_log(ax, it, y, threshold, ylabel, title):
    ax.plot(it, y, color="C0", linewidth=1.2)
    if threshold is not None:
        ax.axhline(threshold, color="C3", linestyle="--", linewidth=1,
                   label=f"success threshold {threshold:g} {ylabel}")
        ax.legend(loc="best", fontsize="small")
    if np.all(y > 0):
        ax.set_yscale("log")
    ax.set(title=title, xlabel="iteration", ylabel=ylabel)


def make_figure(run_dir, traj, summary):
    fig = plt.figure(figsize=(15, 11), constrained_layout=True)
    grid = fig.add_gridspec(3, 6, height_ratios=[1, 1, 0.9])
    it = traj["iteration"]

    ax = fig.add_subplot(grid[0, 0:3])
    plot_lines(ax, traj, ["vx", "vy", "vz"], ["$v_x$", "$v_y$", "$v_z$"], "m/s",
               "(a) translational velocity")
    axes = [ax]
    ax = fig.add_subplot(grid[0, 3:6])
    plot_lines(ax, traj, ["wx", "wy", "wz"], [r"$\omega_x$", r"$\omega_y$", r"$\omega_z$"],
               "rad/s", "(b) rotational velocity")
    axes.append(ax)

    kinds = set(stage_kinds(summary))
    flabel = {frozenset({"histogram"}): "Matusita distance (sum over windows)",
              frozenset({"photometric"}): "mean squared intensity error"}.get(
                  frozenset(kinds), "feature error of the current stage")
    specs = [(traj["feature_error"], None, flabel, "(c) feature error"),
             (traj["translation_error_m"] * 1e3, TRANSLATION_THRESHOLD_MM, "mm",
              "(d) translation error"),
             (traj["rotation_error_deg"], ROTATION_THRESHOLD_DEG, "deg", "(e) rotation error")]
    for col, (y, thr, ylabel, title) in enumerate(specs):
        ax = fig.add_subplot(grid[1, 2 * col:2 * col + 2])
        plot_log(ax, it, y, thr, ylabel, title)
        axes.append(ax)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.set_xlim(it[0], it[-1] if it[-1] > it[0] else it[0] + 1)
        mark_stages(ax, traj)

    images = grid[2, :].subgridspec(1, len(IMAGES))
    for col, (name, label) in enumerate(IMAGES):
        ax = fig.add_subplot(images[0, col])
        img = read_grey(os.path.join(run_dir, name))
        if img is None:
            ax.text(0.5, 0.5, f"{name}\nmissing", ha="center", va="center",
                    transform=ax.transAxes)
        else:
            ax.imshow(img, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
        ax.set_title(label)
        ax.set_xticks([])
        ax.set_yticks([])

    fig.suptitle(title_text(summary, traj), fontsize="large")
    return fig


def save_atomic(fig, path, dpi=120):
    """Writes the figure to a temporary file beside `path` and renames it
    there, in the format its extension names (plot_replay.py and
    real_robot_report.py use it too)."""
    directory = os.path.dirname(os.path.abspath(path))
    fmt = os.path.splitext(path)[1].lstrip(".") or "png"
    fd, tmp = tempfile.mkstemp(prefix=".figure-", suffix="." + fmt, dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, dpi=dpi)
        # mkstemp creates the file 0600; give it the usual umask-based mode
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", help="directory written by `histvs servo --out DIR`")
    parser.add_argument("--out", help="PNG path (default DIR/figure.png); a PDF is written beside it")
    args = parser.parse_args()

    if not os.path.isdir(args.run_dir):
        fail(f"{args.run_dir} is not a directory")
    traj = read_trajectory(os.path.join(args.run_dir, "trajectory.csv"))
    summary = read_summary(os.path.join(args.run_dir, "summary.json"))

    out = args.out or os.path.join(args.run_dir, "figure.png")
    fig = make_figure(args.run_dir, traj, summary)
    save_atomic(fig, out)
    save_atomic(fig, os.path.splitext(out)[0] + ".pdf")
    print(out)


if __name__ == "__main__":
    main()

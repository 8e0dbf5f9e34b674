#!/usr/bin/env python3
"""Plot the figures of a `histvs study compare` output folder DIR.

Writes DIR/rates.png, DIR/final_errors.png, DIR/success_vs_offset.png,
DIR/iterations.png and, when results.csv has a numeric `nonplanarity` column
(histvs study depth), DIR/success_vs_nonplanarity.png, one panel per
`scene_kind`; when it has `condition` and `scale` columns (histvs study
compare), DIR/condition_matrix.png (success and precise rates, groups by
conditions) and, with several scales, DIR/success_vs_condition.png, one
panel per condition; when it has a `roll_deg` column (study compare
--draws-kind look-at), DIR/success_vs_roll.png, the success rate by the
draws' roll about the optical axis. Groups are the values of --group-by
(default: method), in order of first appearance with photometric first.

Usage: /usr/bin/python3 scripts/plot_study.py DIR [--group-by COLUMN]
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    print("plot_study.py needs matplotlib: apt-get install python3-matplotlib, "
          "and run it with /usr/bin/python3", file=sys.stderr)
    sys.exit(2)

COLUMNS = ("run,draw,method,tx_m,ty_m,tz_m,rx_deg,ry_deg,rz_deg,offset_translation_m,"
           "offset_rotation_deg,success,precise,iterations,switch_iteration,final_translation_m,"
           "final_rotation_deg,stop_reason").split(",")
NUMERIC = ["offset_translation_m", "offset_rotation_deg", "success", "precise", "iterations",
           "final_translation_m", "final_rotation_deg"]
SUMMARY_KEYS = {"scenario": str, "draws": int, "max_translation_m": (int, float),
                "max_rotation_deg": (int, float), "methods": dict}
SUCCESS_MM, SUCCESS_DEG = 1.0, 0.1
PRECISE_MM, PRECISE_DEG = 0.1, 0.01
FLOOR_MM, FLOOR_DEG = 1e-5, 1e-6
GREEN, RED = "tab:green", "tab:red"


def fail(msg):
    print(f"plot_study.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_results(path, group_by):
    """Return (columns: dict name -> list of str, numeric: dict name -> np.array)."""
    if not os.path.isfile(path):
        fail(f"{path} not found")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader, [])]
        if header[:len(COLUMNS)] != COLUMNS:
            fail(f"{path}: unexpected header {header!r}, expected {','.join(COLUMNS)}[,extra...]")
        if group_by not in header:
            fail(f"{path}: no column {group_by!r} for --group-by (columns: {','.join(header)})")
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                fail(f"{path}:{lineno}: expected {len(header)} fields, got {len(row)}")
            rows.append(row)
    if not rows:
        fail(f"{path}: no data rows")
    cols = {name: [r[i].strip() for r in rows] for i, name in enumerate(header)}
    num = {}
    # A run that raised (stop_reason error) has empty cells for what it never
    # reached: NaN, which the figures leave out.
    failed = [r == "error" for r in cols["stop_reason"]]
    for name in NUMERIC + [c for c in ("nonplanarity",) if c in cols]:
        try:
            num[name] = np.array([math.nan if f and v == "" else float(v) for v, f in zip(cols[name], failed)])
        except ValueError as e:
            if name in NUMERIC:  # a non-numeric nonplanarity just skips its figure
                fail(f"{path}: column {name}: {e}")
    for name in ("success", "precise"):
        if not np.isin(num[name], (0, 1)).all():
            fail(f"{path}: column {name} must be 0 or 1")
    return cols, num


def read_summary(path):
    if not os.path.isfile(path):
        fail(f"{path} not found")
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if not isinstance(summary, dict):
        fail(f"{path}: expected a JSON object")
    for key, kind in SUMMARY_KEYS.items():
        if not isinstance(summary.get(key), kind) or isinstance(summary.get(key), bool):
            fail(f"{path}: missing or malformed key {key!r}")
    return summary


def group_order(values):
    return sorted(dict.fromkeys(values), key=lambda m: m != "photometric")  # stable sort


def save_atomic(fig, path):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", suffix=".png.tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", dpi=120)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    finally:
        plt.close(fig)
    print(path)


def label_ticks(ax, groups):
    ax.set_xticks(range(len(groups)))
    rotate = max(map(len, groups)) * len(groups) > 60
    ax.set_xticklabels(groups, rotation=25 if rotate else 0, ha="right" if rotate else "center")


def strip_box(ax, data, groups, ok, floor, log=True):
    """Box plot per group with jittered points (green success, red failure)."""
    rng = np.random.default_rng(0)
    clipped = [np.maximum(d, floor) for d in data]
    ax.boxplot([d[np.isfinite(d)] for d in clipped], positions=range(len(groups)), widths=0.5, showfliers=False,
               medianprops={"color": "black"})
    for i, (d, s) in enumerate(zip(clipped, ok)):
        x = i + rng.uniform(-0.15, 0.15, len(d))
        ax.scatter(x[s], d[s], s=12, color=GREEN, alpha=0.7, zorder=3)
        ax.scatter(x[~s], d[~s], s=12, color=RED, marker="x", alpha=0.7, zorder=3)
    ax.set_yscale("log" if log else "linear")
    label_ticks(ax, groups)


def plot_rates(ctx):
    g, n = ctx["groups"], len(ctx["groups"])
    fig, ax = plt.subplots(figsize=(max(6, 1.3 * n + 2), 4.8))
    x = np.arange(n)
    for off, key, color, name in ((-0.2, "success", "tab:blue", "success (< 1 mm, 0.1 deg)"),
                                  (0.2, "precise", "tab:orange", "precise (< 0.1 mm, 0.01 deg)")):
        k = np.array([ctx["sel"][m][key].sum() for m in g])
        tot = np.array([len(ctx["sel"][m][key]) for m in g])
        ax.bar(x + off, k / tot, 0.38, color=color, label=name)
        for xi, ki, ti in zip(x + off, k, tot):
            ax.text(xi, ki / ti + 0.015, f"{int(ki)}/{ti}", ha="center", va="bottom", fontsize=8)
    ax.set(ylim=(0, 1.3), yticks=np.linspace(0, 1, 6), ylabel="rate", xlabel=ctx["group_by"])
    ax.legend(loc="upper center", ncol=2, fontsize=9, frameon=False)
    label_ticks(ax, g)
    ax.set_title(ctx["title"], fontsize=10)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "rates.png"))


def plot_final_errors(ctx):
    g, n = ctx["groups"], len(ctx["groups"])
    fig, axes = plt.subplots(1, 2, figsize=(max(9, 2.2 * n + 2), 5))
    ok = [ctx["sel"][m]["success"] > 0 for m in g]
    for ax, key, scale, floor, unit, thr in (
            (axes[0], "final_translation_m", 1e3, FLOOR_MM, "mm", (SUCCESS_MM, PRECISE_MM)),
            (axes[1], "final_rotation_deg", 1.0, FLOOR_DEG, "deg", (SUCCESS_DEG, PRECISE_DEG))):
        strip_box(ax, [ctx["sel"][m][key] * scale for m in g], g, ok, floor)
        ax.axhline(thr[0], color="gray", ls="--", lw=1)
        ax.axhline(thr[1], color="gray", ls=":", lw=1)
        ax.set_ylabel(f"final {key.split('_')[1]} error [{unit}]")
        ax.set_xlabel(ctx["group_by"])
        ax.grid(axis="y", which="major", alpha=0.3)
    fig.suptitle(ctx["title"], fontsize=10)
    fig.text(0.5, 0.01, f"Zeros clipped to {FLOOR_MM:g} mm / {FLOOR_DEG:g} deg. Dashed: success "
             f"threshold ({SUCCESS_MM:g} mm, {SUCCESS_DEG:g} deg); dotted: precise threshold "
             f"({PRECISE_MM:g} mm, {PRECISE_DEG:g} deg). Green: success, red: failure.",
             ha="center", va="bottom", fontsize=8)
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    save_atomic(fig, os.path.join(ctx["dir"], "final_errors.png"))


def plot_success_vs_offset(ctx):
    g, n = ctx["groups"], len(ctx["groups"])
    ncols, nrows = min(n, 3), math.ceil(n / min(n, 3))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.4 * ncols + 0.6, 3.0 * nrows + 0.8),
                             sharex=True, sharey=True, squeeze=False)
    xmax = 100 * max(ctx["max_t"], ctx["num"]["offset_translation_m"].max())
    ymax = max(ctx["max_r"], ctx["num"]["offset_rotation_deg"].max())
    for ax, m in zip(axes.flat, g):
        d = ctx["sel"][m]
        s = d["success"] > 0
        x, y = 100 * d["offset_translation_m"], d["offset_rotation_deg"]
        ax.scatter(x[~s], y[~s], s=20, color=RED, marker="x", label="failure")
        ax.scatter(x[s], y[s], s=16, color=GREEN, label="success", zorder=3)
        ax.set_title(f"{m}: {int(s.sum())}/{len(s)}", fontsize=9)
        ax.set(xlim=(0, 1.05 * xmax), ylim=(0, 1.05 * ymax))
        ax.grid(alpha=0.3)
    for i in range(nrows * ncols):  # x labels under the lowest visible panel of each column
        ax = axes.flat[i]
        if i >= n:
            ax.set_visible(False)
        elif i + ncols >= n:
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("initial translation offset [cm]")
    for ax in axes[:, 0]:
        ax.set_ylabel("initial rotation offset [deg]")
    axes.flat[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(ctx["title"], fontsize=10)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "success_vs_offset.png"))


def plot_iterations(ctx):
    g = [m for m in ctx["groups"] if ctx["sel"][m]["success"].any()]
    fig, ax = plt.subplots(figsize=(max(8, 1.6 * len(g) + 2), 4.5))
    data = [ctx["sel"][m]["iterations"][ctx["sel"][m]["success"] > 0] for m in g]
    if g:
        strip_box(ax, data, [f"{m} (n={len(d)})" for m, d in zip(g, data)],
                  [np.ones(len(d), bool) for d in data], 1.0, log=False)
        ax.set_xlabel(ctx["group_by"])
    else:
        ax.text(0.5, 0.5, "no successful runs", ha="center", va="center", transform=ax.transAxes)
        ax.set_xticks([])
    skipped = [m for m in ctx["groups"] if m not in g]
    ax.set_ylabel("iterations of successful runs")
    ax.set_title(ctx["title"] + (f"\nno successes: {', '.join(skipped)}" if skipped else ""),
                 fontsize=9)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "iterations.png"))


def plot_nonplanarity(ctx):
    """Success rate against non-planarity, one panel per scene family
    (the scene_kind column of histvs study depth), one line per group."""
    kinds = ctx["kinds"]
    families = list(dict.fromkeys(kinds)) if kinds is not None else [None]
    fig, axes = plt.subplots(1, len(families), figsize=(5.2 * len(families) + 2.5, 4.5), squeeze=False)
    styles = {"constant": ":", "exact": "-", "desired": "--"}
    markers = {"constant": "o", "exact": "s", "desired": "^"}
    for ax, family in zip(axes[0], families):
        for m in ctx["groups"]:
            keep = ctx["keys"] == m
            if family is not None:
                keep &= kinds == family
            if not keep.any():
                continue
            x, ok = ctx["num"]["nonplanarity"][keep], ctx["num"]["success"][keep]
            levels = np.unique(x)
            rate = [ok[x == v].mean() for v in levels]
            feature, _, mode = m.partition("/")
            # Lines that coincide stay visible: a small vertical shift per group.
            shift = 0.012 * (ctx["groups"].index(m) - (len(ctx["groups"]) - 1) / 2)
            ax.plot(levels, np.array(rate) + shift, marker=markers.get(mode, "o"), label=m,
                    linestyle=styles.get(mode, "-"), alpha=0.85,
                    color="tab:blue" if feature == "histogram" else "tab:orange" if mode else None)
        what = {"relief": "relief amplitude / mean depth", "object": "box height / mean depth"}
        ax.set(ylim=(-0.06, 1.06), xlabel=what.get(family, "nonplanarity"), ylabel="success rate",
               title=family or "")
        ax.grid(alpha=0.3)
    axes[0][-1].legend(title=ctx["group_by"], fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle(ctx["title"], fontsize=10)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "success_vs_nonplanarity.png"))


def plot_conditions(ctx, cols):
    """Success rate against the offset scale, one panel per condition, one
    line per group (histvs study compare --conditions ... --scales ...)."""
    conditions = np.array(cols["condition"])
    scales = np.array([float(v) for v in cols["scale"]])
    names = list(dict.fromkeys(cols["condition"]))
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names) + 2.5, 4.2), squeeze=False, sharey=True)
    for ax, name in zip(axes[0], names):
        for m in ctx["groups"]:
            keep = (ctx["keys"] == m) & (conditions == name)
            levels = np.unique(scales[keep])
            rate = [ctx["num"]["success"][keep & (scales == v)].mean() for v in levels]
            # Lines that coincide stay visible: a small vertical shift per group.
            shift = 0.012 * (ctx["groups"].index(m) - (len(ctx["groups"]) - 1) / 2)
            ax.plot(levels, np.array(rate) + shift, marker="o", label=m, alpha=0.85)
        ax.set(ylim=(-0.06, 1.06), title=name,
               xlabel=f"offset scale x ({100 * ctx['max_t']:g} cm, {ctx['max_r']:g} deg)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("success rate")
    axes[0][-1].legend(title=ctx["group_by"], fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle(ctx["title"], fontsize=10)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "success_vs_condition.png"))


def plot_success_vs_roll(ctx, cols):
    """Success rate by |roll| in 30 deg bins (look-at draws), one line per
    group, the number of draws per bin under the axis."""
    roll = np.abs(np.array([float(v) for v in cols["roll_deg"]]))
    top = max(30.0, 30 * math.ceil(roll.max() / 30))
    edges = np.arange(0, top + 1e-9, 30)
    bins = np.clip(np.digitize(roll, edges) - 1, 0, len(edges) - 2)
    centres = 0.5 * (edges[:-1] + edges[1:])
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for m in ctx["groups"]:
        keep = ctx["keys"] == m
        rate = [ctx["num"]["success"][keep & (bins == b)].mean() if (keep & (bins == b)).any() else np.nan
                for b in range(len(centres))]
        # Lines that coincide stay visible: a small vertical shift per group.
        shift = 0.012 * (ctx["groups"].index(m) - (len(ctx["groups"]) - 1) / 2)
        ax.plot(centres, np.array(rate) + shift, marker="o", label=m, alpha=0.85)
    first = ctx["keys"] == ctx["groups"][0]
    labels = [f"{edges[b]:.0f}-{edges[b + 1]:.0f}\n({(first & (bins == b)).sum()})" for b in range(len(centres))]
    ax.set_xticks(centres, labels, fontsize=8)
    ax.set(ylim=(-0.06, 1.06), xlabel="|roll| about the optical axis, deg (draws)", ylabel="success rate",
           title=ctx["title"])
    ax.title.set_fontsize(9)
    ax.grid(alpha=0.3)
    ax.legend(title=ctx["group_by"], fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "success_vs_roll.png"))


def plot_condition_matrix(ctx, cols):
    """Groups by conditions, the colour the success rate and the text
    success / precise in percent, at the smallest offset scale
    (histvs study compare --conditions pairs)."""
    conditions = np.array(cols["condition"])
    scales = np.array([float(v) for v in cols["scale"]])
    scale = scales.min()
    names = list(dict.fromkeys(cols["condition"]))
    success = np.full((len(ctx["groups"]), len(names)), np.nan)
    precise = np.full_like(success, np.nan)
    for i, m in enumerate(ctx["groups"]):
        for j, name in enumerate(names):
            keep = (ctx["keys"] == m) & (conditions == name) & (scales == scale)
            if keep.any():
                success[i, j] = ctx["num"]["success"][keep].mean()
                precise[i, j] = ctx["num"]["precise"][keep].mean()
    fig, ax = plt.subplots(figsize=(0.62 * len(names) + 3.5, 0.5 * len(ctx["groups"]) + 2.6))
    ax.imshow(success, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    for i in range(success.shape[0]):
        for j in range(success.shape[1]):
            if not np.isnan(success[i, j]):
                ax.text(j, i, f"{100 * success[i, j]:.0f}\n{100 * precise[i, j]:.0f}", ha="center", va="center",
                        fontsize=6)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(ctx["groups"])), ctx["groups"], fontsize=8)
    ax.set_title(f"{ctx['title']}\nscale {scale:g}: success % (colour, upper) and precise % (lower)", fontsize=9)
    fig.tight_layout()
    save_atomic(fig, os.path.join(ctx["dir"], "condition_matrix.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="directory written by `histvs study compare` or `histvs study depth`")
    parser.add_argument("--group-by", default="method", help="results.csv column to group by")
    args = parser.parse_args()
    if not os.path.isdir(args.dir):
        fail(f"{args.dir} is not a directory")
    cols, num = read_results(os.path.join(args.dir, "results.csv"), args.group_by)
    summary = read_summary(os.path.join(args.dir, "summary.json"))

    keys = np.array(cols[args.group_by])
    groups = group_order(cols[args.group_by])
    max_t, max_r = float(summary["max_translation_m"]), float(summary["max_rotation_deg"])
    ctx = {"dir": args.dir, "group_by": args.group_by, "groups": groups, "num": num,
           "max_t": max_t, "max_r": max_r,
           "sel": {m: {k: v[keys == m] for k, v in num.items()} for m in groups},
           "keys": keys, "kinds": np.array(cols["scene_kind"]) if "scene_kind" in cols else None,
           "title": f"{summary['scenario']}: {summary['draws']} draws, offset translation in a "
                    f"ball of radius {100 * max_t:g} cm, rotation <= {max_r:g} deg"}
    if summary.get("draws_kind") == "look-at":
        ctx["title"] = (f"{summary['scenario']}: {summary['draws']} look-at draws, "
                        f"roll <= {float(summary['max_roll_deg']):g} deg")
    plot_rates(ctx)
    plot_final_errors(ctx)
    plot_success_vs_offset(ctx)
    plot_iterations(ctx)
    if "nonplanarity" in num:
        plot_nonplanarity(ctx)
    if "roll_deg" in cols:
        plot_success_vs_roll(ctx, cols)
    if "condition" in cols and "scale" in cols:
        plot_condition_matrix(ctx, cols)
        if len(set(cols["scale"])) > 1:
            plot_conditions(ctx, cols)


if __name__ == "__main__":
    main()

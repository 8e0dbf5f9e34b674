#!/usr/bin/env python3
"""The table and figure of the studies scripts/study-workspace writes.

Reads OUT/<scene>-R<radius>/results.csv; writes OUT/workspace.md (per
study: success, precise, the failed runs' status, reach and path) and
OUT/real-robot-workspace.png (success against the workspace radius; 0:
none). With --before DIR, the same studies run by another histvs (an
earlier build) are drawn beside them, labelled LABEL.

Usage: /usr/bin/python3 scripts/workspace_report.py OUT [--before DIR LABEL]
"""
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_run import save_atomic  # noqa: E402

SCENES = [("visp5", "ViSP scene, 5 cm / 5 deg"), ("paper10", "paper-6dof, 10 cm / 10 deg")]


def studies(out, scene):
    """(radius, rows) of the scene's studies, by radius."""
    found = []
    for name in os.listdir(out):
        m = re.fullmatch(scene + r"-R([0-9.]+)", name)
        path = os.path.join(out, name, "results.csv")
        if m and os.path.exists(path):
            with open(path) as f:
                found.append((float(m.group(1)), list(csv.DictReader(f))))
    return sorted(found, key=lambda x: x[0])


def success(rows):
    return 100.0 * sum(r["success"] == "1" for r in rows) / len(rows)


def main():
    args = sys.argv[1:]
    before = None
    if len(args) == 4 and args[1] == "--before":
        before = (args[2], args[3])
        args = args[:1]
    if len(args) != 1 or not os.path.isdir(args[0]) or (before and not os.path.isdir(before[0])):
        sys.exit("usage: workspace_report.py OUT [--before DIR LABEL] (folders scripts/study-workspace wrote)")
    out = args[0]
    lines = ["| scene | R (m) | runs | success | precise | failed: status, reach (m) / path (m) |",
             "| --- | --- | --- | --- | --- | --- |"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for (scene, title), ax in zip(SCENES, axes):
        found = studies(out, scene)
        for radius, rows in found:
            precise = sum(r["precise"] == "1" for r in rows)
            what = ", ".join(f"{r['stop_reason']} {float(r['reach_m']):.3f} / {float(r['travel_m']):.2f}"
                             for r in rows if r["success"] != "1" and r.get("reach_m")) or "-"
            lines.append(f"| {scene} | {radius:g} | {len(rows)} | {success(rows):.0f} | {precise} | {what} |")
        ax.plot([r for r, _ in found], [success(rows) for _, rows in found], "o-", label="the camera held")
        if before:
            earlier = studies(before[0], scene)
            ax.plot([r for r, _ in earlier], [success(rows) for _, rows in earlier], "s--", label=before[1])
        ax.set_ylim(min(60, ax.get_ylim()[0]), 102)
        ax.set_xlabel("workspace radius R (m; 0: none)")
        ax.set_ylabel("success (%)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    fig.suptitle("The default method a frame late within vpRobot's limits, in a ball of radius R about its start")
    fig.tight_layout()
    save_atomic(fig, os.path.join(out, "real-robot-workspace.png"), dpi=100)
    tmp = os.path.join(out, "workspace.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(out, "workspace.md"))
    print(f"table: {os.path.join(out, 'workspace.md')}; figure: {os.path.join(out, 'real-robot-workspace.png')}")


if __name__ == "__main__":
    main()

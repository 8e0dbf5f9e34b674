#!/usr/bin/env python3
"""Write the histvs(1) man page from the program's own help.

Runs `PROGRAM --help`, then `PROGRAM COMMAND --help` for every subcommand
the help lists (and their subcommands, `study compare` ...), and writes a
roff page with a section per command holding its help as printed, so that
the page says what the program says and cannot drift from it. The page is
gzipped (with no time stamp, so that builds are reproducible) when OUT ends
in .gz. The build runs it (sim/CMakeLists.txt); the Debian package installs
the result as /usr/share/man/man1/histvs.1.gz.

Usage: /usr/bin/python3 scripts/make_man_page.py PROGRAM VERSION OUT
"""
import gzip
import os
import re
import subprocess
import sys
import tempfile


def fail(msg):
    print(f"make_man_page.py: {msg}", file=sys.stderr)
    sys.exit(2)


def help_text(program, words):
    # argv[0] is "histvs", so that the usage lines name the command and not
    # the build folder it was run from.
    run = subprocess.run(["histvs", *words, "--help"], executable=program, capture_output=True, text=True,
                         timeout=60)
    if run.returncode != 0 or not run.stdout.strip():
        fail(f"'{' '.join([program, *words, '--help'])}' exited with {run.returncode}: {run.stderr.strip()}")
    return run.stdout


def subcommands(text):
    """The names CLI11 lists under Subcommands:, in order."""
    names, inside = [], False
    for line in text.splitlines():
        if re.match(r"^(Subcommands|SUBCOMMANDS):\s*$", line):
            inside = True
            continue
        if inside:
            m = re.match(r"^  (\S+)", line)
            if m:
                names.append(m.group(1))
            elif line.strip() and not line.startswith(" "):
                inside = False
    return names


def roff(text):
    """Help text as literal lines: backslashes, leading dots and quotes, and minus signs escaped."""
    out = []
    for line in text.rstrip("\n").splitlines():
        line = line.replace("\\", "\\e").replace("-", "\\-")
        if line.startswith((".", "'")):
            line = "\\&" + line
        out.append(line)
    return "\n".join(out)


def commands(program, words=()):
    """[(words, help)] for the command and, depth first, its subcommands."""
    text = help_text(program, list(words))
    found = [(tuple(words), text)]
    for name in subcommands(text):
        found += commands(program, (*words, name))
    return found


def page(program, version):
    found = commands(program)
    root = found[0][1]
    summary = root.strip().splitlines()[0]
    summary = summary.split(":", 1)[1].strip() if ":" in summary else summary
    lines = [
        f'.TH HISTVS 1 "" "histvs {version}" "User Commands"',
        ".SH NAME",
        f"histvs \\- {summary}",
        ".SH SYNOPSIS",
        ".B histvs",
        ".I COMMAND",
        "[\\fIOPTIONS\\fR]",
        ".SH DESCRIPTION",
        "One closed\\-loop servo run in the simulator (\\fBservo\\fR), a ray\\-cast view (\\fBrender\\fR), "
        "Monte\\-Carlo studies (\\fBstudy\\fR, on one machine or a Slurm cluster), Jacobian fidelity sweeps "
        "(\\fBfidelity\\fR, \\fBfidelity\\-depth\\fR) and the replay of a recorded sequence through the servo "
        "(\\fBreplay\\fR). Each command's options are below, as \\fBhistvs\\fR \\fICOMMAND\\fR "
        "\\fB\\-\\-help\\fR prints them.",
        ".SH COMMANDS",
    ]
    for words, text in found:
        name = " ".join(("histvs", *words))
        lines += [f'.SS "{name}"', ".nf", roff(text), ".fi"]
    lines += [
        ".SH EXIT STATUS",
        "0 success (a servo run converged), 1 a run that did not converge or an incomplete merge, "
        "2 bad input (with a sentence naming the bad value), 130 a study interrupted by SIGINT or SIGTERM "
        "(rerun the same command to resume).",
        ".SH FILES",
        ".TP",
        ".I /usr/share/histvs/scripts",
        "The plotting scripts (matplotlib) the study and replay commands draw their figures with, and "
        "plot_run.py for a servo run: \\fB/usr/bin/python3 /usr/share/histvs/scripts/plot_run.py\\fR \\fIDIR\\fR.",
        ".SH ENVIRONMENT",
        ".TP",
        ".B HISTVS_SCRIPTS",
        "A folder of plotting scripts to use in place of the installed ones.",
        ".SH SEE ALSO",
        "The histvs Python package (\\fBpython3 \\-c 'import histvs; help(histvs)'\\fR), and the documentation "
        "of the source tree: docs/usage.md, docs/replay.md, docs/python.md.",
    ]
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 4:
        fail("usage: make_man_page.py PROGRAM VERSION OUT")
    program, version, out = sys.argv[1:]
    data = page(os.path.abspath(program), version).encode()
    if out.endswith(".gz"):
        data = gzip.compress(data, compresslevel=9, mtime=0)
    directory = os.path.dirname(os.path.abspath(out))
    fd, tmp = tempfile.mkstemp(prefix=".man-", dir=directory)
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()

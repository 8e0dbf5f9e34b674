"""Every option of every named method is reachable by its place in the
method's JSON: Method.with_option (what the CLI's --set calls) sets it and
nothing else, the JSON reads back into a Python Method that writes the same
JSON, and the CLI's --set gives the same method as Python's."""

import json
import subprocess

import pytest

import histvs

SPELLINGS = list(histvs.spellings().values())
# Places the JSON writes from other options: a stage's name, its kind, the
# switch rule's sentence, and what a combined stage's features repeat of it.
WRITTEN = {"name", "kind", "or", "planes"}
SHARED = {"blur_sigma_px", "normalize", "track_light", "control"}
# Options that take another first: light tracking needs the normalisation;
# the rho law has neither robust weights nor an interaction at the desired
# image, so leaving the bins law needs robust off and they need the bins law.
# Switching the normalisation off needs light tracking off; the orientation
# histograms' kernel form needs cos2 windows, so other windows need the
# spline form.
PREREQUISITES = {"track_light": {"normalize": True}, "normalize": {"track_light": False},
                 "law": {"robust": False, "interaction": "current"}, "robust": {"law": "bins"},
                 "interaction": {"law": "bins"}, "window": {"jacobian": "spline"}}
# Options with one accepted value where they stand: the intensity
# histograms' B-spline order (3 and 4 are reserved), and preprocessing on a
# colour stage, or a combined stage that stacks one (it reads the colour
# planes, not the grey image).
FIXED = {("histogram", "spline_order"), ("colour", "spline_order"), ("colour", "normalize"),
         ("colour", "track_light"), ("colour", "blur_sigma_px")}
# Options the JSON writes as they take effect: the border raised to the
# gradient filter's reach.
DERIVED = {"gradient": {"border"}}


def places(node, path=()):
    """(place, value) of every leaf of a method's JSON, arrays counted from 1."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k in WRITTEN or (len(path) >= 3 and path[-2] == "features" and k in SHARED):
                continue
            if isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v):
                yield path + (k,), v
            else:
                yield from places(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from places(v, path + (str(i + 1),))
    elif node is not None:
        yield path, node


def changes(value):
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, int):
        return [value + 1, value - 1, value * 2]
    if isinstance(value, float):
        return [value * 1.5 + 0.125, value * 0.5, value + 1]
    if isinstance(value, str):
        return [w[(w.index(value) + k) % len(w)] for w in SPELLINGS if value in w for k in range(1, len(w))]
    if isinstance(value, list):
        return [[x + 1 for x in value], [max(1, x - 1) for x in value]]
    return []


def get(j, path):
    for p in path:
        if isinstance(j, list):
            j = j[int(p) - 1]
        elif p in j:
            j = j[p]
        else:
            return None  # left out of the JSON (the adaptive damping's bounds when it is off)
    return j


def set_somehow(m, path, value):
    """The method with the leaf changed to the first candidate it accepts
    (after the option's prerequisites), the value, and the places set first."""
    place = ".".join(path)
    for first in [{}, PREREQUISITES.get(path[-1], {})]:
        for v in changes(value):
            try:
                e = m
                for k, w in first.items():
                    e = e.with_option(".".join(path[:-1] + (k,)), w)
                return e.with_option(place, v), v, {path[:-1] + (k,) for k in first}
            except ValueError:
                continue
    return None, None, set()


def kind_at(j, path):
    """The kind of the stage (or combined stage's feature) that holds a leaf;
    colour for a combined stage that stacks a colour feature."""
    kind = None
    for i in range(len(path)):
        node = get(j, path[:i])
        if isinstance(node, dict) and "kind" in node:
            kind = node["kind"]
            if any(f.get("kind") == "colour" for f in node.get("features", [])):
                kind = "colour"
    return kind


@pytest.mark.parametrize("name", histvs.method_names())
def test_every_option_of_a_named_method_is_set_by_its_place_and_nothing_else(name):
    m = histvs.method(name)
    base = m.to_json()
    unreachable = []
    for path, value in places(base):
        place = ".".join(path)
        edited, v, first = set_somehow(m, path, value)
        if edited is None:
            if (kind_at(base, path), path[-1]) not in FIXED:
                unreachable.append(place)
            continue
        j = edited.to_json()
        assert get(j, path) == v, place
        # Nothing else moved but what was set first and what the JSON derives.
        free = first | {path[:-1] + (k,) for k in DERIVED.get(path[-1], ())}
        moved = [".".join(q) for q, w in places(base)
                 if q != path and q not in free and get(j, q) is not None and get(j, q) != w]
        assert not moved, f"{place} moved {moved}"
        # Python reads the JSON back into the same method.
        assert histvs.Method.from_json(j).to_json() == j, place
    assert not unreachable, f"{name}: no value of {unreachable} is accepted"
    assert len(list(places(base))) >= 10


def test_every_stage_and_the_law_through_the_cli(cli):
    """The CLI's --set is with_option: one place per stage kind and the law."""
    cases = [("robust-histogram-orientation-zncc", ["stages.1.features.1.bins=10", "stages.1.features.2.bins=8",
                                                    "stages.2.tiles=[6,4]", "stages.*.robust=false",
                                                    "control.lambda=9", "switch.patience=7"]),
             ("mi-coarse-to-fine", ["stages.1.bins=6", "stages.2.hessian=current"]),
             ("chromaticity-photometric", ["stages.1.space=hue-saturation", "stages.2.border=12",
                                           "stages.2.depth_edges.hole_radius=4"])]
    for name, sets in cases:
        args = [cli, "servo", "--dry-run", "--method", name] + (["--colour"] if "chromaticity" in name else [])
        for s in sets:
            args += ["--set", s]
        printed = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)["method"]
        m = histvs.method(name)
        for s in sets:
            place, value = s.split("=", 1)
            m = m.with_option(place, json.loads(value) if value[0] in "[0123456789-tf" else value)
        assert printed == m.to_json(), name
        assert histvs.Method.from_json(printed).to_json() == printed


def has_colour(m):
    return any("colour" in st.feature_kinds() for st in m.stages)


def test_the_options_list_names_every_place_and_the_cli_prints_it(cli):
    """describe_options (histvs servo --list-options) gives every place
    with_option sets, its value and its help; the CLI's --set takes every
    one of them and prints the method Python holds, and --list-options lists
    the same places for the same edits."""
    for name in histvs.method_names():
        m = histvs.method(name)
        j = m.to_json()
        described = m.describe_options()
        settable = {".".join(p) for p, _ in places(j)}
        assert {d["place"] for d in described} == settable, name
        for d in described:
            assert get(j, tuple(d["place"].split("."))) == d["value"], (name, d["place"])
            assert len(d["help"]) > 10, (name, d["place"])
        # Every place through the CLI's --set, each to the value it has: the
        # CLI reaches all of them and prints the method Python holds.
        args = [cli, "servo", "--dry-run", "--method", name] + (["--colour"] if has_colour(m) else [])
        for d in described:
            args += ["--set", d["place"] + "=" + json.dumps(d["value"])]
        out = subprocess.run(args, capture_output=True, text=True)
        assert out.returncode == 0, (name, out.stderr)
        assert json.loads(out.stdout)["method"] == j, name
    printed = subprocess.run([cli, "servo", "--method", "mi-coarse-to-fine", "--set", "stages.2.bins=6",
                              "--list-options"], check=True, capture_output=True, text=True).stdout.splitlines()
    m = histvs.method("mi-coarse-to-fine").with_option("stages.2.bins", 6)
    rows = [line.split(None, 2) for line in printed]
    assert [r[0] for r in rows] == [d["place"] for d in m.describe_options()]
    assert ["stages.2.bins", "6", "Bins over the grey levels. It must be in 2..64."] in rows


def test_bad_places_and_values_are_sentences(cli):
    m = histvs.method("robust")
    for place, value, said in [("stages.3.bins", 4, "stages has 2 entries"), ("stages.1.binz", 4, "the options there"),
                               ("stages.1.name", "x", "written from the method's other options"),
                               ("stages.*.frobnicate", 1, "No stage of the method has the option 'frobnicate'"),
                               ("stages.1.bins", 1, "bins")]:
        with pytest.raises(ValueError, match=said):
            m.with_option(place, value)
    r = subprocess.run([cli, "servo", "--dry-run", "--set", "control.lambda"], capture_output=True, text=True)
    assert r.returncode == 2 and "PLACE=VALUE" in r.stderr


def test_a_method_saved_as_yaml_or_json_loads_back(tmp_path):
    m = histvs.method("robust-histogram-orientation-zncc").with_option("stages.2.tiles", [6, 4])
    for name in ["tuned.yaml", "tuned.json"]:
        histvs.save_method_file(m, str(tmp_path / name))
        assert histvs.load_method_file(str(tmp_path / name)).to_json() == m.to_json()
    assert (tmp_path / "tuned.yaml").read_text().startswith("control:")

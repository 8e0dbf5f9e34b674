"""A stage holds its own kind's options (histvs.Stage), a combined stage's
parts edit in place, and the method edits of the library (set_gradient,
keep_only, set_finish, ...) are Python's too, with the CLI's results."""

import json
import os
import subprocess

import pytest

import histvs


def test_a_stage_is_the_options_of_its_kind():
    z = histvs.Stage("zncc")
    assert z.kind == "zncc" and isinstance(z.options, histvs.ZnccServoOptions)
    z.options.tiles_x = 4  # the options are the stage's, not a copy
    assert z.zncc.tiles_x == 4 and z.to_json()["tiles"][0] == 4
    with pytest.raises(ValueError, match="The zncc stage runs no histogram feature"):
        z.histogram
    with pytest.raises(AttributeError):
        z.kind = "histogram"  # the kind is the options': set them instead
    o = histvs.OrientationServoOptions()
    o.bins = 20
    z.options = o
    assert z.kind == "orientation" and z.orientation.bins == 20
    assert histvs.Stage(o).to_json() == z.to_json()
    with pytest.raises(TypeError, match="A stage's options are one kind's options.*got 5"):
        z.options = 5


def test_a_combined_stages_parts_are_its_own():
    m = histvs.Method()
    first = m.stages[0]
    assert first.kind == "combined" and first.feature_kinds() == ["histogram", "orientation"]
    parts = first.combined.features
    assert isinstance(parts[0], histvs.HistogramServoOptions) and isinstance(parts[1], histvs.OrientationServoOptions)
    parts[1].bins = 20
    first.histogram.bins = 8
    features = m.to_json()["stages"][0]["features"]
    assert features[0]["bins"] == 8 and features[1]["bins"] == 20
    c = histvs.CombinedServoOptions()
    c.features = ["zncc", histvs.PhotometricServoOptions()]
    assert c.kinds() == ["zncc", "photometric"]
    with pytest.raises(TypeError, match="kind's name or its options"):
        c.features = [3]
    with pytest.raises(ValueError):
        c.features = ["combined"]


def test_the_method_edits_are_the_libraries():
    m = histvs.method("robust-histogram-orientation-zncc")
    histvs.set_gradient(m, "sobel")
    histvs.set_border(m, 12)
    histvs.set_robust(m, False)
    for f in m.to_json()["stages"][0]["features"] + m.to_json()["stages"][1:]:
        assert f["gradient"] == "sobel" and f["border"] == 12 and f["robust"] is False
    histvs.set_finish(m, "photometric")
    assert m.stage_names() == "light-tracked normalised combined histogram&orientation+blurred zncc+photometric"
    histvs.set_finish(m, None)
    assert len(m.stages) == 1 and m.name == "custom"
    k = histvs.method("kernel-photometric")
    histvs.set_coarse(k, 2.0)
    assert k.stage_names() == "blurred histogram+histogram+photometric"
    histvs.combine_first(k, ["histogram", "zncc"])
    assert k.stages[0].feature_kinds() == ["histogram", "zncc"]
    histvs.keep_only(k, "photometric")
    assert k.stage_names() == "photometric"
    with pytest.raises(ValueError, match="photometric or zncc"):
        histvs.set_finish(k, "orientation")


CLI = os.environ.get("HISTVS_CLI")


@pytest.mark.skipif(not CLI or not histvs.has_simulator, reason="needs the CLI (HISTVS_CLI)")
def test_the_cli_and_python_edit_a_method_alike():
    """histvs servo's options and the library's edits give the same method."""
    out = subprocess.run([CLI, "servo", "--method", "kernel-photometric", "--coarse-sigma", "2", "--finish", "zncc",
                          "--gradient", "sobel", "--robust", "--threads", "2", "--dry-run"],
                         capture_output=True, text=True, check=True).stdout
    m = histvs.method("kernel-photometric")
    histvs.set_finish(m, "zncc")
    histvs.set_coarse(m, 2.0)
    histvs.set_gradient(m, "sobel")
    histvs.set_threads(m, 2)
    histvs.set_robust(m, True)
    assert json.loads(out)["method"] == m.to_json()

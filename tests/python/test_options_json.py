"""Every option of every feature kind, of the law and of the switch rule
reaches the JSON that reports and studies record: changing any one of them
changes the JSON (a field left out of toJson would not)."""

import copy

import pytest

import histvs

SPELLINGS = [v for v in histvs.spellings().values()]
# Read-only views and lists the JSON spells otherwise (a combined stage's features).
SKIPPED = {"features"}


def properties(obj):
    return [n for n, a in vars(type(obj)).items() if isinstance(a, property) and a.fset is not None and n not in SKIPPED]


def changes(value):
    """The other values to try for a leaf (a word may belong to several enums:
    'desired' is a depth mode and an MI Hessian), or None for a struct."""
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, int):
        return [value + 5]
    if isinstance(value, float):
        return [value * 1.5 + 0.125]
    if isinstance(value, str):
        out = [w[(w.index(value) + 1) % len(w)] for w in SPELLINGS if value in w and len(w) > 1]
        assert out, f"no spelling list holds {value!r}"
        return out
    return None


def leaves(root, path=()):
    """(path, setter) for every settable leaf under root, options structs nested."""
    obj = root
    for p in path:
        obj = getattr(obj, p)
    for name in properties(obj):
        value = getattr(obj, name)
        if value is None:
            continue
        if changes(value) is None:
            yield from leaves(root, path + (name,))
        else:
            yield path + (name,)


def set_leaf(root, path, value):
    objs = [root]
    for p in path[:-1]:
        objs.append(getattr(objs[-1], p))
    setattr(objs[-1], path[-1], value)
    # Nested structs come back by value: write each one back up the chain.
    for i in range(len(path) - 2, -1, -1):
        setattr(objs[i], path[i], objs[i + 1])


def get_leaf(root, path):
    obj = root
    for p in path:
        obj = getattr(obj, p)
    return obj


def adaptive_control():
    # The adaptive damping's bounds and factors are reported when it is on.
    c = histvs.ControlOptions()
    c.adaptive_mu = True
    return c


OPTIONS = [histvs.HistogramServoOptions, histvs.PhotometricServoOptions, histvs.ZnccServoOptions,
           histvs.OrientationServoOptions, histvs.MutualInformationServoOptions, histvs.ColourServoOptions,
           adaptive_control, histvs.SwitchRule, histvs.DepthEdgeOptions]


@pytest.mark.parametrize("cls", OPTIONS, ids=lambda c: c.__name__)
def test_every_option_reaches_the_json(cls):
    base = cls()
    before = base.to_json()
    paths = list(leaves(base))
    assert len(paths) >= 2
    missing = []
    for path in paths:
        o = copy.deepcopy(base)
        for value in changes(get_leaf(o, path)):
            try:
                set_leaf(o, path, value)
                break
            except ValueError:
                continue
        assert get_leaf(o, path) == value, f"{'.'.join(path)} did not take {value!r}"
        if o.to_json() == before:
            missing.append(".".join(path))
    assert not missing, f"{cls.__name__}: changing {missing} leaves to_json() as it was"


def test_a_stage_reports_its_preprocessing_and_its_own_law():
    s = histvs.Stage("photometric")
    before = s.to_json()
    s.preprocessing.blur_sigma = 1.5
    assert s.to_json() != before
    s = histvs.finishing_stage("photometric")
    assert s.control is not None and s.control.mu == pytest.approx(1e-4)
    before = histvs.Stage("photometric").to_json()
    assert s.to_json() != before


KINDS = {"histogram": "histogram", "photometric": "photometric", "zncc": "zncc", "orientation": "orientation",
         "mutual-information": "mutual_information", "colour": "colour"}


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_option_of_a_stage_comes_back_from_the_json(kind):
    """A stage's every leaf option, changed one at a time, survives
    Method.to_json() -> Method.from_json() (what a method file holds)."""
    attribute = KINDS[kind]
    paths = list(leaves(getattr(histvs.Stage(kind), attribute)))
    assert len(paths) >= 5
    unchangeable = []
    for path in paths:
        stage = histvs.Stage(kind)
        # The first change of the leaf the stage accepts (validate()).
        for value in valid_changes(get_leaf(getattr(stage, attribute), path)):
            options = getattr(histvs.Stage(kind), attribute)
            try:
                set_leaf(options, path, value)
                setattr(stage, attribute, options)
                stage.validate()
                break
            except ValueError:
                continue
        else:
            unchangeable.append(".".join(path))
            continue
        m = histvs.Method()
        m.stages = histvs.StageList([stage])
        j = m.to_json()
        back = histvs.Method.from_json(j)
        assert back.to_json() == j, ".".join(path)
        assert get_leaf(getattr(back.stages[0], attribute), path) == get_leaf(options, path) or path[-1] == "border", \
            ".".join(path)
    # The histogram grid's B-spline order has one value implemented (2); the
    # orientation stage's kernel-form Jacobian needs its cos2 windows.
    assert set(unchangeable) <= {"spline_order", "window"}, f"no valid change found for {unchangeable}"


def valid_changes(value):
    """Changes to try until the stage accepts one (ranges differ per option)."""
    if isinstance(value, bool):
        return changes(value)
    if isinstance(value, str):
        return [w for words in SPELLINGS if value in words for w in words if w != value]
    if isinstance(value, int):
        return [value + 1, value - 1, value + 5, value * 2, value + 100]
    return [value * 1.5, value * 0.5, value + 0.125, value * 1.05, 1.0]


def test_every_named_method_comes_back_from_its_file(tmp_path):
    import json

    for name in histvs.method_names():
        m = histvs.method(name)
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(m.to_json(), indent=2))
        assert histvs.load_method_file(str(path)).to_json() == m.to_json(), name
    path = tmp_path / "bad.json"
    path.write_text('{"stages": [{"kind": "histogram", "binz": 8}]}')
    with pytest.raises(ValueError, match=r"bad\.json.*no option is called 'binz'"):
        histvs.load_method_file(str(path))


def test_the_robust_methods_weigh_every_stage_and_say_so():
    m = histvs.method("robust-histogram-orientation-zncc")
    first, finish = m.stages[0], m.stages[1]
    assert first.histogram.robust and first.orientation.robust and first.preprocessing.normalize
    assert first.preprocessing.track_light and m.to_json()["stages"][0]["track_light"] is True
    untracked = histvs.Method.from_json(m.to_json())
    untracked.stages[0].preprocessing.normalize = False
    with pytest.raises(ValueError, match="track_light true, normalize false"):
        untracked.validate()
    assert finish.zncc.robust and not histvs.method("orientation-zncc").stages[1].zncc.robust
    assert m.to_json()["stages"][1]["robust"] is True
    assert histvs.Method.from_json(m.to_json()).stages[1].zncc.robust
    z = histvs.ZnccServoOptions()
    z.robust = True
    z.valid_low = 0
    with pytest.raises(ValueError, match="valid_low >= 1; got 0"):
        z.validate()

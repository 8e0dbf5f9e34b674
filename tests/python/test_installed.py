"""The package as `cmake --install` lays it out: run with HISTVS_INSTALLED
set to the prefix (scripts/test does), histvs must come from
<prefix>/lib/python3/dist-packages/histvs, with its module and stub."""

import os
import pathlib

import pytest

import histvs


def test_the_package_comes_from_the_install_prefix():
    prefix = os.environ.get("HISTVS_INSTALLED")
    if not prefix:
        pytest.skip("HISTVS_INSTALLED is not set: the package under test is the build tree's")
    package = pathlib.Path(histvs.__file__).resolve().parent
    assert package == (pathlib.Path(prefix) / "lib" / "python3" / "dist-packages" / "histvs").resolve()
    assert list(package.glob("_histvs*.so")) and (package / "__init__.pyi").exists() and (package / "py.typed").exists()


def test_the_installed_module_servos():
    s = histvs.scenario("paper-4dof")
    s.stop.max_iterations = 3
    run = histvs.run_scenario(s)
    assert run.summary.iterations == 3 and run.summary.termination == "iteration-limit"

"""The package as installed: every package and data file is in the wheel's configuration,
data files resolve through ``slung_env.resources`` in a checkout and in an installed layout,
and the console scripts point at real functions. (.ci/run installs the built wheel and runs
.ci/smoke_installed.py from outside the repository.)"""

import ast
import importlib
import tomllib
from pathlib import Path, PurePosixPath

import pytest

from slung_env import resources

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
SETUPTOOLS = PYPROJECT["tool"]["setuptools"]


def _package_source(name):
    """The source directory setuptools builds package ``name`` from (package-dir aware)."""
    mapping = SETUPTOOLS.get("package-dir", {})
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        head = ".".join(parts[:i])
        if head in mapping:
            return ROOT / mapping[head] / Path(*parts[i:])
    return ROOT / Path(*parts)


def _matches(relative, patterns):
    p = PurePosixPath(relative)
    return any(p.match(pat) or (pat.startswith("**/") and p.match(pat[3:])) for pat in patterns)


def test_every_package_directory_is_listed():
    on_disk = {".".join(p.parent.relative_to(ROOT).parts)
               for top in ("slung_env", "agents") for p in (ROOT / top).rglob("__init__.py")
               if "__pycache__" not in p.parts}
    listed = set(SETUPTOOLS["packages"])
    assert on_disk - listed == set(), "packages missing from pyproject [tool.setuptools]"
    for name in listed:
        assert _package_source(name).is_dir(), f"listed package {name} has no directory"


@pytest.mark.parametrize("package, directory", [("slung_env._configs", "configs"),
                                                ("agents", "agents/pretrained")])
def test_every_data_file_is_package_data(package, directory):
    patterns = SETUPTOOLS["package-data"][package]
    src = _package_source(package)
    files = [p for p in (ROOT / directory).rglob("*") if p.is_file()
             and "__pycache__" not in p.parts]
    assert files
    missed = [str(p.relative_to(ROOT)) for p in files
              if not _matches(p.relative_to(src).as_posix(), patterns)]
    assert missed == [], f"not shipped in the wheel (pyproject package-data {package})"


def test_console_scripts_resolve():
    scripts = PYPROJECT["project"]["scripts"]
    assert {"slung-evaluate", "slung-reproduce", "slung-train-ppo", "slung-train-marl",
            "slung-train-rllib", "slung-robustness"} <= set(scripts)
    for name, target in scripts.items():
        module, func = target.split(":")
        assert callable(getattr(importlib.import_module(module), func)), name


#: scripts/*.py that are the product's command lines, each a wrapper over a console script
CLI_SCRIPTS = ("evaluate", "reproduce_paper", "train_ppo", "train_marl", "train_rllib",
               "robustness")


@pytest.mark.parametrize("name", CLI_SCRIPTS)
def test_cli_scripts_wrap_a_console_script(name):
    # The whole script: a docstring, one import of a console script's function, and the
    # __main__ guard calling it, so the script and the installed command cannot drift.
    tree = ast.parse((ROOT / "scripts" / f"{name}.py").read_text())
    doc, imp, guard = tree.body
    assert isinstance(doc, ast.Expr) and isinstance(doc.value, ast.Constant)
    assert isinstance(imp, ast.ImportFrom) and len(imp.names) == 1
    target = f"{imp.module}:{imp.names[0].name}"
    assert target in PYPROJECT["project"]["scripts"].values(), target
    assert isinstance(guard, ast.If) and len(guard.body) == 1
    call = guard.body[0].value
    assert isinstance(call, ast.Call) and call.func.id == imp.names[0].name


def test_sympy_and_test_tools_are_in_the_dev_extra():
    dev = " ".join(PYPROJECT["project"]["optional-dependencies"]["dev"])
    for pkg in ("pytest", "hypothesis", "sympy", "ruff", "imageio"):
        assert pkg in dev, pkg


def test_checkout_reads_the_top_level_configs():
    assert resources.config_root() == ROOT / "configs"
    assert resources.config_dir("scenarios") == ROOT / "configs" / "scenarios"
    assert resources.read_config("scenarios/hover.yaml")["reference"] == {"name": "hover"}
    assert resources.pretrained_dir() == ROOT / "agents" / "pretrained"


def test_installed_layout_reads_package_data(tmp_path, monkeypatch):
    # site-packages/slung_env/_configs: no pyproject.toml beside the package
    site = tmp_path / "site-packages"
    (site / "slung_env" / "_configs" / "scenarios").mkdir(parents=True)
    (site / "slung_env" / "_configs" / "scenarios" / "x.yaml").write_text("a: 1\n")
    (site / "configs").mkdir()  # a stray top-level configs/ of another distribution
    monkeypatch.setattr(resources, "_package_dir", lambda package: site / package)
    assert resources.config_root() == site / "slung_env" / "_configs"
    assert resources.read_config("scenarios/x.yaml") == {"a": 1}
    with pytest.raises(FileNotFoundError, match="y.yaml"):
        resources.config_file("scenarios/y.yaml")
    with pytest.raises(FileNotFoundError, match="shipped policies are missing"):
        resources.pretrained_dir()


def test_missing_files_are_named():
    with pytest.raises(FileNotFoundError, match="nope.yaml"):
        resources.config_file("scenarios/nope.yaml")
    with pytest.raises(FileNotFoundError, match="nowhere"):
        resources.config_dir("nowhere")
    with pytest.raises(FileNotFoundError, match="ppo_shielded_hover.zip"):
        resources.pretrained_file("nope.zip")


def test_data_files_are_found_through_resources_only():
    # A path built from __file__ (``Path(__file__).parents[2] / "configs"``) points into the
    # source tree and breaks an installed wheel; slung_env.resources is the one way in.
    offenders = [f"{p.relative_to(ROOT)}:{i}" for top in ("slung_env", "agents")
                 for p in sorted((ROOT / top).rglob("*.py"))
                 for i, line in enumerate(p.read_text().splitlines(), 1)
                 if "__file__" in line]
    assert offenders == [], "use slung_env.resources.config_file / config_dir instead"

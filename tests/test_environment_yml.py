"""environment.yml is the whole environment: it covers pyproject's dependencies and every extra."""

from __future__ import annotations

import tomllib
from pathlib import Path

import yaml
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]

# PyPI name (with its extras) -> the conda-forge packages that provide it
CONDA_NAMES: dict[str, tuple[str, ...]] = {
    "torch": ("pytorch",),
    "ray": ("ray-core",),
    "ray[rllib]": ("ray-rllib",),
    "dask[distributed]": ("dask", "distributed"),
    "types-pyyaml": ("types-pyyaml",),
}


def _norm(name: str) -> str:
    return name.lower().replace("_", "-")


def _environment() -> tuple[dict[str, str], dict[str, str]]:
    """``({conda name: specifier}, {pip name: specifier})`` of environment.yml."""
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    assert env["channels"] == ["conda-forge"]
    conda: dict[str, str] = {}
    pip: dict[str, str] = {}
    for dep in env["dependencies"]:
        if isinstance(dep, dict):
            for line in dep["pip"]:
                if not line.startswith("-e"):
                    req = Requirement(line)
                    pip[_norm(req.name)] = str(req.specifier)
        else:
            req = Requirement(dep)
            conda[_norm(req.name)] = str(req.specifier)
    return conda, pip


def _requirements() -> list[Requirement]:
    """Every requirement of pyproject.toml but the extras that only name other extras."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = [Requirement(r) for r in project["dependencies"]]
    for extra in project["optional-dependencies"].values():
        reqs += [Requirement(r) for r in extra if not r.startswith("shiplab")]
    return reqs


def test_every_pyproject_requirement_is_in_the_environment_with_its_bounds() -> None:
    conda, pip = _environment()
    missing = []
    for req in _requirements():
        key = _norm(req.name) + (f"[{','.join(sorted(req.extras))}]" if req.extras else "")
        names = CONDA_NAMES.get(key, (_norm(req.name),))
        for name in names:
            have = conda.get(name, pip.get(name))
            if have is None:
                missing.append(f"{req} (as {name})")
            elif set(have.split(",")) != set(str(req.specifier).split(",")):
                missing.append(f"{req}: environment.yml has {name}{have}")
    assert not missing, "environment.yml lacks or differs from pyproject.toml:\n" + "\n".join(
        missing
    )


def test_the_jupyter_stack_and_the_cpu_torch_are_there() -> None:
    conda, pip = _environment()
    for name in ("anywidget", "ipywidgets", "jupyterlab", "pytorch-cpu", "ray-core", "viser"):
        assert name in conda or name in pip, name
    assert not set(conda) & set(pip), "a package from both conda and pip"


def test_the_package_itself_is_installed_by_pip() -> None:
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert "-e ." in pip

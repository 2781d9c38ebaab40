"""Dynamics models behind one small interface, selected by registered name.

A model turns a ship's specification into a row of coefficients (``coefficients``), derives the
model-independent quantities the controllers and integrator need (``derived``), and advances its
ships in place on the fresh arrays of a step (``advance``, a compiled kernel).  Register new models
with :func:`register_model`; scenario files pick one by name in a ship's ``model:`` field.

Examples:
    >>> from shiplab.physics.models import names, get_model
    >>> "thesis" in names()
    True
    >>> get_model("thesis").name
    'thesis'
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np

from shiplab.core.registry import Registry

__all__ = ["DynamicsModel", "get_model", "names", "register_model"]


@runtime_checkable
class DynamicsModel(Protocol):
    """What a dynamics model provides.

    Attributes:
        name: registered name.
        kind: id of the model's branch in the fused compiled step kernel, or -1 for a model that
            is stepped from Python (slower, but any model can be registered this way).
        coef_names: names of the rows of the model's coefficient block (at most ``C.N_COEF``).
        bow_fraction: position reference point, as a fraction of the length behind the bow.
    """

    name: str
    kind: int
    coef_names: tuple[str, ...]
    bow_fraction: float

    def coefficients(self, ship: Mapping[str, Any]) -> dict[str, float]:
        """Coefficients (SI) of one ship from its resolved specification (scenario field names)."""
        ...

    def derived(self, coef: Mapping[str, float], common: Mapping[str, float]) -> dict[str, float]:
        """Controller and integrator data of one ship.

        The keys are ``max_substep`` [s], ``nomoto_k`` [1/s], ``nomoto_t`` [s], ``u_ref`` [m/s],
        ``k_exp``, ``t_exp``, ``n_per_u`` [rev/s per m/s].
        """
        ...

    def steady_revolutions(
        self, coef: Mapping[str, float], common: Mapping[str, float], speed: float
    ) -> float:
        """Propeller revolutions [rev/s] that hold ``speed`` [m/s] straight ahead."""
        ...

    def advance(self, data: np.ndarray, table: np.ndarray, index: np.ndarray, dt: float) -> None:
        """Advance the sailing ships ``index`` by ``dt`` seconds, in place on the step's ``data``.

        ``data`` is the step's fresh array; ``table`` is ``ShipParams.table`` (the model's
        coefficients start at row ``C.COEF0``).
        """
        ...


_MODELS: Registry[DynamicsModel] = Registry("dynamics model")


def register_model(name: str, model: DynamicsModel) -> None:
    """Register ``model`` under ``name``; a name can be registered once."""
    if not isinstance(model, DynamicsModel):
        raise TypeError(f"{model!r} does not implement the DynamicsModel interface")
    _MODELS.register(name, model)


def get_model(name: str) -> DynamicsModel:
    """The model registered as ``name``."""
    return _MODELS.get(name)


def names() -> list[str]:
    """Registered model names, sorted."""
    return _MODELS.names()


def _register_builtin() -> None:
    from shiplab.physics.models.mmg import MMGModel
    from shiplab.physics.models.nomoto import NomotoModel
    from shiplab.physics.models.thesis import ThesisModel
    from shiplab.physics.models.track import TrackModel

    register_model("thesis", ThesisModel())
    register_model("mmg", MMGModel())
    register_model("nomoto", NomotoModel())
    register_model("track", TrackModel())


_register_builtin()

"""The controller interface shared by every baseline and every submission, and how they load.

A controller is a class with ``act(observations, infos) -> {agent: action}`` and an optional
``reset(env)`` called at each episode start. It loads by

* a registered name (``rs``): the shipped ones in :data:`BUILTIN` (the one list of them),
  other packages' under the ``cvtsc_bench.controllers`` entry-point group;
  ``NAME-VARIANT`` (``cvtsc-a5``) passes ``variant=VARIANT`` to a NAME that takes one,
* ``module:Class`` (an importable module), or
* ``path/to/file.py:Class`` (one file, the usual way to submit).
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from cvtsc_bench.errors import CvtscError

ENTRY_POINT_GROUP = "cvtsc_bench.controllers"

BUILTIN: dict[str, str] = {
    "rs": "cvtsc_bench.baselines.road_signs:RoadSigns",
    "cvtsc": "cvtsc_bench.baselines.cvtsc:CvtscAgent",
    "cvtsc-universal": "cvtsc_bench.baselines.cvtsc:UniversalCvtsc",
    "tl-universal": "cvtsc_bench.baselines.cvtsc:UniversalLights",
    "tl": "cvtsc_bench.baselines.cvtsc:LearnedTrafficLights",
    "fixed-time": "cvtsc_bench.baselines.signals:FixedTime",
    "max-pressure": "cvtsc_bench.baselines.signals:MaxPressure",
    "gap-out": "cvtsc_bench.baselines.signals:GapOut",
    "courteous": "cvtsc_bench.baselines.courteous:RuleCourteous",
    "actuated": "cvtsc_bench.baselines.signals:SumoActuated",
    "lookahead": "cvtsc_bench.baselines.lookahead:Lookahead",
}
"""Registered names of the shipped controllers -> ``module:Class``."""


class Controller:
    """Base class of controllers (subclassing it is optional: duck typing works too)."""

    name = ""
    """Short name for results tables; empty means the class name."""
    controls = "cav"
    """``cav``: courtesy stops on the unsignalized junction (actions: halt sets);
    ``signals``: the signalized variant (actions: green phases, 3 s amber, 2 s all-red);
    ``actuated``: the variant with SUMO's actuated lights, which need no action (always 0);
    ``static``: the lights' own fixed programs run untouched (a net's own lights; always 0)."""
    observation = "slots"
    """What the env shows it: ``slots`` (the paper's vector) or ``tokens`` (layout-free)."""
    cav_blind = False
    """True only if nothing the controller does depends on which vehicles are CAVs (it halts
    no CAV and reads no CAV flag). A suite evaluation then simulates each episode once and
    derives the other CAV rates' evidence by relabelling the vehicles (CAVs and HVs share
    one driver model, so the simulation is the same; a test checks it)."""

    def controls_on(self, scenario: Any) -> str:
        """What this controller acts on in ``scenario`` (default: ``controls``)."""
        return self.controls

    def reset(self, env: Any) -> None:
        """Called at the start of every episode with the env (spaces, intersections)."""

    def act(self, observations: dict[str, Any], infos: dict[str, dict]) -> dict[str, int]:
        """Return an action for every agent in ``observations``."""
        raise NotImplementedError


def registered_names() -> dict[str, str]:
    """Every name ``load_controller`` accepts -> its ``module:Class`` target."""
    names = dict(BUILTIN)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        names.setdefault(ep.name, ep.value)
    return names


def _import_target(target: str) -> Any:
    module_name, _, attr = target.partition(":")
    if not attr:
        raise CvtscError(f"controller {target!r} must look like module:Class or file.py:Class")
    if module_name.endswith(".py"):
        path = Path(module_name)
        if not path.is_file():
            raise CvtscError(f"controller file not found: {path}")
        mod_name = f"cvtsc_submission_{abs(hash(str(path.resolve())))}"
        spec = importlib.util.spec_from_file_location(mod_name, path)
        if spec is None or spec.loader is None:
            raise CvtscError(f"cannot load controller file {path}")
        module = importlib.util.module_from_spec(spec)
        sys.modules[mod_name] = module
        try:
            spec.loader.exec_module(module)
        except Exception as exc:
            del sys.modules[mod_name]
            raise CvtscError(f"controller file {path} failed to import: {exc}") from None
    else:
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            raise CvtscError(f"cannot import controller module {module_name!r}: {exc}") from None
    try:
        return getattr(module, attr)
    except AttributeError:
        raise CvtscError(f"{module_name} has no attribute {attr!r}") from None


def load_controller(spec: str, **kwargs: Any) -> Any:
    """Instantiate the controller named by ``spec`` (a name, module:Class or file.py:Class)."""
    names = registered_names()
    target = names.get(spec)
    base, _, variant = spec.partition("-")
    if target is None and variant and base in names and ":" not in spec:
        takes = inspect.signature(_import_target(names[base])).parameters
        if "variant" in takes:  # e.g. cvtsc-a5: the cvtsc controller, variant a5
            target = names[base]
            kwargs = {**kwargs, "variant": variant}
    if target is None:
        if ":" not in spec:
            raise CvtscError(
                f"unknown controller {spec!r}; valid names: {', '.join(sorted(names))} "
                "(or module:Class, path/to/file.py:Class)"
            )
        target = spec
    obj = _import_target(target)
    if not inspect.isclass(obj):
        raise CvtscError(f"controller {spec!r} is not a class")
    try:
        controller = obj(**kwargs)
    except Exception as exc:
        raise CvtscError(f"controller {spec!r} could not be created: {exc}") from None
    if not callable(getattr(controller, "act", None)):
        raise CvtscError(f"controller {spec!r} has no act(observations, infos) method")
    return controller


def controller_label(spec: str, controller: Any) -> str:
    """A short name for results tables: the registered name, else the class name."""
    if spec in registered_names():
        return spec
    return str(getattr(controller, "name", None) or type(controller).__name__)

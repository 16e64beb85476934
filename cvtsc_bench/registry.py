"""A registry of env ids (``t3-v0``) in the Gymnasium style: register once, make by id."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cvtsc_bench.errors import CvtscError

_REGISTRY: dict[str, Callable[..., Any]] = {}


def register(env_id: str, factory: Callable[..., Any]) -> None:
    """Register ``factory(**kwargs) -> env`` under ``env_id``; an existing id is refused."""
    _ensure_shipped()
    if env_id in _REGISTRY:
        raise CvtscError(f"env id {env_id!r} is already registered")
    _REGISTRY[env_id] = factory


def registered_ids() -> list[str]:
    _ensure_shipped()
    return sorted(_REGISTRY)


def make(env_id: str, **kwargs: Any) -> Any:
    """Create the env registered as ``env_id`` (e.g. ``make("t3-v0", cav_rate=0.5)``)."""
    _ensure_shipped()
    factory = _REGISTRY.get(env_id)
    if factory is None:
        raise CvtscError(f"unknown env id {env_id!r}; valid: {', '.join(sorted(_REGISTRY))}")
    return factory(**kwargs)


VARIANTS: dict[str, dict[str, Any]] = {
    "": {},
    "signals": {"control": "signals"},
    "actuated": {"control": "actuated"},
    "tokens": {"observation": "tokens"},
}
"""Each shipped scenario's rows: ``t3-v0``, ``t3-signals-v0`` (the env drives lights),
``t3-actuated-v0`` (SUMO's actuated lights), ``t3-tokens-v0`` (the layout-free observation);
a variant is the same env with other keyword arguments, which a caller's own override."""

_shipped_done = False


def _ensure_shipped() -> None:
    """Register the shipped scenarios on first use (cheap: reads their declarations)."""
    global _shipped_done
    if _shipped_done:
        return
    _shipped_done = True
    from cvtsc_bench.env import CvtscParallelEnv
    from cvtsc_bench.scenario import shipped_scenarios

    for scenario in shipped_scenarios().values():
        for variant, defaults in VARIANTS.items():
            name = f"{scenario.name}-{variant}" if variant else scenario.name

            def factory(_scenario=scenario, _defaults=defaults, **kwargs: Any) -> Any:
                return CvtscParallelEnv(_scenario, **{**_defaults, **kwargs})

            _REGISTRY[f"{name}-v{scenario.version}"] = factory

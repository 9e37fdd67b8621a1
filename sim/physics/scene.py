"""A scene: the world, the vehicle's start, the goal and desired path, the water current
and the sonar set-up — the physical situation a run takes place in (a value; scene
files are read by :mod:`sim.experiment.scenario`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .currents import STILL, CurrentField
from .world import World

__all__ = ["Scenario", "KnownFailure", "DEFAULT_DURATION"]

DEFAULT_DURATION = 2500.0


@dataclass(frozen=True)
class KnownFailure:
    """A run the scene marks as failing: why, and the failure it expects — the outcome
    it ends in and/or the measured bounds it keeps (its clearance, its altitude).  A
    marked run that does worse than this is a regression, not a known failure."""

    reason: str
    outcome: str | None = None  # goal, time, surfaced or collision
    min_clearance: float | None = None  # metres: the run keeps at least this
    min_altitude: float | None = None

    def bounds(self) -> dict[str, Any]:
        """What the mark expects, as the scene file says it (reason aside)."""
        return {k: v for k, v in (("outcome", self.outcome),
                                  ("min_clearance", self.min_clearance),
                                  ("min_altitude", self.min_altitude)) if v is not None}

    def __str__(self) -> str:
        return self.reason


@dataclass(frozen=True)
class Scenario:
    name: str
    world: World
    start: tuple[float, float, float, float]  # x, y, depth, heading (rad)
    goal: tuple[float, float, float]
    path: tuple[tuple[float, float], ...]
    current: CurrentField = STILL
    expect: dict[str, Any] = field(default_factory=dict)
    sonar: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    duration: float = DEFAULT_DURATION
    vehicle: dict[str, Any] = field(default_factory=dict)  # model, safety radius, envelope
    meta: dict[str, Any] = field(default_factory=dict)  # e.g. the family and parameters
    known_failure: dict[str, KnownFailure] = field(default_factory=dict)  # by run
    seed: int = 0  # the runs' noise seed (a command's --seed adds to it)

    def __post_init__(self) -> None:
        if isinstance(self.current, tuple):  # (east, north, down): a uniform stream
            object.__setattr__(self, "current", CurrentField(uniform=self.current))

"""A scene: the world, the vehicle's start, the goal and desired path, the water current
and the sonar set-up — the physical situation a run takes place in (a value; scene
files are read by :mod:`sim.experiment.scenario`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .world import World

__all__ = ["Scenario", "DEFAULT_DURATION"]

DEFAULT_DURATION = 2500.0


@dataclass(frozen=True)
class Scenario:
    name: str
    world: World
    start: tuple[float, float, float, float]  # x, y, depth, heading (rad)
    goal: tuple[float, float, float]
    path: tuple[tuple[float, float], ...]
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)
    expect: dict[str, Any] = field(default_factory=dict)
    sonar: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    duration: float = DEFAULT_DURATION
    vehicle: dict[str, float] = field(default_factory=dict)  # safety radius, depth envelope
    meta: dict[str, Any] = field(default_factory=dict)  # e.g. the family and parameters
    known_failure: dict[str, str] = field(default_factory=dict)  # run -> why it fails

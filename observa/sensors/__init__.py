"""The registry of sensor kinds: one module per kind, one entry here.

Adding a kind means writing ``observa/sensors/<kind>.py`` with a ``KIND``
(:class:`~observa.sensors.base.SensorKind`) and listing it below.
"""

from __future__ import annotations

from functools import lru_cache

from observa.sensors import accelerometer, depth, gyroscope, magnetometer, zero_rate
from observa.sensors.base import SensorKind, Template

REGISTRY: dict[str, SensorKind] = {
    m.KIND.name: m.KIND for m in (accelerometer, gyroscope, magnetometer, depth, zero_rate)
}


@lru_cache(maxsize=None)
def template(kind: str, centripetal: str, bias: bool) -> Template:
    """The derived block of ``kind`` (derived once per process and option set)."""
    return REGISTRY[kind].derive(centripetal, bias)


__all__ = ["REGISTRY", "SensorKind", "Template", "template"]

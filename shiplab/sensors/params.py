"""The sensor settings of a ship: small frozen records, built from a scenario by its compiler.

These records are the sensors' own; the scenario schema (:mod:`shiplab.scenario.schema`) takes
its defaults from them and :func:`shiplab.scenario.compile.sensor_params` turns a validated
``sensors:`` entry into one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["AisParams", "CameraParams", "ImpactParams", "LidarParams", "SensorParams"]


@dataclass(frozen=True)
class AisParams:
    """AIS: the other ships' position, heading and speed, as their transponders report them.

    Attributes:
        enabled: whether the ship has it (default on).
        range_m: reception range [m]; None = unlimited.
        interval_s: report interval [s]; 0 = every step (a report holds until the next one).
        noise_position_m: standard deviation of the reported position [m] (seeded).
        noise_heading_deg: standard deviation of the reported heading [deg].
        noise_speed_kn: standard deviation of the reported speed [kn].
    """

    enabled: bool = True
    range_m: float | None = None
    interval_s: float = 0.0
    noise_position_m: float = 0.0
    noise_heading_deg: float = 0.0
    noise_speed_kn: float = 0.0


@dataclass(frozen=True)
class LidarParams:
    """Lidar: ``n_beams`` rays all round from the reference point, up to ``range_m`` [m].

    Attributes:
        enabled: whether the ship has it (default off).
        n_beams: number of beams, evenly spaced from dead ahead clockwise.
        range_m: beam length [m].
        noise_m: standard deviation of each reading [m] (seeded).
    """

    enabled: bool = False
    n_beams: int = 64
    range_m: float = 2000.0
    noise_m: float = 0.0


@dataclass(frozen=True)
class CameraParams:
    """Camera: the ships and land inside a cone ahead; land hides the ships behind it.

    Attributes:
        enabled: whether the ship has it (default off).
        half_angle_deg: half the cone's opening [deg] either side of the heading.
        range_m: how far the camera sees [m].
    """

    enabled: bool = False
    half_angle_deg: float = 30.0
    range_m: float = 3000.0


@dataclass(frozen=True)
class ImpactParams:
    """Impact sensor (a collision with land or another hull). Default on."""

    enabled: bool = True


@dataclass(frozen=True)
class SensorParams:
    """All the sensors of one ship."""

    ais: AisParams = field(default_factory=AisParams)
    lidar: LidarParams = field(default_factory=LidarParams)
    camera: CameraParams = field(default_factory=CameraParams)
    impact: ImpactParams = field(default_factory=ImpactParams)


DEFAULT = SensorParams()

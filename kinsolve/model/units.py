"""The units a robot's or a problem's numbers are measured in (``units: SI``) -- for display only.

kinsolve computes with numbers; a file that names its units gets them printed beside every
given and every value at the configuration: lengths in m, angles in rad (shown in degrees where
they are multiples of a degree, as always), forces in N, moments in N·m, linear velocities in
m/s, angular velocities in rad/s -- and a joint's load in N·m (revolute) or N (prismatic), its
rate in rad/s or m/s.  Without ``units:`` nothing is printed, as every number is then in the
units the sheet uses.

>>> Units().moment, Units(length="mm").velocity, Units().angular_velocity
('N·m', 'mm/s', 'rad/s')
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Units", "SYSTEMS", "LENGTHS", "FORCES", "TIMES"]

LENGTHS = ("m", "cm", "mm")
FORCES = ("N", "kN")
TIMES = ("s", "ms", "min")


@dataclass(frozen=True)
class Units:
    """The base units: ``length``, ``force``, ``time`` (angles are radians)."""

    length: str = "m"
    force: str = "N"
    time: str = "s"
    angle: str = "rad"

    @property
    def moment(self) -> str:
        return f"{self.force}·{self.length}"

    @property
    def velocity(self) -> str:
        return f"{self.length}/{self.time}"

    @property
    def angular_velocity(self) -> str:
        return f"{self.angle}/{self.time}"


SYSTEMS = {"SI": Units()}

"""The AX-12A's compliance settings as its control table holds them, and the robots' choices.

A Dynamixel AX-12A servo does not take a gain: it takes three bytes of its control
table (Robotis e-manual, addresses 26-29 and 48):

* **compliance margin**: a dead band of that many position units (0.29 deg) around the
  goal, where the servo applies no torque;
* **compliance slope**: the error span, in position units past the margin, over which the
  torque ramps up to the maximum (the larger, the softer: 16 ~ 18 N m/rad, 32 ~ 9.2,
  128 ~ 2.3, ``bioloid-facts.md``);
* **punch**: the smallest torque the servo applies once outside the margin, in 1/1023 of
  the maximum.

The paper's robots set them per situation (firmware ``robotis/constants.h`` and
``dynamixel_functions.ino`` of the paper's first author, ``hardware-data.md``): the
settings below, each named for its situation. The controller chooses the situation, the
simulator (or the real servo) turns the bytes into torque.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ControllerError


@dataclass(frozen=True)
class ComplianceSetting:
    """One servo's compliance as three control-table values: ``margin`` (position units),
    ``slope`` (position units) and ``punch`` (1/1023 of the maximum torque)."""

    margin: int
    slope: int
    punch: int

    def __post_init__(self) -> None:
        for name, value, low, high in (("margin", self.margin, 0, 254), ("slope", self.slope, 1, 254),
                                       ("punch", self.punch, 0, 1023)):
            if isinstance(value, bool) or not (isinstance(value, int) and low <= value <= high):
                raise ControllerError(f"compliance {name}", f"must be a whole number from {low} to "
                                      f"{high} (AX-12A control table)", value=value)


# The robots' settings (firmware constants; hardware-data.md, "Servo settings on the robot").
HOLDING = ComplianceSetting(1, 32, 32)  # the firmware's defaults, restored before each twitch
TWITCH_SOFT = ComplianceSetting(2, 128, 20)  # the servos that do not twitch, while one does
TWITCH_MOVING = ComplianceSetting(1, 32, 50)  # the servo that twitches
RECENTRING = ComplianceSetting(1, 32, 30)  # every servo, back at the neutral pose after a twitch
WALKING = ComplianceSetting(1, 16, 100)  # every servo while walking ("stiff")
# An earlier soft margin in a firmware comment, 50 units (about 15 deg), is the paper's figure.
PAPER_SOFT = ComplianceSetting(50, 128, 20)

"""Servo classes: the physical parameters of each kind of servo, and their MJCF ``<default>`` classes."""

from dataclasses import dataclass

from singingbot.motor_layout import Motor

GEAR_DAMPING = 0.02
"""N m s/rad of viscous friction in each servo gearbox (the servo's own damping is the actuator's kv)."""


@dataclass(frozen=True)
class ServoClass:
    """Physical servo parameters: position gain (N m/rad), torque limit (N m), reflected rotor inertia (kg m^2)."""

    kp: float
    torque: float
    armature: float


SERVOS = {
    # kp = stall torque / 3 deg of horn error, as a stiff hobby-servo position loop
    # armature = the gearbox's reflected rotor inertia (rotor ~2e-7 kg m^2 x ratio^2, ratio ~100-300); with
    # less the stiff position loop (sqrt(kp / armature) x dt > 1.5) chatters bang-bang at the torque limit
    "face": ServoClass(kp=19.0, torque=1.0, armature=2e-3),  # ~10 kg cm standard hobby servo (MG996R class)
    "lips": ServoClass(kp=47.5, torque=2.5, armature=5e-3),  # ~25 kg cm digital servo (DS3225 class)
    "jaw": ServoClass(kp=115.0, torque=6.0, armature=5e-3),  # ~60 kg cm high-torque servo (DS5160 class)
    "neck": ServoClass(kp=190.0, torque=10.0, armature=0.02),  # ~100 kg cm high-torque servo
}


def servo_class_name(motor: Motor) -> str:
    """The motor's servo class, as the robot YAML's ``servo_class`` names it (e.g. "lips": the lip and corner
    linkages stretch the most skin, and 10 kg cm servos stalled at full stretch)."""
    return motor.servo_class


def servo_class(motor: Motor) -> ServoClass:
    """The physical servo of ``motor``."""
    return SERVOS[servo_class_name(motor)]


def default_class(name: str) -> str:
    """MJCF default class name of a servo class."""
    return f"servo_{name}"


def defaults_xml(indent: str = "    ") -> list[str]:
    """One ``<default>`` class per servo class: the horn joint's armature and damping, the position servo's
    gain, damping ratio and torque limit (``ctrlrange`` and the joint's ``range`` stay per motor)."""
    lines = []
    for name, sc in SERVOS.items():
        lines += [
            f'{indent}<default class="{default_class(name)}">',
            f'{indent}  <joint armature="{sc.armature:g}" damping="{GEAR_DAMPING:g}"/>',
            f'{indent}  <position kp="{sc.kp:g}" dampratio="1" forcerange="{-sc.torque:g} {sc.torque:g}"/>',
            f"{indent}</default>",
        ]
    return lines

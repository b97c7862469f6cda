"""The gear set: a frozen description of a single-stage planetary spur-gear set (SI units)."""
from __future__ import annotations

from dataclasses import dataclass, fields
import math

from planetherm.errors import InputError, Problems

__all__ = ["GearSet", "GEARS"]

GEARS = ("sun", "planet", "ring")


@dataclass(frozen=True)
class GearSet:
    """Planetary spur-gear set: sun input, carrier output, ring fixed.

    Profile-shift convention (ISO 21771 for external gears): a positive ``x_sun``/``x_planet``
    moves the generating rack away from the centre (thicker tooth). For the ring, a positive
    ``x_ring`` moves the tooth space outward, towards the rim: the ring tooth gets thinner, its tip
    and root radii grow by ``x_ring·m`` (the shaper-cutter convention of Colbourne 1987, ch. 4).

    Attributes
    ----------
    module_m : float
        Normal module m (m).
    z_sun, z_planet, z_ring : int
        Numbers of teeth (the ring's counted positive).
    n_planets : int
        Number of equally spaced planets N.
    pressure_angle_rad : float
        Reference (cutter) pressure angle α (rad).
    face_width_m : float
        Face width b (m), the same for all gears.
    x_sun, x_planet, x_ring : float
        Profile shift coefficients (–).
    addendum_coef, dedendum_coef, root_fillet_coef : float
        h_a*, h_f*, ρ_f* of the basic rack profile (ISO 53 profile A: 1.0, 1.25, 0.38).
    bore_radius_sun_m, bore_radius_planet_m : float
        Bore radii (m).
    ring_outer_radius_m : float
        Outer radius of the ring rim (m).
    thickness_allowance_sun_m, thickness_allowance_planet_m, thickness_allowance_ring_m : float
        Reduction of the circular tooth thickness at the reference circle (m) that creates the
        design backlash (DIN 3967 tooth thickness deviation, taken positive). Default 0.05 mm each,
        which gives a normal backlash of about 0.094 mm on each mesh of the reference set.
    """

    module_m: float = 2.0e-3
    z_sun: int = 24
    z_planet: int = 36
    z_ring: int = 96
    n_planets: int = 3
    pressure_angle_rad: float = math.radians(20.0)
    face_width_m: float = 30.0e-3
    x_sun: float = 0.0
    x_planet: float = 0.0
    x_ring: float = 0.0
    addendum_coef: float = 1.0
    dedendum_coef: float = 1.25
    root_fillet_coef: float = 0.38
    bore_radius_sun_m: float = 10.0e-3
    bore_radius_planet_m: float = 14.0e-3
    ring_outer_radius_m: float = 110.0e-3
    thickness_allowance_sun_m: float = 0.05e-3
    thickness_allowance_planet_m: float = 0.05e-3
    thickness_allowance_ring_m: float = 0.05e-3

    def __post_init__(self):
        f = "gearset."
        p = Problems()  # every range problem is reported at once
        m_ok = p.range(f + "module_m", self.module_m, lo=1e-4, hi=0.1)
        for name, lo, hi in (("z_sun", 6, 1000), ("z_planet", 6, 1000), ("z_ring", 20, 3000), ("n_planets", 1, 20)):
            p.range(f + name, getattr(self, name), lo=lo, hi=hi, integer=True)
        p.range(f + "pressure_angle_rad", self.pressure_angle_rad, lo=math.radians(10), hi=math.radians(35))
        # b from 0.5 mm (a shim) to 2 m; below, stresses and flash temperatures lose meaning
        p.range(f + "face_width_m", self.face_width_m, lo=0.5e-3, hi=2.0)
        for g in GEARS:
            p.range(f + f"x_{g}", getattr(self, f"x_{g}"), lo=-1.5, hi=1.5)
            p.range(f + f"thickness_allowance_{g}_m", getattr(self, f"thickness_allowance_{g}_m"),
                    lo=0, hi=0.25 * self.module_m if m_ok else None)
        a_ok = p.range(f + "addendum_coef", self.addendum_coef, lo=0.5, hi=1.5)
        p.range(f + "dedendum_coef", self.dedendum_coef, lo=self.addendum_coef if a_ok else 0.5, hi=2.0,
                lo_open=True)
        p.range(f + "root_fillet_coef", self.root_fillet_coef, lo=0, hi=0.6, lo_open=True)
        # radii from 0.1 mm to 10 m; the geometric checks below bound them by the teeth
        for name in ("bore_radius_sun_m", "bore_radius_planet_m", "ring_outer_radius_m"):
            p.range(f + name, getattr(self, name), lo=1e-4, hi=10.0)
        p.raise_if_any()
        # integers given as floats in a TOML file are accepted and normalised
        for name in ("z_sun", "z_planet", "z_ring", "n_planets"):
            object.__setattr__(self, name, int(getattr(self, name)))
        from .checks import check_gearset  # late import: checks need the involute maths

        check_gearset(self)

    def teeth(self, gear: str) -> int:
        """Number of teeth of ``gear`` in {"sun", "planet", "ring"}."""
        return getattr(self, f"z_{_gear(gear)}")

    def shift(self, gear: str) -> float:
        """Profile shift coefficient of ``gear``."""
        return getattr(self, f"x_{_gear(gear)}")

    def thickness_allowance_m(self, gear: str) -> float:
        """Tooth thickness allowance of ``gear`` (m)."""
        return getattr(self, f"thickness_allowance_{_gear(gear)}_m")

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))


def _gear(gear: str) -> str:
    if gear not in GEARS:
        raise InputError("gear", gear, "one of " + ", ".join(map(repr, GEARS)))
    return gear

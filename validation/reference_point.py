"""The run's reference point: where its two operating conditions meet (docs/outputs.md).

Condition 1 sweeps the sun speed at one torque, condition 2 the torque at one speed; the
reference point is condition 1's point nearest condition 2's speed. Every stage that reports
"the reference point" — the report's reference tables and D1, the FE field files, the base of
the dynamics (Ω ↔ speed, b_c, k̄, ω_n), the sensitivity study and the plane-vs-3D statement —
reads this one point, so their numbers are of the same chain result. It is condition 2's speed
exactly when that speed is one of condition 1's (the built-in case: 5000 rpm); otherwise the
report says how far it is (:func:`reference_note`).
"""
from __future__ import annotations

import numpy as np

from planetherm.case import OperatingPoint, rad_per_s_to_rpm

__all__ = ["reference_index", "reference_operating_point", "reference_note"]


def reference_index(case, speed_sweep) -> int:
    """Index in ``speed_sweep`` (condition 1) of the point nearest condition 2's speed."""
    return int(np.argmin(np.abs(np.asarray(speed_sweep.x, float) - case.sweeps.torque_speed_rad_per_s)))


def reference_operating_point(case, speed_sweep) -> OperatingPoint:
    """The reference point: condition 1's speed nearest condition 2's (rad/s), at condition 1's torque (N·m)."""
    return OperatingPoint(float(speed_sweep.x[reference_index(case, speed_sweep)]), case.sweeps.speed_torque_n_m)


def reference_note(case, speed_sweep) -> str | None:
    """A sentence for the report when the reference speed is not condition 2's speed (else None)."""
    w = float(speed_sweep.x[reference_index(case, speed_sweep)])
    w2 = case.sweeps.torque_speed_rad_per_s
    if abs(w - w2) <= 1e-9 * w2:
        return None
    return (f"The reference point is at {rad_per_s_to_rpm(w):.0f} rpm, the speed-sweep point nearest condition 2's "
            f"{rad_per_s_to_rpm(w2):.0f} rpm, which is not one of condition 1's speeds: every reference-point "
            "result of this report (tables, D1, fields, the dynamics' base, the sensitivity study, plane "
            "against 3D) is of that point.")

"""validation/reference_point.py: the one reference point every stage reads.

Hand values: a case whose condition 2 runs at 250 rad/s (2387 rpm) and whose condition 1 runs at
100, 240, 270, 400 rad/s at 150 N·m. |240 − 250| = 10 < |270 − 250| = 20, so the reference point
is (240 rad/s, 150 N·m), an inner point of the sweep; 240 rad/s = 240 · 30/π = 2292 rpm.
"""
import dataclasses

import numpy as np
import pytest

import planetherm
from planetherm.case import OperatingPoint, Sweeps
from planetherm.validation import fields
from planetherm.validation import plane_vs_3d as pv
from planetherm.validation import sensitivity as sens
from planetherm.validation.cache import Cache
from planetherm.validation.reference_point import reference_index, reference_note, reference_operating_point
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import ThermalSweep


@pytest.fixture(scope="module")
def case():
    c = planetherm.load_case()
    return dataclasses.replace(c, sweeps=Sweeps(speed_torque_n_m=150.0, speed_rad_per_s=(100.0, 240.0, 270.0, 400.0),
                                                torque_speed_rad_per_s=250.0, torque_n_m=(100.0, 200.0)))


SPEED = ThermalSweep("speed", np.array([100.0, 240.0, 270.0, 400.0]), ("a", "b", "c", "d"))
TORQUE = ThermalSweep("torque", np.array([100.0, 200.0]), ("e", "f"))


def test_the_reference_point_is_condition_1s_point_nearest_condition_2s_speed(case):
    assert reference_index(case, SPEED) == 1
    op = reference_operating_point(case, SPEED)
    assert op == OperatingPoint(240.0, 150.0) and type(op.sun_speed_rad_per_s) is float


def test_every_stage_reads_the_same_reference_point(case):
    """The FE fields' reference, the plane-vs-3D statement's point and the sensitivity study's
    point (when the run passes it) are all (240 rad/s, 150 N·m); the sensitivity study alone
    defaults to where the conditions meet, (250 rad/s, 150 N·m)."""
    op = OperatingPoint(240.0, 150.0)
    assert fields.points_of_interest(case, SPEED, TORQUE)["reference"] == op
    assert pv.reference_operating_point(case, SPEED) == op
    asked = []

    def run_points(c, ops):
        asked.extend(ops)
        raise StopIteration  # only the point asked for matters here

    with pytest.raises(StopIteration):
        sens.reference_point_sensitivity(case, ChainSettings(size_factor=4.0), Cache(None), run_points, op=op)
    with pytest.raises(StopIteration):
        sens.reference_point_sensitivity(case, ChainSettings(size_factor=4.0), Cache(None), run_points)
    assert asked == [op, OperatingPoint(250.0, 150.0)]


def test_the_report_says_when_the_reference_speed_is_not_condition_2s(case):
    note = reference_note(case, SPEED)
    assert note.startswith("The reference point is at 2292 rpm, the speed-sweep point nearest condition 2's 2387 rpm")
    on = ThermalSweep("speed", np.array([100.0, 250.0 * (1 + 5e-10), 400.0]), ("a", "b", "c"))
    assert reference_note(case, on) is None  # condition 2's speed to round-off: no note
    off = ThermalSweep("speed", np.array([100.0, 250.0 * (1 + 2e-9), 400.0]), ("a", "b", "c"))
    assert reference_note(case, off) is not None

"""A sector field refuses points that are not (2, N) (sampled mutation campaign, docs/testing.md):
a (1, N) array would otherwise broadcast against the centre into (2, N) and return the field at
points nobody asked for."""
import math

import numpy as np
import pytest

from planetherm import fem
from planetherm.fem.periodic import Periodicity
from planetherm.geometry.gearset import GearSet
from planetherm.geometry.mesh import gear_mesh


def test_sector_field_rejects_points_of_the_wrong_shape():
    gs = GearSet()
    sector = gear_mesh(gs, "sun", 3.0, sector=True)
    per = Periodicity(2 * math.pi / gs.teeth("sun"), "cut_start", "cut_end")
    hs = fem.solve_heat(sector, 46.0, [fem.HeatFlux("drive_flank", 5e4), fem.Convection("bore", 100.0, 320.0)],
                        order=1, periodicity=per, solver="direct")
    ok = hs.temperature(np.array([[0.02], [0.001]]))
    assert ok.shape == (1,) and np.isfinite(ok).all()
    for bad in (np.zeros((1, 4)) + 0.02, np.zeros((3, 4)) + 0.02):
        with pytest.raises(ValueError, match=r"shape \(2, N\)"):
            hs.temperature(bad)

"""Each assembly/interference check fires with a clear message that names the field."""
import math

import pytest

from planetherm.errors import InputError
from planetherm.geometry import GearSet, geometry_checks


def test_reference_set_passes_every_check():
    checks = geometry_checks(GearSet())
    assert len(checks) >= 15
    errors = [c for c in checks if c.severity == "error"]
    assert all(c.passed for c in errors), [c for c in errors if not c.passed]
    # the one known warning: with h_a* = 1 on the ring, its tip reaches 0.10 mm into the planet's
    # root fillet (contact radius 34.340 mm < form radius 34.441 mm of the rack-cut planet)
    warnings = [c for c in checks if not c.passed]
    assert [c.name for c in warnings] == ["planet_ring: contact on the planet's involute, above its form radius"]
    assert "0.102 mm" in warnings[0].detail


def test_shorter_ring_addendum_is_not_needed_for_the_sun_mesh():
    checks = {c.name: c for c in geometry_checks(GearSet())}
    assert checks["sun_planet: contact on the sun's involute, above its form radius"].passed
    assert checks["sun_planet: contact on the planet's involute, above its form radius"].passed


@pytest.mark.parametrize("kwargs, field, words", [
    (dict(z_ring=95), "gearset.z_ring", "z_s + 2 z_p"),
    (dict(n_planets=7), "gearset.n_planets", "divisor of z_s + z_r = 120"),
    (dict(module_m=-2e-3), "gearset.module_m", ">= 0.0001"),
    (dict(pressure_angle_rad=0.17453292519943295), "gearset.pressure_angle_rad", "base radius"),
    (dict(z_sun=12, z_planet=42, z_ring=96, n_planets=3), "gearset.x_sun", "undercut"),
    (dict(z_sun=20, z_planet=38, z_ring=96, n_planets=2, x_sun=1.0, x_planet=-1.0, x_ring=-1.0), "gearset.x_sun", "pointed"),
    (dict(bore_radius_sun_m=21e-3), "gearset.bore_radius_sun_m", "root radius"),
    (dict(ring_outer_radius_m=99e-3), "gearset.ring_outer_radius_m", "ring root radius"),
    (dict(addendum_coef=1.2, dedendum_coef=1.25), "gearset", "interference"),
])
def test_bad_sets_raise_named_errors(kwargs, field, words):
    with pytest.raises(InputError) as err:
        GearSet(**kwargs)
    msg = str(err.value)
    assert err.value.field.startswith(field)
    assert words in msg or words in err.value.hint or words in err.value.allowed


def test_too_many_planets_tips_collide():
    # z_s = 24, z_p = 36, N = 5: centre spacing 2·60·sin 36° = 70.5 mm < tip diameter 76 mm
    with pytest.raises(InputError, match="tips clear"):
        GearSet(n_planets=5)


def test_shifted_set_needs_equal_centre_distances():
    with pytest.raises(InputError, match="a'_pr = a'_sp"):
        GearSet(x_sun=0.3)


def test_balanced_shift_is_coaxial():
    # x_s = −x_p keeps a'_sp = a at α_w = α; x_r = x_p keeps a'_pr = a (V-zero pair)
    gs = GearSet(x_sun=-0.2, x_planet=0.2, x_ring=0.2)
    assert all(c.passed for c in geometry_checks(gs) if c.severity == "error")
    assert math.isclose(gs.x_sun, -0.2)


def _unchecked_gearset(**kw):
    """A GearSet that skips validation, to probe one check on an internal pair that a planetary
    set could not have (z_r − z_p = z_s + z_p >= 12 for a coaxial set)."""
    import dataclasses

    gs = object.__new__(GearSet)
    for f in dataclasses.fields(GearSet):
        object.__setattr__(gs, f.name, kw.get(f.name, f.default))
    return gs


def test_trochoid_check_detects_small_tooth_differences():
    # Limiting behaviour (Colbourne 1987 ch. 8): as z2 − z1 → small the planet's tip corners cut
    # the ring teeth while leaving mesh; the penetration must shrink as the difference grows and
    # vanish for the reference pair (z2 − z1 = 60).
    from planetherm.geometry import mesh_geometry
    from planetherm.geometry.checks import _trochoid_penetration

    pens = []
    for z_ring in (38, 40, 42, 96):
        gs = _unchecked_gearset(z_planet=36, z_ring=z_ring, ring_outer_radius_m=z_ring * 1e-3 + 0.012)
        pens.append(_trochoid_penetration(gs, mesh_geometry(gs, "planet_ring")))
    assert pens[0] > pens[1] > pens[2] > 1e-4   # 1.19, 0.78, 0.24 mm measured
    assert pens[3] == 0.0

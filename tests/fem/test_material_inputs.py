"""The material protocol (fem/material.py): ranges of ElasticMaterial, E(T) / alpha(T)
evaluation and the errors of duck-typed materials.

References: the module docstring's ranges (E > 0 Pa, -1 < nu < 0.5, reference temperature
> 0 K, conductivity > 0 W/(m K)), each tested on both sides of the limit; the linear law
E(T) = E0 [1 - k_E (T - T0)] (model.md §3) evaluated by hand.
"""
from types import SimpleNamespace

import numpy as np
import pytest

from planetherm.fem import ElasticMaterial
from planetherm.fem.material import poisson_ratio, thermal_expansion, youngs_modulus

TINY = 5e-324


def test_youngs_modulus_must_be_positive():
    assert ElasticMaterial(TINY, 0.3, 1e-5).youngs_modulus_pa == TINY
    with pytest.raises(ValueError, match=r"ElasticMaterial\.youngs_modulus_pa = 0.0 out of range: must be > 0 Pa"):
        ElasticMaterial(0.0, 0.3, 1e-5)
    with pytest.raises(ValueError, match=r"youngs_modulus_pa = -1.0"):
        ElasticMaterial(-1.0, 0.3, 1e-5)


@pytest.mark.parametrize("nu", [-1.0, 0.5, 0.7, -1.5])
def test_poisson_ratio_limits_are_exclusive(nu):
    with pytest.raises(ValueError, match=r"ElasticMaterial\.poisson_ratio = .* must satisfy -1 < nu < 0.5"):
        ElasticMaterial(2e11, nu, 1e-5)


@pytest.mark.parametrize("nu", [-1.0 + 1e-12, 0.0, 0.5 - 1e-12])
def test_poisson_ratio_just_inside_the_limits_is_accepted(nu):
    assert ElasticMaterial(2e11, nu, 1e-5).poisson_ratio == nu


def test_reference_temperature_and_conductivity_must_be_positive():
    assert ElasticMaterial(2e11, 0.3, 1e-5, reference_temperature_k=TINY).reference_temperature_k == TINY
    with pytest.raises(ValueError, match=r"reference_temperature_k = 0.0 out of range: must be > 0 K"):
        ElasticMaterial(2e11, 0.3, 1e-5, reference_temperature_k=0.0)
    assert ElasticMaterial(2e11, 0.3, 1e-5, conductivity_w_per_m_k=TINY).conductivity_w_per_m_k == TINY
    assert ElasticMaterial(2e11, 0.3, 1e-5, conductivity_w_per_m_k=None).conductivity_w_per_m_k is None
    with pytest.raises(ValueError, match=r"conductivity_w_per_m_k = 0.0 out of range: must be > 0 W/\(m K\)"):
        ElasticMaterial(2e11, 0.3, 1e-5, conductivity_w_per_m_k=0.0)


def test_temperature_dependent_modulus_and_expansion_by_hand():
    # E(T) = E0 [1 - kE (T - T0)], E0 = 2e11 Pa, kE = 4e-4 /K, T0 = 300 K:
    # T = 300, 350, 400 K -> 2e11 * (1, 0.98, 0.96)
    mat = ElasticMaterial(lambda T: 2e11 * (1 - 4e-4 * (T - 300.0)), 0.3,
                          lambda T: 1e-5 + 1e-8 * (T - 300.0))
    T = np.array([300.0, 350.0, 400.0])
    assert youngs_modulus(mat, T) == pytest.approx([2e11, 1.96e11, 1.92e11], rel=1e-15)
    assert thermal_expansion(mat, T) == pytest.approx([1e-5, 1.05e-5, 1.1e-5], rel=1e-14)
    # constants are broadcast to the temperature array's shape
    const = ElasticMaterial(2e11, 0.3, 1.2e-5)
    T2 = np.full((2, 3), 310.0)
    assert youngs_modulus(const, T2).shape == (2, 3)
    assert np.all(thermal_expansion(const, T2) == 1.2e-5)


def test_youngs_modulus_at_is_preferred_to_the_attribute():
    # the protocol: a youngs_modulus_at method wins over youngs_modulus_pa
    mat = SimpleNamespace(youngs_modulus_pa=1.0, youngs_modulus_at=lambda T: 3e11 - 1e8 * T,
                          poisson_ratio=0.25, thermal_expansion_per_k=1e-5)
    assert youngs_modulus(mat, np.array([100.0, 1000.0])) == pytest.approx([2.9e11, 2.0e11], rel=1e-15)


def test_a_modulus_that_turns_non_positive_is_refused_with_its_minimum():
    # E(T) = 1e9 (400 - T) Pa: T = 300 -> 1e11, T = 500 -> -1e11 (the minimum)
    mat = ElasticMaterial(lambda T: 1e9 * (400.0 - T), 0.3, 1e-5)
    with pytest.raises(ValueError, match=r"Young's modulus min = -1e\+11 Pa out of range .* 300.00\.\.500.00 K"):
        youngs_modulus(mat, np.array([300.0, 500.0]))
    # exactly zero at T = 400 K is refused too (must be > 0)
    with pytest.raises(ValueError, match=r"min = 0 Pa"):
        youngs_modulus(mat, np.array([400.0]))
    assert youngs_modulus(mat, np.array([399.0])) == pytest.approx([1e9])


def test_non_finite_material_values_are_refused():
    mat = ElasticMaterial(lambda T: np.where(T > 350.0, np.nan, 2e11), 0.3,
                          lambda T: np.where(T > 350.0, np.inf, 1e-5))
    with pytest.raises(ValueError, match="material youngs_modulus_pa is not finite"):
        youngs_modulus(mat, np.array([300.0, 400.0]))
    with pytest.raises(ValueError, match="material thermal_expansion_per_k is not finite"):
        thermal_expansion(mat, np.array([300.0, 400.0]))
    duck = SimpleNamespace(youngs_modulus_at=lambda T: np.full_like(T, np.nan))
    with pytest.raises(ValueError, match="material youngs_modulus_at is not finite"):
        youngs_modulus(duck, np.array([300.0]))


def test_a_duck_typed_material_missing_an_attribute_is_a_type_error():
    with pytest.raises(TypeError, match=r"material SimpleNamespace has no attribute 'youngs_modulus_pa'"):
        youngs_modulus(SimpleNamespace(), np.array([300.0]))
    with pytest.raises(TypeError, match=r"no attribute 'thermal_expansion_per_k'"):
        thermal_expansion(SimpleNamespace(), np.array([300.0]))
    with pytest.raises(TypeError, match=r"no attribute 'poisson_ratio'"):
        poisson_ratio(SimpleNamespace())


@pytest.mark.parametrize("nu", [0.5, -1.0, 0.6])
def test_duck_typed_poisson_ratio_out_of_range(nu):
    with pytest.raises(ValueError, match=r"material poisson_ratio = .* out of range: -1 < nu < 0.5"):
        poisson_ratio(SimpleNamespace(poisson_ratio=nu))


@pytest.mark.parametrize("nu", [0.5 - 1e-12, -1.0 + 1e-12])
def test_duck_typed_poisson_ratio_just_inside(nu):
    assert poisson_ratio(SimpleNamespace(poisson_ratio=nu)) == nu

"""planetherm.dynamics — nonlinear torsional dynamics of the planetary set (model.md §9).

Layers: :mod:`.integrator` (Dormand–Prince 5(4), numba, knows nothing of gears) and
:mod:`.lyapunov` (periodic runs, largest Lyapunov exponent) for any ODE; :mod:`.parameters` and
:mod:`.model` (the planetary equations); :mod:`.response`, :mod:`.analysis`, :mod:`.sweep`
(Poincaré, classification, impact states, bifurcation sweeps); :mod:`.shooting` (periodic orbits,
Floquet multipliers), :mod:`.continuation` (branches through folds, period doubling,
Neimark–Sacker), :mod:`.updown` (up/down sweeps, hysteresis), :mod:`.operating_map` (speed ×
torque maps); :mod:`.oscillators` (reference Duffing oscillator); :mod:`.plots`,
:mod:`.branch_plots`, :mod:`.map_plots` (figures, lazy matplotlib); :mod:`.cli_support` and
:mod:`.map_cli` (the ``planetherm dynamics`` and ``planetherm map`` commands).
"""
from .analysis import (IMPACT_STATES, ImpactState, MotionClass, Spectrum, classify_motion,
                       detect_period, impact_state, spectrum, zero_one_test)
from .integrator import (JAC_SIGNATURE, RHS_SIGNATURE, Solution, integrate, ode_function,
                         ode_jacobian, switch_instants)
from .lyapunov import LyapunovResult, PeriodicRun, largest_lyapunov, periodic_run
from .model import (friction_power, linear_matrices, mechanical_energy, mesh_quantities,
                    natural_frequencies, pack_parameters, planetary_jacobian, planetary_rhs,
                    static_state, switch_phases)
from .parameters import (MeshParameters, MeshStiffness, PlanetaryParameters,
                         planetary_parameters, reference_parameters, with_parameter)
from .response import ForcedSystem, SteadyResponse, planetary_system, steady_response
from .sweep import (BifurcationResult, IndexSweep, PlanetarySweep, SweepSettings,
                    bifurcation)
from .shooting import PeriodicOrbit, floquet_stability, monodromy, periodic_orbit
from .continuation import Branch, ContinuationSettings, SpecialPoint, continue_orbits
from .updown import HysteresisInterval, UpDownResult, up_down_sweep
from .operating_map import (MOTION_TYPES, OperatingMap, PlanetaryOperatingFactory,
                            operating_map)

__all__ = [
    "integrate", "Solution", "ode_function", "ode_jacobian", "RHS_SIGNATURE", "JAC_SIGNATURE",
    "switch_instants", "largest_lyapunov", "LyapunovResult", "periodic_run", "PeriodicRun",
    "MeshStiffness", "MeshParameters", "PlanetaryParameters", "planetary_parameters",
    "reference_parameters", "with_parameter", "pack_parameters", "planetary_rhs",
    "planetary_jacobian", "switch_phases", "static_state", "mesh_quantities",
    "mechanical_energy", "friction_power", "linear_matrices", "natural_frequencies",
    "ForcedSystem", "planetary_system", "steady_response", "SteadyResponse", "spectrum",
    "Spectrum", "detect_period", "zero_one_test", "classify_motion", "MotionClass",
    "impact_state", "ImpactState", "IMPACT_STATES", "bifurcation", "BifurcationResult",
    "PlanetarySweep", "IndexSweep", "SweepSettings", "run_dynamics",
    "periodic_orbit", "PeriodicOrbit", "monodromy", "floquet_stability", "continue_orbits",
    "Branch", "SpecialPoint", "ContinuationSettings", "up_down_sweep", "UpDownResult",
    "HysteresisInterval", "operating_map", "OperatingMap", "PlanetaryOperatingFactory",
    "MOTION_TYPES",
]


def run_dynamics(*args, **kwargs):
    """See :func:`planetherm.dynamics.cli_support.run_dynamics`."""
    from .cli_support import run_dynamics as _run

    return _run(*args, **kwargs)

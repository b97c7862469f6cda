"""planetherm — thermal–structural–dynamic analysis of planetary spur-gear sets.

Layers (data flows one way): :mod:`planetherm.geometry` → :mod:`planetherm.analytic` and
:mod:`planetherm.fem` → :mod:`planetherm.dynamics` → :mod:`planetherm.validation` → CLI.
SI units inside, kelvin for temperatures.
"""
from planetherm._version import __version__
from planetherm.errors import InputError
from planetherm.case import Case, Lubricant, Material, OperatingPoint, Sweeps, load_case

__all__ = ["InputError", "Case", "Lubricant", "Material", "OperatingPoint", "Sweeps", "load_case",
           "__version__"]

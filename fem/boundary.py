"""Boundary-condition and end-face descriptions for the plane FE models.

Every condition names a boundary of the mesh (``mesh.boundaries``: name ->
facet indices).  Coefficients are either constants or callables of position
``x`` with shape ``(2, N)`` (metres) returning an array of shape ``(N,)``.

Sign conventions (outward normal ``n``):

* :class:`HeatFlux` -- heat *entering* the body, ``k dT/dn = q`` [W/m^2].
* :class:`Convection` -- heat *leaving* the body, ``-k dT/dn = h (T - T_inf)``.
* Several natural conditions on one boundary add up.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Union

import numpy as np

Coefficient = Union[float, Callable[[np.ndarray], np.ndarray]]

__all__ = [
    "Coefficient",
    "HeatFlux",
    "Convection",
    "FixedTemperature",
    "EndFaces",
    "FixedDisplacement",
    "boundary_facets",
]


def _check_coefficient(owner: str, field: str, value, minimum=None, strict=False):
    if callable(value):
        return
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(
            f"{owner}.{field} must be a number or a callable of x (2, N); "
            f"got {value!r}") from None
    if not np.isfinite(v):
        raise ValueError(f"{owner}.{field} = {v} is not finite")
    if minimum is not None and (v < minimum or (strict and v == minimum)):
        rel = ">" if strict else ">="
        raise ValueError(f"{owner}.{field} = {v} out of range: must be {rel} {minimum}")


@dataclass(frozen=True)
class HeatFlux:
    """Prescribed heat flux into the body through a named boundary.

    Neumann condition ``k dT/dn = q`` (outward normal), e.g. the
    time-averaged frictional flank flux of model.md §3.

    Parameters
    ----------
    boundary : str
        Name in ``mesh.boundaries``.
    q : float or callable
        Flux density entering the body [W/m^2]; callable of ``x`` (2, N) [m].
    """

    boundary: str
    q: Coefficient

    def __post_init__(self):
        _check_coefficient("HeatFlux", "q", self.q)


@dataclass(frozen=True)
class Convection:
    """Newton cooling through a named boundary (Robin condition).

    ``-k dT/dn = h (T - t_inf)``; model.md §4 gives the flank coefficient.

    Parameters
    ----------
    boundary : str
        Name in ``mesh.boundaries``.
    h : float or callable
        Heat-transfer coefficient [W/(m^2 K)], >= 0; callable of ``x`` (2, N).
    t_inf : float or callable
        Fluid (far-field) temperature [K], > 0; callable of ``x`` (2, N).
    """

    boundary: str
    h: Coefficient
    t_inf: Coefficient

    def __post_init__(self):
        _check_coefficient("Convection", "h", self.h, minimum=0.0)
        _check_coefficient("Convection", "t_inf", self.t_inf, minimum=0.0, strict=True)


@dataclass(frozen=True)
class FixedTemperature:
    """Dirichlet condition ``T = value`` [K] on a named boundary.

    ``value`` is a constant or a callable of the dof locations ``x`` (2, N).
    """

    boundary: str
    value: Coefficient

    def __post_init__(self):
        _check_coefficient("FixedTemperature", "value", self.value, minimum=0.0, strict=True)


@dataclass(frozen=True)
class EndFaces:
    """Convection from the two end faces of a gear of face width ``b``.

    In the plane model the end faces become the volumetric sink
    ``2 h_face(x) (T - t_inf) / b`` [W/m^3] (model.md §4; fin approximation,
    temperature uniform across the face width).

    Parameters
    ----------
    face_width_m : float
        Face width ``b`` [m], > 0.
    h : float or callable
        End-face heat-transfer coefficient [W/(m^2 K)], >= 0; callable of
        ``x`` (2, N), e.g. the Dorfman disc correlation as a function of
        radius.
    t_inf : float or callable
        Fluid temperature [K], > 0.
    """

    face_width_m: float
    h: Coefficient
    t_inf: Coefficient

    def __post_init__(self):
        _check_coefficient("EndFaces", "face_width_m", self.face_width_m, minimum=0.0, strict=True)
        if callable(self.face_width_m):
            raise TypeError("EndFaces.face_width_m must be a number [m]")
        _check_coefficient("EndFaces", "h", self.h, minimum=0.0)
        _check_coefficient("EndFaces", "t_inf", self.t_inf, minimum=0.0, strict=True)


@dataclass(frozen=True)
class FixedDisplacement:
    """Dirichlet condition on displacement components of a named boundary.

    Parameters
    ----------
    boundary : str
        Name in ``mesh.boundaries``.
    ux, uy : float, callable or None
        Prescribed Cartesian components [m]; ``None`` leaves the component
        free (e.g. ``FixedDisplacement("symmetry_x", ux=0.0, uy=None)``).
        Callables take the dof locations ``x`` (2, N), (3, N) on a 3D mesh.
    uz : float, callable or None
        Axial component [m], used on 3D meshes only (the default clamps all
        three components: the "fixed support" mounting model).
    """

    boundary: str
    ux: Optional[Coefficient] = 0.0
    uy: Optional[Coefficient] = 0.0
    uz: Optional[Coefficient] = 0.0

    def __post_init__(self):
        for name in ("ux", "uy", "uz"):
            value = getattr(self, name)
            if value is not None:
                _check_coefficient("FixedDisplacement", name, value)
        if self.ux is None and self.uy is None:
            if self.uz is None:
                raise ValueError(
                    f"FixedDisplacement({self.boundary!r}): ux, uy and uz are all None; "
                    "fix at least one component")


def boundary_facets(mesh, name: str) -> np.ndarray:
    """Facet indices of boundary ``name``; error lists the available names."""
    boundaries = mesh.boundaries or {}
    if not isinstance(name, str) or name not in boundaries:
        available = sorted(boundaries)
        raise KeyError(
            f"unknown boundary {name!r}; the mesh has boundaries {available}")
    facets = np.asarray(boundaries[name])
    if facets.size == 0:
        raise ValueError(f"boundary {name!r} has no facets")
    return facets

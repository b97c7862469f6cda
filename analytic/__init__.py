"""planetherm.analytic — closed-form and semi-analytic models of the planetary gear set.

Kinematics (:mod:`.kinematics`), Hertz contact and load sharing (:mod:`.hertz`), oil viscosity
(:mod:`.lubricant`), friction (:mod:`.friction`), frictional heat (:mod:`.heat_flux`,
:mod:`.contact`), convection (:mod:`.convection`), flash temperature (:mod:`.flash`), thermal
deformation (:mod:`.deformation`), backlash (:mod:`.backlash`), mesh stiffness
(:mod:`.tooth_compliance`, :mod:`.stiffness`, :mod:`.iso6336`), thermal/coupled stiffness
(:mod:`.coupling`), LOA profiles (:mod:`.profiles`) and their CSV/PNG output (:mod:`.report`,
the only module that writes files; matplotlib imported lazily). Sources: docs/model.md §1–8.
Does not import :mod:`planetherm.fem`; temperatures come in as numbers, callables or samples.
"""
from .backlash import BacklashChange, backlash_change, external_backlash, internal_backlash, linearised_backlash_change
from .contact import (MeshContactState, case_materials, flank_heat_fluxes, mean_friction_power_w,
                      mesh_contact_state, mesh_normal_force_n, meshes_per_revolution)
from .convection import (FluidProperties, air_properties, body_spin_rad_per_s, case_end_face_htc, case_flank_htc,
                         disc_htc_laminar, disc_htc_turbulent, disc_transition_radius_m, end_face_htc,
                         flank_htc, fluid_properties, medium_properties, mist_properties, oil_properties)
from .coupling import (CoupledMeshStiffness, coupled_mesh_stiffness, coupled_stiffness, thermal_displacement,
                       thermal_stiffness)
from .deformation import (ToothThermalDeformation, annulus_radial_displacement, flank_normal_displacement,
                          temperature_profile, tooth_thermal_deformation)
from .flash import FlashTemperature, contact_temperature, flash_temperature, mesh_flash_temperature, peclet_number
from .friction import benedict_kelley_friction, friction_coefficient, iso_ts_6336_20_friction
from .heat_flux import FlankHeatFlux, blok_partition, local_heat_flux, thermal_effusivity, time_averaged_flank_flux
from .hertz import HertzContact, effective_modulus, hertz_line_contact, load_share, reduced_radius, youngs_modulus_at_temperature
from .iso6336 import IsoMeshStiffness, iso_gearset_stiffness, iso_mesh_stiffness, theoretical_single_stiffness
from .kinematics import CarrierFrameSpeeds, ContactSpeeds, carrier_frame_speeds, contact_speeds, mesh_contact_speeds, mesh_frequency_hz
from .lubricant import dynamic_viscosity, kinematic_viscosity, vogel_constants, vogel_viscosity, walther_constants, walther_viscosity
from .profiles import AnalyticProfiles, MeshProfiles, analytic_profiles
from .stiffness import MeshStiffnessCycle, PairStiffness, mesh_stiffness_cycle, pair_stiffness, pair_stiffness_function
from .transmission_error import ThermalTransmissionError, static_load_sharing, thermal_transmission_error
from .tooth_compliance import ToothCompliance, fillet_foundation_compliance, sainsot_polynomials, tooth_compliance, tooth_model


def write_analytic_profiles(case, speed_rpm=None, torque_n_m=None, outdir=".", **options):
    """CSV + PNG of the LOA profiles of both meshes; see :func:`planetherm.analytic.report.write_analytic_profiles`."""
    from .report import write_analytic_profiles as _write

    return _write(case, speed_rpm, torque_n_m, outdir, **options)


import types as _types

__all__ = [_n for _n, _v in dict(globals()).items()
           if not _n.startswith("_") and not isinstance(_v, _types.ModuleType)]

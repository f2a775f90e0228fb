"""The peer: a cantilevered blade in pybmodes (the bench extra), flap and edge bending only.

Torsion and axial stiffness are made very stiff and the rotary inertias negligible, so the
lowest modes are the bending ones pretwist computes; pybmodes meshes uniformly.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


def cantilever_solver(
    span: np.ndarray, twist_deg: np.ndarray, mass: np.ndarray, flap: np.ndarray, edge: np.ndarray,
    length: float, elements: int, count: int, axial: np.ndarray | None = None,
    rpm: float = 0.0, hub_radius: float = 0.0, precone_deg: float = 0.0,
) -> Callable[[], np.ndarray] | None:  # fmt: skip
    """A function returning the ``count`` lowest Λ = ω L² √(ρA(0)/EI(0)) of the SI blade given at the
    stations ``span`` (fractions of ``length``), on ``elements`` elements; None without pybmodes.
    Torsion is 1e4 times the larger bending stiffness, and the axial stiffness (``axial``) 1e6
    times that unless given.  ``rpm``, ``hub_radius`` (m) and ``precone_deg`` set the rotation."""
    try:
        from pybmodes.io.bmi import BMIFile, ScalingFactors, TipMassProps
        from pybmodes.io.sec_props import SectionProperties
        from pybmodes.models._pipeline import run_fem
    except ImportError:
        return None
    tiny = 1e-9 * np.ones_like(span)
    big = 1e4 * np.maximum(flap, edge)
    axial = 1e6 * big if axial is None else axial
    sp = SectionProperties(
        title="blade", n_secs=span.size, span_loc=span, str_tw=twist_deg, tw_iner=twist_deg, mass_den=mass,
        flp_iner=tiny, edge_iner=tiny, flp_stff=flap, edge_stff=edge, tor_stff=big, axial_stff=axial,
        cg_offst=0 * span, sc_offst=0 * span, tc_offst=0 * span,
    )  # fmt: skip
    bmi = BMIFile(
        title="blade", echo=False, beam_type=1, rot_rpm=rpm, rpm_mult=1.0, radius=length + hub_radius,
        hub_rad=hub_radius, precone=precone_deg, bl_thp=0.0, hub_conn=1, n_modes_print=count, tab_delim=False,
        mid_node_tw=False,
        tip_mass=TipMassProps(0, 0, 0, 0, 0, 0, 0, 0, 0), id_mat=1, sec_props_file="",
        scaling=ScalingFactors(), n_elements=elements, el_loc=np.linspace(0.0, 1.0, elements + 1),
    )  # fmt: skip
    scale = length**2 * math.sqrt(mass[0] / flap[0])

    def solve() -> np.ndarray:
        result = run_fem(bmi, n_modes=count + 4, sp=sp)
        return np.sort(2 * math.pi * np.asarray(result.frequencies) * scale)[:count]

    return solve

"""pretwist: exact dynamics of pretwisted, nonuniform beams with time-dependent
elastic boundary conditions (S. M. Lin, AIAA J.).

The public names, in the order the data flows: the beam and its ends, then
statics (integral functions, shifting functions, stiffness matrix), modes
(natural frequencies and mode shapes), the transient response, the steady
harmonic response, and boundary vibration control.
"""

# first: Ctrl-C while the command line imports the rest ends in one line, not a traceback
from . import _startup  # noqa: F401
from .errors import (
    ConvergenceError,
    ExpressionError,
    InvalidInputError,
    PretwistError,
    ResonanceError,
    StaticallySingularError,
)
from .model.beam import Beam, Section
from .model.coupling import CoupledSection
from .model.ends import QUANTITY_NAMES, STATE_NAMES, Ends, Plane, Restraint
from .model.excitation import Excitation, HarmonicLoads, HarmonicPoint, InitialConditions, PointLoad
from .model.expressions import Expression, parse_expression
from .model.laws import Interpolation, Law, LawKind, as_law
from .model.timefunctions import SpaceTimeFunction, TimeFunction
from .responses.campbell import Campbell, campbell_diagram
from .responses.control import Control, control, search_controls
from .responses.harmonic import HarmonicResponse, frequency_response, harmonic_response
from .responses.problems import HarmonicProblem, ModalProblem, TransientProblem
from .responses.transient import ResponseFields, Transient, transient_response
from .solvers.frequencies import (
    MAX_MODES,
    EigenSolver,
    GalerkinSolver,
    Modes,
    ModeShapes,
    TransferSolver,
    natural_frequencies,
)
from .solvers.identification import flap_fractions, mode_labels
from .solvers.statics import (
    SYMMETRIC_DOFS,
    GeneralShiftingFunctions,
    IntegralFunctions,
    ShiftingFunctions,
    ShiftingValues,
    StiffnessMatrix,
    integral_functions,
    shifting_functions,
    stiffness_matrix,
)
from .units import Scaling

#: Names of the upper layers, imported on first use: name -> module.
_LAZY = {
    "read_blade_file": ".io.elastodyn",
    "read_main_file": ".io.elastodyn",
    "blade_beam": ".io.elastodyn",
    "read_bmodes": ".io.bmodes",
    "bmodes_beam": ".io.bmodes",
    "elastodyn_polynomials": ".io.polynomials",
    "load_problem": ".io.problem_file",
    "parse_problem": ".io.problem_file",
    "run_sweep": ".sweep",
    "SweepJob": ".sweep",
    "parse_sweep": ".sweep",
    "build_report": ".report.document",
    "EVIDENCE": ".report.evidence",
}

__all__ = [
    "Beam",
    "Section",
    "CoupledSection",
    "Ends",
    "Plane",
    "Restraint",
    "QUANTITY_NAMES",
    "STATE_NAMES",
    "Interpolation",
    "Law",
    "LawKind",
    "as_law",
    "Expression",
    "parse_expression",
    "IntegralFunctions",
    "GeneralShiftingFunctions",
    "ShiftingFunctions",
    "ShiftingValues",
    "StiffnessMatrix",
    "SYMMETRIC_DOFS",
    "integral_functions",
    "shifting_functions",
    "stiffness_matrix",
    "Modes",
    "ModeShapes",
    "EigenSolver",
    "GalerkinSolver",
    "HarmonicProblem",
    "ModalProblem",
    "TransientProblem",
    "TransferSolver",
    "MAX_MODES",
    "natural_frequencies",
    "Excitation",
    "PointLoad",
    "InitialConditions",
    "TimeFunction",
    "SpaceTimeFunction",
    "Transient",
    "ResponseFields",
    "transient_response",
    "HarmonicLoads",
    "HarmonicPoint",
    "HarmonicResponse",
    "harmonic_response",
    "frequency_response",
    "Control",
    "control",
    "search_controls",
    "PretwistError",
    "InvalidInputError",
    "ExpressionError",
    "StaticallySingularError",
    "ResonanceError",
    "ConvergenceError",
    "Scaling",
    "Campbell",
    "campbell_diagram",
    "flap_fractions",
    "mode_labels",
    *sorted(_LAZY),
]

__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """The names of the upper layers (files, sweeps, the report), imported when first used, so that
    ``import pretwist`` stays the solver's cost alone (see benchmarks/import_time.py)."""
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pretwist' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))

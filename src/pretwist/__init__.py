"""pretwist: exact dynamics of pretwisted, nonuniform beams with time-dependent
elastic boundary conditions (S. M. Lin, AIAA J.).

The public names, in the order the data flows: the beam and its ends, then
statics (integral functions, shifting functions, stiffness matrix), modes
(natural frequencies and mode shapes), the transient response, the steady
harmonic response, and boundary vibration control.
"""

# first: Ctrl-C while the command line imports the rest ends in one line, not a traceback
from . import _startup  # noqa: F401
from .beam import Beam, Section
from .control import Control, control, search_controls
from .ends import QUANTITY_NAMES, STATE_NAMES, Ends, Plane, Restraint
from .errors import (
    ConvergenceError,
    ExpressionError,
    InvalidInputError,
    PretwistError,
    ResonanceError,
    StaticallySingularError,
)
from .excitation import Excitation, HarmonicLoads, HarmonicPoint, InitialConditions, PointLoad
from .expressions import Expression, parse_expression
from .harmonic import HarmonicResponse, frequency_response, harmonic_response
from .laws import Interpolation, Law, LawKind, as_law
from .modes import MAX_MODES, EigenSolver, GalerkinSolver, Modes, ModeShapes, TransferSolver, natural_frequencies
from .problems import HarmonicProblem, ModalProblem, TransientProblem
from .response import ResponseFields, Transient, transient_response
from .statics import (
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
from .timefunctions import SpaceTimeFunction, TimeFunction

__all__ = [
    "Beam",
    "Section",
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
]

__version__ = "0.1.0"

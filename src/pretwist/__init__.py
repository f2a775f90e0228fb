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
from .model.ends import QUANTITY_NAMES, STATE_NAMES, Ends, Plane, Restraint
from .model.excitation import Excitation, HarmonicLoads, HarmonicPoint, InitialConditions, PointLoad
from .model.expressions import Expression, parse_expression
from .model.laws import Interpolation, Law, LawKind, as_law
from .model.timefunctions import SpaceTimeFunction, TimeFunction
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

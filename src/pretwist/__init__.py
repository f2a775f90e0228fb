"""pretwist: exact dynamics of pretwisted, nonuniform beams with time-dependent
elastic boundary conditions (S. M. Lin, AIAA J.).

The public names, in the order the data flows: the beam and its ends, then
statics (integral functions, shifting functions, stiffness matrix), then
modes (natural frequencies and mode shapes).
"""

from .beam import Beam, Section
from .ends import QUANTITY_NAMES, STATE_NAMES, Ends, Plane, Restraint
from .errors import (
    ConvergenceError,
    ExpressionError,
    InvalidInputError,
    PretwistError,
    ResonanceError,
    StaticallySingularError,
)
from .expressions import Expression, parse_expression
from .laws import Law, LawKind, as_law
from .modes import MAX_MODES, EigenSolver, Modes, ModeShapes, natural_frequencies
from .statics import (
    SYMMETRIC_DOFS,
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
    "Law",
    "LawKind",
    "as_law",
    "Expression",
    "parse_expression",
    "IntegralFunctions",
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
    "MAX_MODES",
    "natural_frequencies",
    "PretwistError",
    "InvalidInputError",
    "ExpressionError",
    "StaticallySingularError",
    "ResonanceError",
    "ConvergenceError",
]

__version__ = "0.1.0"

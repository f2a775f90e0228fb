"""Expression strings as data: a whitelisted parser and a closure compiler.

Problem files describe laws such as ``"100*(1 - 0.1*xi)**3"`` or
``"0.01*tau**2"``.  The text is parsed with :func:`ast.parse` and every node
is checked against a whitelist: numbers, the variables allowed for the field
(``xi`` and/or ``tau``), the constants ``pi`` and ``e``, the operators
``+ - * / **``, parentheses, and the functions in :data:`FUNCTIONS`.  The
checked tree is then turned into nested Python closures over numpy
functions.  The text is never passed to ``eval``, ``exec`` or ``sympify``.

Each compiled :class:`Expression` also knows its exact derivative with
respect to any of its variables (symbolic differentiation of the checked
tree), which the transient solution needs for d²F̄/dτ² (Eq. 28).
"""

from __future__ import annotations

import ast
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..errors import ExpressionError

__all__ = ["Expression", "parse_expression", "FUNCTIONS"]

FloatArray = NDArray[np.float64]

#: The elementary functions an expression may call, by name.
FUNCTIONS: Mapping[str, Callable[[FloatArray], FloatArray]] = {
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "arcsin": np.arcsin,
    "arccos": np.arccos,
    "arctan": np.arctan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan": np.arctan,
    "sinh": np.sinh,
    "cosh": np.cosh,
    "tanh": np.tanh,
    "exp": np.exp,
    "log": np.log,
    "sqrt": np.sqrt,
    "abs": np.abs,
}
_CONSTANTS = {"pi": float(np.pi), "e": float(np.e)}
_MAX_LENGTH = 2000
_MAX_NODES = 500


# --- the checked tree ----------------------------------------------------------------------
# A small immutable algebra; every node evaluates on arrays and differentiates itself.


class _Node:
    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        raise NotImplementedError

    def derivative(self, var: str) -> _Node:
        raise NotImplementedError

    def variables(self) -> frozenset[str]:
        raise NotImplementedError


@dataclass(frozen=True)
class _Num(_Node):
    value: float

    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        return np.asarray(self.value, dtype=float)

    def derivative(self, var: str) -> _Node:
        return _ZERO

    def variables(self) -> frozenset[str]:
        return frozenset()


_ZERO = _Num(0.0)
_ONE = _Num(1.0)


@dataclass(frozen=True)
class _Var(_Node):
    name: str

    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        return env[self.name]

    def derivative(self, var: str) -> _Node:
        return _ONE if var == self.name else _ZERO

    def variables(self) -> frozenset[str]:
        return frozenset({self.name})


@dataclass(frozen=True)
class _Bin(_Node):
    op: str
    left: _Node
    right: _Node

    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        a, b = self.left(env), self.right(env)
        if self.op == "+":
            return a + b
        if self.op == "-":
            return a - b
        if self.op == "*":
            return a * b
        if self.op == "/":
            return a / b
        return np.power(a, b)

    def derivative(self, var: str) -> _Node:
        a, b = self.left, self.right
        da, db = a.derivative(var), b.derivative(var)
        if self.op in "+-":
            return _simplify(_Bin(self.op, da, db))
        if self.op == "*":
            return _simplify(_Bin("+", _mul(da, b), _mul(a, db)))
        if self.op == "/":
            num = _simplify(_Bin("-", _mul(da, b), _mul(a, db)))
            return _simplify(_Bin("/", num, _Bin("**", b, _Num(2.0))))
        # power: d(a**b) = b*a**(b-1)*da + a**b*log(a)*db
        if var not in b.variables():
            exponent = _simplify(_Bin("-", b, _ONE))
            return _mul(_mul(b, _simplify(_Bin("**", a, exponent))), da)
        return _simplify(
            _Bin(
                "+",
                _mul(_mul(b, _Bin("**", a, _Bin("-", b, _ONE))), da),
                _mul(_mul(self, _Call("log", a)), db),
            )
        )

    def variables(self) -> frozenset[str]:
        return self.left.variables() | self.right.variables()


@dataclass(frozen=True)
class _Neg(_Node):
    operand: _Node

    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        return -self.operand(env)

    def derivative(self, var: str) -> _Node:
        inner = self.operand.derivative(var)
        return _ZERO if inner == _ZERO else _Neg(inner)

    def variables(self) -> frozenset[str]:
        return self.operand.variables()


@dataclass(frozen=True)
class _Call(_Node):
    name: str
    arg: _Node

    def __call__(self, env: Mapping[str, FloatArray]) -> FloatArray:
        return _ALL_FUNCTIONS[self.name](self.arg(env))

    def derivative(self, var: str) -> _Node:
        u = self.arg
        du = u.derivative(var)
        if du == _ZERO:
            return _ZERO
        return _mul(_outer_derivative(self.name, u), du)

    def variables(self) -> frozenset[str]:
        return self.arg.variables()


def _outer_derivative(name: str, u: _Node) -> _Node:
    """d f(u) / du for each whitelisted f, as a tree in u."""
    two = _Num(2.0)
    one_minus_u2 = _Bin("-", _ONE, _Bin("**", u, two))
    table: dict[str, _Node] = {
        "sin": _Call("cos", u),
        "cos": _Neg(_Call("sin", u)),
        "tan": _Bin("+", _ONE, _Bin("**", _Call("tan", u), two)),
        "arcsin": _Bin("/", _ONE, _Call("sqrt", one_minus_u2)),
        "arccos": _Neg(_Bin("/", _ONE, _Call("sqrt", one_minus_u2))),
        "arctan": _Bin("/", _ONE, _Bin("+", _ONE, _Bin("**", u, two))),
        "sinh": _Call("cosh", u),
        "cosh": _Call("sinh", u),
        "tanh": _Bin("-", _ONE, _Bin("**", _Call("tanh", u), two)),
        "exp": _Call("exp", u),
        "log": _Bin("/", _ONE, u),
        "sqrt": _Bin("/", _Num(0.5), _Call("sqrt", u)),
        "abs": _Call("_sign", u),
    }
    table["asin"], table["acos"], table["atan"] = table["arcsin"], table["arccos"], table["arctan"]
    return table[name]


def _mul(a: _Node, b: _Node) -> _Node:
    return _simplify(_Bin("*", a, b))


def _simplify(node: _Node) -> _Node:
    """Fold the zeros and ones that differentiation produces."""
    if not isinstance(node, _Bin):
        return node
    a, b, op = node.left, node.right, node.op
    if isinstance(a, _Num) and isinstance(b, _Num) and op != "**":
        return _Num(float(node({})))
    if op == "*":
        if _ZERO in (a, b):
            return _ZERO
        if a == _ONE:
            return b
        if b == _ONE:
            return a
    if op == "+":
        if a == _ZERO:
            return b
        if b == _ZERO:
            return a
    if op == "-":
        if b == _ZERO:
            return a
        if a == _ZERO:
            return _Neg(b)
    if op == "/" and a == _ZERO:
        return _ZERO
    if op == "**" and b == _ONE:
        return a
    if op == "**" and b == _ZERO:
        return _ONE
    return node


# "_sign" only arises as the derivative of abs; users cannot name it.
_ALL_FUNCTIONS: Mapping[str, Callable[[FloatArray], FloatArray]] = {**FUNCTIONS, "_sign": np.sign}


# --- parsing -------------------------------------------------------------------------------

_BINOPS: dict[type[ast.operator], str] = {
    ast.Add: "+",
    ast.Sub: "-",
    ast.Mult: "*",
    ast.Div: "/",
    ast.Pow: "**",
}


def _convert(node: ast.AST, allowed: frozenset[str], field_name: str, text: str) -> _Node:
    def reject(what: str) -> ExpressionError:
        names = ", ".join(sorted(allowed | set(_CONSTANTS)))
        return ExpressionError(
            field_name,
            text,
            f"{what}; an expression may use numbers, the names {names}, "
            f"+ - * / ** and parentheses, and the functions {', '.join(sorted(FUNCTIONS))}",
        )

    if isinstance(node, ast.Expression):
        return _convert(node.body, allowed, field_name, text)
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, int | float):
            raise reject(f"the literal {node.value!r} is not a real number")
        return _Num(float(node.value))
    if isinstance(node, ast.Name):
        if node.id in allowed:
            return _Var(node.id)
        if node.id in _CONSTANTS:
            return _Num(_CONSTANTS[node.id])
        raise reject(f"unknown name {node.id!r}")
    if isinstance(node, ast.BinOp):
        op = _BINOPS.get(type(node.op))
        if op is None:
            raise reject(f"the operator {type(node.op).__name__} is not allowed")
        left = _convert(node.left, allowed, field_name, text)
        right = _convert(node.right, allowed, field_name, text)
        return _Bin(op, left, right)
    if isinstance(node, ast.UnaryOp):
        operand = _convert(node.operand, allowed, field_name, text)
        if isinstance(node.op, ast.USub):
            return _Num(-operand.value) if isinstance(operand, _Num) else _Neg(operand)
        if isinstance(node.op, ast.UAdd):
            return operand
        raise reject(f"the operator {type(node.op).__name__} is not allowed")
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name):
            raise reject(f"only the listed functions may be called, not {ast.unparse(node.func)!r}")
        if node.func.id not in FUNCTIONS:
            raise reject(f"unknown function {node.func.id!r}")
        if node.keywords or len(node.args) != 1:
            raise reject(f"{node.func.id} takes exactly one positional argument")
        return _Call(node.func.id, _convert(node.args[0], allowed, field_name, text))
    raise reject(f"the construct {type(node).__name__} is not allowed")


@dataclass(frozen=True)
class Expression:
    """A parsed, whitelisted expression in the variables ``variables``.

    Call it with keyword arrays, e.g. ``expr(xi=np.linspace(0, 1, 5))``;
    the result broadcasts against every argument.

    Examples
    --------
    >>> f = parse_expression("100*(1 - 0.1*xi)**3", variables=("xi",))
    >>> float(f(xi=np.array(1.0)))
    72.9...
    >>> round(float(f.derivative("xi")(xi=np.array(0.0))), 12)
    -30.0
    """

    text: str
    variables: tuple[str, ...]
    _tree: _Node = field(repr=False, compare=False)

    def __call__(self, **values: FloatArray | float) -> FloatArray:
        env = {name: np.asarray(values[name], dtype=float) for name in self.variables}
        shape = np.broadcast_shapes(*(v.shape for v in env.values())) if env else ()
        with np.errstate(all="ignore"):
            result = self._tree(env)
        return np.broadcast_to(np.asarray(result, dtype=float), shape).copy()

    def derivative(self, variable: str) -> Expression:
        """The exact derivative with respect to ``variable``, as a new expression."""
        return Expression(f"d({self.text})/d{variable}", self.variables, self._tree.derivative(variable))

    @property
    def is_constant(self) -> bool:
        """True when the expression depends on none of its variables."""
        return not self._tree.variables()


def parse_expression(text: str, *, variables: tuple[str, ...] = ("xi",), field: str = "expression") -> Expression:
    """Parse ``text`` against the whitelist, or raise :class:`ExpressionError` naming ``field``.

    Parameters
    ----------
    text
        The expression.
    variables
        The names it may use besides the constants ``pi`` and ``e``.
    field
        Named in the error if the text is refused.

    Returns
    -------
    Expression
        The checked, compiled expression, with exact derivatives.

    Examples
    --------
    >>> f = parse_expression("1 - 0.1*xi")
    >>> f(xi=np.array([0.0, 1.0])), f.derivative("xi")(xi=np.array([0.5]))
    (array([1. , 0.9]), array([-0.1]))
    """
    if not isinstance(text, str):
        raise ExpressionError(field, text, "an expression must be a string")
    if len(text) > _MAX_LENGTH:
        raise ExpressionError(field, text, f"an expression may have at most {_MAX_LENGTH} characters")
    if not text.strip():
        raise ExpressionError(field, text, "an expression may not be empty")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except (SyntaxError, ValueError) as exc:
        reason = exc.msg if isinstance(exc, SyntaxError) else str(exc)
        raise ExpressionError(field, text, f"not a valid expression ({reason})") from None
    if sum(1 for _ in ast.walk(tree)) > _MAX_NODES:
        raise ExpressionError(field, text, f"an expression may have at most {_MAX_NODES} terms")
    allowed = frozenset(variables)
    return Expression(text, tuple(variables), _convert(tree, allowed, field, text))

import numpy as np
import pytest

from pretwist import ExpressionError, parse_expression


def test_evaluates_with_constants_and_functions():
    f = parse_expression("2*pi*sin(xi)**2 + e**xi - sqrt(abs(-4))", variables=("xi",))
    x = np.linspace(0, 1, 7)
    np.testing.assert_allclose(f(xi=x), 2 * np.pi * np.sin(x) ** 2 + np.e**x - 2, rtol=1e-15)


@pytest.mark.parametrize(
    "text",
    [
        "0.01*tau**2",
        "sin(3*tau)*exp(-0.2*tau)",
        "tau**3/(1 + tau**2)",
        "cosh(tau) - log(1 + tau) + arctan(tau)",
        "sqrt(1 + tau)**1.5 - tanh(2*tau)",
        "2**tau",
    ],
)
def test_derivatives_are_exact(text):
    f = parse_expression(text, variables=("tau",))
    t = np.linspace(0.1, 2.0, 9)
    d1, d2 = f.derivative("tau"), f.derivative("tau").derivative("tau")
    h = 1e-3
    # 4th-order central differences of the closed-form expression: error ~ h^4 f^(5)
    fd1 = (f(tau=t - 2 * h) - 8 * f(tau=t - h) + 8 * f(tau=t + h) - f(tau=t + 2 * h)) / (12 * h)
    fd2 = (-f(tau=t - 2 * h) + 16 * f(tau=t - h) - 30 * f(tau=t) + 16 * f(tau=t + h) - f(tau=t + 2 * h)) / (12 * h**2)
    np.testing.assert_allclose(d1(tau=t), fd1, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(d2(tau=t), fd2, rtol=1e-6, atol=1e-7)


def test_derivative_of_polynomial_is_exact():
    f = parse_expression("0.01*tau**2", variables=("tau",))
    assert float(f.derivative("tau").derivative("tau")(tau=np.array(3.7))) == pytest.approx(0.02, abs=1e-17)


@pytest.mark.parametrize(
    "text, why",
    [
        ("__import__('os').system('echo hacked')", "only the listed functions"),
        ("().__class__.__bases__[0]", "not allowed"),
        ("xi.real", "not allowed"),
        ("(lambda: 1)()", "only the listed functions"),
        ("np.sin(xi)", "only the listed functions"),
        ("open('/etc/passwd')", "unknown function"),
        ("eval('1')", "unknown function"),
        ("'abc'", "not a real number"),
        ("[1, 2]", "not allowed"),
        ("xi if xi else 1", "not allowed"),
        ("xi // 2", "not allowed"),
        ("xi % 2", "not allowed"),
        ("xi < 2", "not allowed"),
        ("sin(xi, 2)", "exactly one"),
        ("sin(x=xi)", "exactly one"),
        ("tau + 1", "unknown name 'tau'"),
        ("True", "not a real number"),
        ("1j", "not a real number"),
        ("", "empty"),
        ("1 +", "not a valid expression"),
        ("x" * 3000, "at most"),
    ],
)
def test_rejects_everything_outside_the_whitelist(text, why):
    with pytest.raises(ExpressionError, match=why) as info:
        parse_expression(text, variables=("xi",), field="beam.B1")
    assert info.value.field == "beam.B1"
    assert str(info.value).startswith("beam.B1 = ")


def test_non_string_is_rejected():
    with pytest.raises(ExpressionError):
        parse_expression(3.0, variables=("xi",))  # type: ignore[arg-type]

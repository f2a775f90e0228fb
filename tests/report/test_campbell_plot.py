"""plot_campbell: the nP lines reach the modes, their crossings are found (closed form where the
interpolation is exact) and returned, none above the top speed, and the line labels do not overlap."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

from matplotlib.text import Text  # noqa: E402

import pretwist.report.plotting as plotting  # noqa: E402
from pretwist.report.plotting import CampbellCrossing, plot_campbell  # noqa: E402

RELATIVE = 1e-12


def _assert_crossings(found: list[CampbellCrossing], expected: list[tuple[str, int, float, float]]) -> None:
    assert [(c.label, c.n) for c in found] == [(label, n) for label, n, _, _ in expected]
    for c, (_, _, speed, frequency) in zip(found, expected, strict=True):
        assert c.speed == pytest.approx(speed, rel=RELATIVE, abs=0.0)
        assert c.frequency == pytest.approx(frequency, rel=RELATIVE, abs=0.0)


def _written(path) -> None:
    assert path.is_file() and path.stat().st_size > 10_000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_constant_modes_cross_np_at_60_f0_over_n_rpm_and_the_lines_reach_the_highest_mode(tmp_path) -> None:
    rpm = np.linspace(0.0, 12.1, 25)
    f0 = {"flap 1": 0.9, "edge 1": 1.7}
    hz = np.column_stack([np.full(rpm.size, f) for f in f0.values()])
    path = tmp_path / "campbell.png"
    found = plot_campbell(rpm, hz, list(f0), path, si=True, rated=12.1)
    # lines 1P..9P: 9P is the first whose frequency at 12.1 rpm (1.815 Hz) reaches 1.7 Hz
    lines = 9
    expected = [
        (label, n, 60.0 * f / n, f) for label, f in f0.items() for n in range(1, lines + 1) if 60.0 * f / n <= 12.1
    ]
    assert [(label, n) for label, n, _, _ in expected] == [("flap 1", n) for n in range(5, 10)] + [("edge 1", 9)]
    _assert_crossings(found, expected)
    assert all(isinstance(c, CampbellCrossing) and 0.0 < c.speed <= 12.1 for c in found)
    _written(path)


def test_a_linearly_rising_mode_crosses_where_a_plus_b_s_meets_n_s_over_60(tmp_path) -> None:
    """Linear interpolation of a linear difference is exact: s = a / (n/60 - b)."""
    a, b = 0.6, 0.01  # Hz, Hz per rpm
    rpm = np.linspace(0.0, 12.0, 17)
    found = plot_campbell(rpm, (a + b * rpm)[:, None], ["flap 1"], tmp_path / "rising.png", si=True)
    # without ``rated`` the top speed is the last one, 12 rpm; 0.72 Hz there is reached by 4P (0.8 Hz)
    expected = [("flap 1", n, a / (n / 60 - b), n * (a / (n / 60 - b)) / 60) for n in range(1, 5)]
    expected = [e for e in expected if 0.0 < e[2] <= 12.0]
    assert [n for _, n, _, _ in expected] == [4]
    _assert_crossings(found, expected)
    _written(tmp_path / "rising.png")


def test_nothing_is_reported_above_the_rated_speed_even_where_the_samples_go_on(tmp_path) -> None:
    rpm = np.linspace(0.0, 15.0, 31)
    hz = np.column_stack([np.full(rpm.size, 0.9), 0.5 + 0.02 * rpm])
    found = plot_campbell(rpm, hz, ["flap 1", "edge 1"], tmp_path / "rated.png", si=True, rated=10.0)
    assert found and all(0.0 < c.speed <= 10.0 for c in found)
    # 6P meets 0.9 Hz at exactly 9 rpm; 5P would at 10.8 rpm, 4P at 13.5 rpm: above rated, left out
    assert ("flap 1", 5) not in [(c.label, c.n) for c in found]
    # the lines run to the first nP reaching the highest frequency (0.9 Hz) at rated (10 rpm): 6P
    assert max(c.n for c in found) <= 6
    flap = [c for c in found if c.label == "flap 1"]
    _assert_crossings(flap, [("flap 1", 6, 9.0, 0.9)])
    # edge 1: 0.5 + 0.02 s = n s / 60, s = 0.5 / (n/60 - 0.02), from 5P (10 rpm) up to 6P
    edge = [c for c in found if c.label == "edge 1"]
    _assert_crossings(edge, [("edge 1", n, 0.5 / (n / 60 - 0.02), n * (0.5 / (n / 60 - 0.02)) / 60) for n in (5, 6)])
    _written(tmp_path / "rated.png")


def test_a_sample_on_a_crossing_is_reported_once_and_the_top_speed_itself_counts(tmp_path) -> None:
    """Dimensionless: speeds η, frequencies Λ, the line nP is Λ = nη."""
    eta = np.linspace(0.0, 2.0, 21)
    lam = np.column_stack([np.full(eta.size, 3.5), np.full(eta.size, 12.0)])
    found = plot_campbell(eta, lam, ["flap 1", "flap 2"], tmp_path / "eta.png", si=False)
    # 6P is the first line reaching 12 at η = 2; 12 = 6η exactly at the last sample, 3.5 = 5η at the sample 0.7
    expected = [("flap 1", n, 3.5 / n, 3.5) for n in range(2, 7)] + [("flap 2", 6, 2.0, 12.0)]
    _assert_crossings(found, expected)
    assert len({(c.label, c.n) for c in found}) == len(found)
    _written(tmp_path / "eta.png")


def _six_modes() -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Six curves like the NREL 5-MW blade's: 0.7 ... 8 Hz at rest, rising slightly to 12.1 rpm."""
    rpm = np.linspace(0.0, 12.1, 25)
    rest = np.array([0.7, 1.1, 2.0, 3.5, 5.0, 8.0])
    hz = rest * np.sqrt(1.0 + 0.02 * (rpm[:, None] / 12.1) ** 2 * (1.0 + 2.0 / rest))
    return rpm, hz, ["flap 1", "edge 1", "flap 2", "edge 2", "flap 3", "flap 4"]


def test_the_nrel_like_diagram_caps_the_lines_at_30p_adds_a_zoom_and_its_labels_do_not_overlap(
    tmp_path, monkeypatch
) -> None:
    figures = []
    save = plotting._save

    def recording(figure, path):
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        panels = []
        for ax in [*figure.axes, *(child for a in figure.axes for child in a.child_axes)]:
            boxes = [Text.get_window_extent(t, renderer) for t in ax.texts if re.fullmatch(r"\d+P", t.get_text())]
            panels.append((ax, [t.get_text() for t in ax.texts if re.fullmatch(r"\d+P", t.get_text())], boxes))
        figures.append((figure.get_size_inches().tolist(), len(figure.axes), panels))
        save(figure, path)

    monkeypatch.setattr(plotting, "_save", recording)
    rpm, hz, labels = _six_modes()
    path = tmp_path / "nrel.png"
    found = plot_campbell(rpm, hz, labels, path, si=True, rated=12.1)
    _written(path)
    ((size, count, panels),) = figures
    assert size == [7.5, 5.0] and count == 1  # the report's figure: one panel, the zoom an inset of it
    (main, main_labels, main_boxes), (_, zoom_labels, zoom_boxes) = panels
    assert main_labels == [f"{n}P" for n in range(1, 31)]  # 8.1 Hz would need 41P: capped at 30P
    assert zoom_labels == [f"{n}P" for n in range(1, 7)]
    for boxes in (main_boxes, zoom_boxes):
        assert not [(a, b) for a, b in itertools.combinations(boxes, 2) if a.overlaps(b)]
    assert {c.n for c in found} <= set(range(1, 31)) and all(0.0 < c.speed <= 12.1 for c in found)
    # every crossing lies on its line and on its mode's curve (interpolated)
    for c in found:
        column = labels.index(c.label)
        assert c.frequency == pytest.approx(c.n * c.speed / 60, rel=RELATIVE)
        assert c.frequency == pytest.approx(np.interp(c.speed, rpm, hz[:, column]), rel=1e-9)
    # and each mode crosses exactly the lines that pass its frequency before rated
    for column, label in enumerate(labels):
        lines = [n for n in range(1, 31) if n * 12.1 / 60 >= hz[-1, column]]
        assert [c.n for c in found if c.label == label] == lines


def test_the_cli_call_without_rated_still_works(tmp_path) -> None:
    rpm = np.linspace(0.0, 12.0, 5)
    found = plot_campbell(rpm, np.column_stack([0.7 + 0.001 * rpm**2, 1.1 + 0 * rpm]), ("flap 1", "edge 1"),
                          str(tmp_path / "cli.png"), si=True)  # fmt: skip
    assert isinstance(found, list) and all(c.speed <= 12.0 for c in found)
    _written(tmp_path / "cli.png")

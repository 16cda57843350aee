"""What the figures say: one-line titles, mathtext labels with units, a legend entry for every
kind of event marker and no duplicate legend entry, event text off the data area."""

from __future__ import annotations

import pytest

import sccli
from sccli.report import style
from sccli.report.figures_classify import plot_classify
from sccli.report.figures_track import plot_track
from tests.test_figures_track import tracked


@pytest.fixture
def captured(monkeypatch):
    """Every figure saved, kept open for inspection (and still written)."""
    figures = {}
    save = style.save_figure

    def keep(fig, path, fmt=None):
        figures[path.stem] = {
            "titles": [ax.get_title() for ax in fig.axes if ax.get_title()]
            + ([fig._suptitle.get_text()] if fig._suptitle else []),
            "ylabels": [ax.get_ylabel() for ax in fig.axes if ax.get_ylabel()],
            "xlabels": [ax.get_xlabel() for ax in fig.axes if ax.get_xlabel()],
            "legends": [[t.get_text() for t in leg.get_texts()]
                        for leg in [ax.get_legend() for ax in fig.axes] + fig.legends if leg],
            "texts": [(t.get_text(), getattr(t, "xy", None), getattr(t, "xycoords", None))
                      for ax in fig.axes for t in ax.texts],
        }  # fmt: skip
        return save(fig, path, fmt)

    monkeypatch.setattr(style, "save_figure", keep)
    return figures


def test_track_figures(tmp_path, captured):
    sc_, run = tracked("five_bar_paper")
    plot_track(sc_.mechanism, sc_.path, run, tmp_path)
    assert sorted(captured) == ["errors", "frames", "histories", "joint_curves"]
    for name, fig in captured.items():
        assert all("\n" not in t for t in fig["titles"]), name
        for entries in fig["legends"]:
            assert len(entries) == len(set(entries)), (name, entries)
    hist = captured["histories"]
    assert hist["ylabels"] == ["$s$ (m)", "$d_{ii}$ (m$^2$/rad)", r"$\theta_i$ (rad)",
                               r"$\dot\theta_i$ (rad/s)"]  # fmt: skip
    assert hist["legends"][0] == ["S1 (chain above the line)", "P (platform singularity)",
                                  "near-S2"]  # fmt: skip
    assert hist["legends"][1] == ["$d_{11}$", "$d_{22}$"]
    # the chain numbers sit above the top axes, outside the data
    above = [t for t in hist["texts"] if t[2] == ("data", "axes fraction")]
    assert [t[0] for t in above] == ["2", "1", "P", "near-S2", "P", "2", "1"]
    # a kind written above a line is written the same way in the legend (near-S2, not S2)
    kinds = {entry.split(" ")[0] for entry in hist["legends"][0]}
    assert {t[0] for t in above if not t[0].isdigit()} <= kinds
    assert all(t[1][1] == 1.0 for t in above)
    assert captured["errors"]["ylabels"] == [r"$|\eta_i|$ (m$^2$)"]
    assert captured["errors"]["legends"][0][:2] == [r"$|\eta_{1}|$", r"$|\eta_{2}|$"]
    frames = captured["frames"]["legends"][0]
    assert frames == ["path (visited part)", "start of the path",
                      "S1 (chain 2): t = 0.59, 7.36 s", "S1 (chain 1): t = 3.98, 10.74 s",
                      "P (chain 1, 2): t = 4.87, 6.13 s", "near-S2: t = 5.61 s"]  # fmt: skip
    assert captured["joint_curves"]["xlabels"] == [r"$\theta_1$ (deg)", r"$\psi_1$ (deg)"]


def test_classify_figures(tmp_path, captured):
    found = sccli.classify("five_bar_paper")
    sc_ = found.scenario
    plot_classify(sc_.mechanism, sc_.path, found.result, tmp_path)
    path = captured["classify_path"]
    assert path["legends"][0] == [r"$\det J_\theta = 0$", "path", "visited by the curve",
                                  "S1 (number beside it: chain)", "P (platform singularity)",
                                  "near-S2"]  # fmt: skip
    # four S1 events at two points of the closed curve: each point's chain written once
    assert sorted(t[0] for t in path["texts"] if t[0] in ("1", "2")) == ["1", "1", "2", "2"]
    measures = captured["classify_measures"]
    assert measures["legends"][0][-5:] == ["tol = 1e-06 (singular below)",
                                           "near_tol = 0.1 (near below)",
                                           "S1 (number beside it: chain)",
                                           "P (platform singularity)", "near-S2"]  # fmt: skip
    assert all("\n" not in t for t in path["titles"] + measures["titles"])


def test_titles_keep_the_path_only_when_it_fits():
    sc_ = sccli.load_scenario("five_bar_paper")
    assert style.title(sc_.mechanism, sc_.path, "errors") == (
        "errors: five_bar_paper, line through (0, -1.5) along (-0.7071, 0.7071)"
    )
    assert style.title(sc_.mechanism, sc_.path, "time histories (Fig. 7)") == (
        "time histories (Fig. 7): five_bar_paper"
    )


def test_close_labels_above_event_lines_take_a_second_row_and_the_title_clears_them():
    """The paper run's P, near-S2, P lines are 0.5 s apart: their texts would overlap in one
    row. Each row keeps its texts apart (at the estimated width of 0.6 em per character), lone
    labels stay in the first row, and the title is padded above the highest row."""
    from sccli.report.figures_track import LABEL_SIZE, _levels, title_pad

    fig, axes = style.new_figure(1, 1, size=(8.0, 3.0))
    ax = axes[0, 0]
    ax.plot([0.0, 14.0], [0.0, 1.0])
    labels = [
        (0.59, "2"),
        (3.98, "1"),
        (4.87, "P"),
        (5.61, "near-S2"),
        (6.13, "P"),
        (7.36, "2"),
        (10.0, "near-P"),
        (10.2, "near-S2"),
        (10.4, "near-S3"),
    ]  # three close together
    levels = _levels(ax, labels)
    width_pt = ax.get_position().width * fig.get_figwidth() * 72
    per_pt = 14.0 / width_pt
    for row in range(3):
        spans = [(t - 0.3 * len(x) * LABEL_SIZE * per_pt, t + 0.3 * len(x) * LABEL_SIZE * per_pt)
                 for (t, x), lv in zip(labels, levels, strict=True) if lv == row]  # fmt: skip
        assert all(a[1] < b[0] for a, b in zip(spans, spans[1:], strict=False)), (row, spans)
    assert levels[:2] == [0, 0] and levels[5] == 0 and levels[6:] == [0, 1, 2]
    assert title_pad(ax) == 12.0  # nothing drawn yet
    for (t, text), level in zip(labels, levels, strict=True):
        ax.annotate(text, (t, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(0, 2 + 9 * level), textcoords="offset points")  # fmt: skip
    assert title_pad(ax) >= 2 + 2 * 9 + LABEL_SIZE
    style.pyplot().close(fig)

"""``scp animate`` and the GIF renderer: frame count and size, events on the frames."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from sccli.cli import app
from sccli.report.animate import animate, frame_times
from tests.test_figures_track import tracked

runner = CliRunner()


@pytest.fixture(scope="module")
def five():
    return tracked("five_bar_paper")


def test_frame_times_follow_fps_duration_and_frames():
    t = np.linspace(0.0, 14.0, 50)
    assert len(frame_times(t, fps=10)) == 140  # real time
    assert len(frame_times(t, fps=10, duration=2.0)) == 20
    assert len(frame_times(t, fps=10, duration=2.0, frames=7)) == 7
    times = frame_times(t, fps=5, frames=3)
    assert times[0] == 0.0 and times[-1] == 14.0


def test_gif_frames_size_and_event_labels(tmp_path, five):
    sc_, result = five
    events = [e.to_dict() for e in result.events]
    # each event must be shown on the frame nearest its time
    anim = animate(sc_.mechanism, sc_.path, result.t, result.q, tmp_path / "a.gif",
                   events=events, frames=15, fps=5)  # fmt: skip
    with Image.open(anim.path) as im:
        assert im.format == "GIF" and im.n_frames == anim.frames == 15
        assert im.size == anim.size
    for e in events:
        k = int(np.argmin(np.abs(anim.times - e["t"])))
        assert e["label"] in anim.labels[k]
        if e["kind"] == "S1":
            assert set(e["chains"]) <= set(anim.highlighted[k])
    # frames far from every event carry no label and no highlight
    quiet = [k for k, t in enumerate(anim.times) if min(abs(t - e["t"]) for e in events) > 1.5]
    assert quiet and all(anim.labels[k] == "" and anim.highlighted[k] == () for k in quiet)


def test_spatial_animation_renders_in_3d(tmp_path):
    sc_, result = tracked("hexa_paper")
    anim = animate(sc_.mechanism, sc_.path, result.t, result.q, tmp_path / "h.gif",
                   events=[e.to_dict() for e in result.events], frames=3)  # fmt: skip
    with Image.open(anim.path) as im:
        assert im.n_frames == 3 and im.size == anim.size


def gif_seconds(path) -> float:
    with Image.open(path) as im:
        total = 0
        for k in range(im.n_frames):
            im.seek(k)
            total += im.info["duration"]
    return total / 1000


def test_cli_animate_says_its_speed_up(tmp_path):
    out = tmp_path / "run.gif"
    r = runner.invoke(app, ["animate", "five_bar_paper", "--out", str(out), "--frames", "4",
                            "--set", "run.rate=200"])  # fmt: skip
    assert r.exit_code == 0, r.output
    assert r.stdout == ""
    assert r.stderr.startswith(
        f"wrote {out} (4 frames, 0.27 s: plays 14 s of motion in 0.27 s, 51.9x; 560 x 460 px;"
    )
    with Image.open(out) as im:
        assert im.n_frames == 4
    assert gif_seconds(out) == 0.27  # 4 frames at 15 fps, in whole centiseconds


def test_cli_animate_plays_in_simulated_time_by_default(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["animate", "five_bar_paper", "--fps", "2", "--set", "run.duration=3.5",
                            "--set", "run.rate=200", "-q"])  # fmt: skip
    assert (r.exit_code, r.stdout, r.stderr) == (0, "", "")
    out = tmp_path / "scp-out" / "five_bar_paper" / "animation.gif"
    assert gif_seconds(out) == 3.5  # 7 frames at 2 fps: exactly the simulated time


def test_gif_stream_writes_each_frame_as_it_is_drawn(tmp_path):
    from sccli.report.gif import GifStream

    path = tmp_path / "s.gif"
    with path.open("wb") as handle:
        gif = GifStream(handle, [0.0, 0.333, 0.667, 1.0])
        sizes = []
        for k in range(3):
            gif.add(np.full((20, 30, 3), 40 * k, dtype=np.uint8))
            sizes.append(path.stat().st_size)  # on disk before the next frame is drawn
        gif.close()
    assert sizes[0] > 0 and sizes[0] < sizes[1] < sizes[2] < path.stat().st_size
    with Image.open(path) as im:
        assert (im.n_frames, im.size) == (3, (30, 20))
        durations = []
        for k in range(3):
            im.seek(k)
            durations.append(im.info["duration"])
            assert im.convert("RGB").getpixel((0, 0)) == (40 * k,) * 3
    assert durations == [330, 340, 330]  # centiseconds that add up to the 1 s asked for


@pytest.mark.parametrize(
    ("args", "text"),
    [
        (["--out", "x.png"], "expected a .gif file"),
        (["--duration", "-1"], "--duration: expected a positive number"),
        (["--set", "run.duration=abc"], "run.duration"),
    ],
)
def test_cli_animate_bad_input_exits_2_without_a_file(tmp_path, monkeypatch, args, text):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["animate", "five_bar_paper", *args])
    assert r.exit_code == 2, r.output
    assert text in r.output
    assert not list(tmp_path.iterdir())

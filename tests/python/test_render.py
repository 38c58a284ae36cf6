"""decant.render and decant.render_rollout draw the pixels `decant render` writes, a rollout's
framing holds all of it, and the PNG, GIF and video writers write what they are given (read
back here by readers of the formats written in Python)."""
import struct

import numpy as np
import pytest

import decant
from conftest import SCENE, decant_command


def test_render_returns_height_by_width_rgb(sim):
    image = decant.render(sim, size=(160, 120))
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert image.flags.c_contiguous
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10, "water, glass and floor, not a blank frame"


def test_the_pixels_equal_decant_renders_frames(tmp_path):
    decant_command("render", SCENE, "--out", tmp_path, "--steps", 20, "--every", 20, "--size", "160x120",
                   "--quiet", check=True)
    sim = decant.Simulation(SCENE)
    assert np.array_equal(decant.render(sim, size=(160, 120)), decant.read_png(tmp_path / "frame_000000.png"))
    # decant render frames the whole rollout, as render_rollout does: the same pixels.
    frames = decant.render_rollout(sim, np.zeros((20, 3)), every=20, size=(160, 120))
    assert frames.shape == (2, 120, 160, 3) and frames.dtype == np.uint8 and sim.steps == 20
    assert np.array_equal(frames[0], decant.read_png(tmp_path / "frame_000000.png"))
    assert np.array_equal(frames[1], decant.read_png(tmp_path / "frame_000020.png"))
    assert not np.array_equal(frames[0], frames[1])


def test_other_cameras_and_bad_arguments(sim):
    side = decant.render(sim, size=(64, 64))
    assert not np.array_equal(side, decant.render(sim, camera="three-quarter", size=(64, 64)))
    with pytest.raises(decant.InputError, match="camera 'top'"):
        decant.render(sim, camera="top")
    with pytest.raises(decant.InputError, match=r"^render: size\[0\] \(width\): must be in 16\.\.16384 \(got 8\)$"):
        decant.render(sim, size=(8, 8))
    with pytest.raises(decant.InputError, match=r"^render: size: expected \(width, height\), got int$"):
        decant.render(sim, size=64)


def test_surface_mode_equals_decant_renders_surface_frames(tmp_path):
    decant_command("render", SCENE, "--out", tmp_path, "--steps", 0, "--size", "160x120", "--water", "surface",
                   "--quiet", check=True)
    sim = decant.Simulation(SCENE)
    surface = decant.render(sim, size=(160, 120), water="surface")
    assert np.array_equal(surface, decant.read_png(tmp_path / "frame_000000.png"))
    assert not np.array_equal(surface, decant.render(sim, size=(160, 120))), "the two modes draw the water apart"
    with pytest.raises(decant.InputError, match="water: expected 'spheres' or 'surface', got 'mesh'"):
        decant.render(sim, water="mesh")
    with pytest.raises(decant.InputError, match="colour_by_speed"):
        decant.render(sim, water="surface", colour_by_speed=True)


def test_png_round_trip(tmp_path):
    image = np.random.default_rng(1).integers(0, 256, size=(7, 11, 3), dtype=np.uint8)
    decant.write_png(tmp_path / "x.png", image)
    assert np.array_equal(decant.read_png(tmp_path / "x.png"), image)
    decant.write_png(tmp_path / "t.png", image[:, ::2])  # a strided view is written as it looks
    assert np.array_equal(decant.read_png(tmp_path / "t.png"), image[:, ::2])
    with pytest.raises(decant.InputError, match="H x W x 3 array of uint8"):
        decant.write_png(tmp_path / "f.png", image.astype(np.float32))
    with pytest.raises(decant.InputError):
        decant.read_png(tmp_path / "missing.png")


# --- Rollouts ------------------------------------------------------------------------------

BACKGROUND = np.array([237, 240, 245], np.uint8)  # the sky above the floor


def water(image):
    blue = image[..., 2].astype(int)
    return (blue - image[..., 0] > 30) & (blue - image[..., 1] > 25)


def lifting(steps=30, dz=0.01):
    """Actions raising the pourer 1 cm a step (1 m/s, within pour_water's limits)."""
    return np.tile([0.0, dz, 0.0], (steps, 1))


def test_a_rollout_frames_every_state_where_the_first_framing_crops_the_lifted_pourer():
    sim = decant.Simulation(SCENE, threads=2)
    first = decant.framing(sim)
    frames = decant.render_rollout(sim, lifting(), every=10, size=(160, 120))
    assert frames.shape == (4, 120, 160, 3) and sim.steps == 30
    assert sim.container_poses["pourer"][2] == pytest.approx(0.33, abs=1e-5), "lifted 30 cm"
    # The complaint: the last state drawn with the first state's framing cuts the pourer
    # (and its water) at the top edge.
    cropped = decant.render(sim, size=(160, 120), framing=first)
    assert (cropped[0] != BACKGROUND).any(), "with the first framing the pourer leaves through the top"
    for k, frame in enumerate(frames):  # the rollout's framing keeps everything off the edges
        assert water(frame).sum() > 300, k
        assert (frame[:2] == BACKGROUND).all(), f"frame {k}: something reaches the top edge"
        edges = np.concatenate([water(frame)[:2].ravel(), water(frame)[-2:].ravel(),
                                water(frame)[:, :2].ravel(), water(frame)[:, -2:].ravel()])
        assert not edges.any(), f"frame {k}: water at the image's edge"


def test_a_rollout_of_snapshots_draws_the_same_frames():
    sim = decant.Simulation(SCENE, threads=2)
    start = sim.state_bytes()
    actions = lifting(20)
    frames = decant.render_rollout(sim, actions, every=10, size=(64, 48))
    replay = decant.Simulation(SCENE, threads=2)
    states = [replay.state_bytes()]
    for action in actions:
        replay.step(1, action)
        states.append(replay.state_bytes())
    again = decant.render_rollout(replay, states=states, every=10, size=(64, 48))
    assert np.array_equal(frames, again)
    assert replay.steps == 20, "drawing snapshots leaves the Simulation as it was"
    sim.restore(start)
    assert np.array_equal(decant.render_rollout(sim, states=[start], size=(64, 48))[0].shape, (48, 64, 3))


def test_render_rollout_refuses_bad_arguments(sim):
    with pytest.raises(decant.InputError, match="give actions .* or states"):
        decant.render_rollout(sim)
    with pytest.raises(decant.InputError, match=r"actions: expected a \(T, 3\) array"):
        decant.render_rollout(sim, np.zeros((4, 2)))
    with pytest.raises(decant.InputError, match=r"actions\[1\]: pose increment \(10, 0, 0\) exceeds the limits"):
        decant.render_rollout(sim, [[0, 0, 0], [10, 0, 0]])
    with pytest.raises(decant.InputError, match=r"actions\[0\]: must be finite"):
        decant.render_rollout(sim, [[np.nan, 0, 0]])
    with pytest.raises(decant.InputError, match=r"states\[0\]: expected bytes"):
        decant.render_rollout(sim, states=["x"])
    with pytest.raises(decant.InputError, match="every: must be in 1"):
        decant.render_rollout(sim, np.zeros((2, 3)), every=0)
    with pytest.raises(decant.InputError, match="over the 8 GiB limit"):
        decant.render_rollout(sim, np.zeros((100000, 3)), size=(720, 720))
    assert sim.steps == 0, "refused before any step"


# --- GIF and video writers: the files read back by format readers written here -------------------

def gif_frames(data):
    """(width, height, number of images) of a GIF, walking its blocks."""
    assert data[:6] == b"GIF89a"
    width, height, flags = struct.unpack("<HHB", data[6:11])
    at = 13 + (3 * 2 ** ((flags & 7) + 1) if flags & 0x80 else 0)
    images = 0
    while data[at] != 0x3B:
        if data[at] == 0x21:  # extension: label, then sub-blocks
            at += 2
        elif data[at] == 0x2C:  # image: descriptor, local palette, LZW size, sub-blocks
            images += 1
            local = data[at + 9]
            at += 10 + (3 * 2 ** ((local & 7) + 1) if local & 0x80 else 0) + 1
        else:
            raise AssertionError(f"unknown GIF block {data[at]:#x} at {at}")
        while data[at]:
            at += data[at] + 1
        at += 1
    return width, height, images


def mp4_boxes(data, at=0, end=None):
    end = len(data) if end is None else end
    while at < end:
        size, kind = struct.unpack(">I4s", data[at:at + 8])
        yield kind.decode(), at + 8, at + size
        at += size


def mp4_facts(data):
    """(width, height, sample count, duration s) of the first track of an MP4, from its boxes."""
    boxes = dict((k, (a, b)) for k, a, b in mp4_boxes(data))
    moov = boxes["moov"]
    facts = {}

    def walk(start, stop):
        for kind, a, b in mp4_boxes(data, start, stop):
            if kind in ("trak", "mdia", "minf", "stbl"):
                walk(a, b)
            elif kind == "mvhd":
                facts["timescale"], facts["duration"] = struct.unpack(">II", data[a + 12:a + 20])
            elif kind == "tkhd" and "width" not in facts:
                facts["width"], facts["height"] = (v >> 16 for v in struct.unpack(">II", data[a + 76:a + 84]))
            elif kind == "stsz":
                facts["samples"] = struct.unpack(">I", data[a + 8:a + 12])[0]
    walk(*moov)
    return facts["width"], facts["height"], facts["samples"], facts["duration"] / facts["timescale"]


def test_write_gif_and_video_of_a_rollout(tmp_path):
    sim = decant.Simulation(SCENE, threads=2)
    frames = decant.render_rollout(sim, np.zeros((30, 3)), every=5, size=(96, 64))
    assert len(frames) == 7
    decant.write_gif(tmp_path / "pour.gif", frames, fps=20)
    assert gif_frames((tmp_path / "pour.gif").read_bytes()) == (96, 64, 7)
    decant.write_video(tmp_path / "pour.mp4", frames, fps=20)
    width, height, samples, duration = mp4_facts((tmp_path / "pour.mp4").read_bytes())
    assert (width, height, samples) == (96, 64, 7)
    assert duration == pytest.approx(7 / 20, abs=0.011)
    decant.write_video(str(tmp_path / "pour.webm"), iter(list(frames)), fps=10)  # any iterable of images
    assert (tmp_path / "pour.webm").read_bytes()[:4] == b"\x1a\x45\xdf\xa3"  # Matroska's EBML header


def test_the_writers_refuse_bad_input(tmp_path):
    frame = np.zeros((48, 64, 3), np.uint8)
    with pytest.raises(decant.InputError, match=r"\.mp4 \(H\.264\) or \.webm"):
        decant.write_video(tmp_path / "a.avi", [frame])
    with pytest.raises(decant.InputError, match="even width and height"):
        decant.write_video(tmp_path / "a.mp4", [np.zeros((48, 65, 3), np.uint8)])
    with pytest.raises(decant.InputError, match="no frames given"):
        decant.write_video(tmp_path / "a.mp4", [])
    with pytest.raises(decant.InputError, match="got one image; pass \\[image\\]"):
        decant.write_gif(tmp_path / "a.gif", frame)
    with pytest.raises(decant.InputError, match=r"frames\[1\]: .*frame is 32x48, the video is 64x48"):
        decant.write_video(tmp_path / "a.mp4", [frame, frame[:, :32]])
    with pytest.raises(decant.InputError, match=r"frames\[0\]: image: expected an H x W x 3 array of uint8"):
        decant.write_gif(tmp_path / "a.gif", [frame.astype(float)])
    with pytest.raises(decant.InputError, match="fps: must be above 0 and at most 50"):
        decant.write_gif(tmp_path / "a.gif", [frame], fps=100)
    with pytest.raises(decant.MissingFileError):
        decant.write_video(tmp_path / "missing" / "a.mp4", [frame])
    assert sorted(p.name for p in tmp_path.iterdir()) == [], "nothing half-written"

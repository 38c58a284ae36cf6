"""decant.render draws the pixels `decant render` writes; the PNG writer round-trips."""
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
    first_framing = decant.framing(sim)
    assert np.array_equal(decant.render(sim, size=(160, 120)), decant.read_png(tmp_path / "frame_000000.png"))
    sim.step(20)
    later = decant.render(sim, size=(160, 120), framing=first_framing)  # the CLI keeps the first framing
    assert np.array_equal(later, decant.read_png(tmp_path / "frame_000020.png"))
    assert not np.array_equal(later, decant.read_png(tmp_path / "frame_000000.png"))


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

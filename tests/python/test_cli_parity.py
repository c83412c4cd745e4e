"""The module and the command line give the same bytes for the same scene
and options: the same library, the same encoder."""
import subprocess

import numpy as np
import pytest
from PIL import Image as PilImage

import illum

CASES = [
    ("phong_model.json", []),
    ("multiple_lights.json", ["--shading", "gouraud", "--samples", "4"]),
    ("shadows/spot.json", ["--shading", "flat", "--width", "100", "--height", "60"]),
]


def options_of(args):
    """The command line's overrides as render()'s keywords."""
    names = {"--shading": "shading", "--samples": "samples", "--width": "width",
             "--height": "height"}
    out = {}
    for flag, value in zip(args[::2], args[1::2]):
        out[names[flag]] = value if flag == "--shading" else int(value)
    return out


@pytest.mark.parametrize("name,args", CASES)
def test_the_same_png_as_the_command_line(name, args, illum_binary, source_dir, tmp_path):
    scene_path = source_dir / "tests" / "conformance" / name
    if not scene_path.exists():
        pytest.skip(f"{scene_path} is not in this tree")
    cli_png = tmp_path / "cli.png"
    subprocess.run([illum_binary, "render", str(scene_path), "-o", str(cli_png), "--threads", "2",
                    *args], check=True)
    scene = illum.load_scene(str(scene_path))
    image = illum.Renderer(threads=2).render(scene, **options_of(args))
    py_png = tmp_path / "py.png"
    illum.save(str(py_png), image, encoding=scene.encoding)
    assert py_png.read_bytes() == cli_png.read_bytes()
    # And pixel for pixel, decoded by another library.
    cli_pixels = np.asarray(PilImage.open(cli_png).convert("RGB"))
    assert np.array_equal(cli_pixels, illum.encode(image, scene.encoding))
    assert len(np.unique(cli_pixels.reshape(-1, 3), axis=0)) > 50  # a picture, not a blank


def test_the_same_exr_as_the_command_line(illum_binary, source_dir, tmp_path):
    scene_path = source_dir / "tests" / "conformance" / "phong_model.json"
    subprocess.run([illum_binary, "render", str(scene_path), "-o", str(tmp_path / "cli.exr")],
                   check=True)
    image = illum.Renderer().render(illum.load_scene(str(scene_path)))
    illum.save(str(tmp_path / "py.exr"), image)
    assert (tmp_path / "py.exr").read_bytes() == (tmp_path / "cli.exr").read_bytes()


def test_a_frame_of_an_animation_is_the_command_lines(illum_binary, source_dir, tmp_path):
    scene_path = source_dir / "examples" / "animation" / "light_over_sphere.json"
    scene = illum.load_scene(str(scene_path))
    assert (scene.frames, scene.fps) == (120, 30)
    cli_png = tmp_path / "cli.png"
    subprocess.run([illum_binary, "render", str(scene_path), "--frame", "45", "--width", "96",
                    "--height", "54", "-o", str(cli_png)], check=True)
    image = illum.Renderer(threads=2).render(scene.at_frame(45), width=96, height=54)
    illum.save(str(tmp_path / "py.png"), image, encoding=scene.encoding)
    assert (tmp_path / "py.png").read_bytes() == cli_png.read_bytes()
    still = illum.Renderer(threads=2).render(scene.at_frame(0), width=96, height=54)
    assert not np.array_equal(illum.encode(still, "srgb"), illum.encode(image, "srgb"))
    with pytest.raises(IndexError):
        scene.at_frame(120)

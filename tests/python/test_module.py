"""The illum module's API: every call, its errors, and what edits do."""
import json
import os
import pathlib

import numpy as np
import pytest

import illum

SPHERE = {
    "image": {"width": 64, "height": 48},
    "camera": {"position": [0, 0, 3.6], "target": [0, 0, 0], "fov_y": 40},
    "materials": {"m": {"model": "phong", "kd": [0.8, 0.3, 0.2], "ks": [0.6, 0.6, 0.6],
                        "shininess": 20}},
    "lights": [{"type": "point", "position": [2, 2, 4], "intensity": 1.5}],
    "objects": [{"primitive": "sphere", "material": "m", "segments": 32, "rings": 16}],
}


def sphere():
    return illum.Scene.from_dict(SPHERE)


@pytest.fixture(scope="module")
def renderer():
    return illum.Renderer(threads=2)


def test_the_package_is_the_one_built_here():
    built = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]
    assert pathlib.Path(illum.__file__).resolve().is_relative_to(pathlib.Path(built).resolve())
    assert illum.__version__.count(".") == 2


def test_render_returns_float32_height_width_3_linear_and_unclamped(renderer):
    scene = sphere()
    scene.lights[0].radiance = (4, 4, 4)
    image = renderer.render(scene)
    assert image.dtype == np.float32
    assert image.shape == (48, 64, 3)
    assert image.flags["C_CONTIGUOUS"]
    assert image.max() > 1.5  # the highlight, not clamped
    assert image[0, 0].tolist() == [0, 0, 0]  # the background
    assert image[24, 32, 0] > image[24, 32, 2]  # a red sphere


def test_the_array_owns_the_frame_without_a_copy(renderer):
    image = renderer.render(sphere())
    # The buffer belongs to a capsule (the LinearImage), not to a copy numpy made.
    assert not image.flags["OWNDATA"]
    assert image.base is not None
    del renderer  # the array stays valid on its own
    assert float(image.sum()) > 0


def test_overrides_as_the_command_line_has_them(renderer):
    scene = sphere()
    assert renderer.render(scene, width=20, height=10).shape == (10, 20, 3)
    flat = renderer.render(scene, shading="flat")
    phong = renderer.render(scene, shading="phong")
    assert not np.array_equal(flat, phong)
    smooth = renderer.render(scene, samples=4)
    assert smooth.shape == (48, 64, 3) and not np.array_equal(smooth, phong)
    assert scene.width == 64  # an override does not edit the scene
    for kwargs, word in [({"width": 0}, "width"), ({"height": 20000}, "height"),
                         ({"samples": 3}, "samples"), ({"shading": "toon"}, "shading")]:
        with pytest.raises(ValueError, match=word):
            renderer.render(scene, **kwargs)


def test_renderer_threads():
    assert illum.Renderer(threads=3).threads == 3
    assert illum.Renderer().threads == os.cpu_count()
    with pytest.raises(ValueError):
        illum.Renderer(threads=-1)


def test_the_image_is_the_same_at_any_thread_count():
    scene = sphere()
    one = illum.Renderer(threads=1).render(scene)
    three = illum.Renderer(threads=3).render(scene)
    assert np.array_equal(one, three)


def test_from_json_from_dict_and_load_scene_agree(renderer, tmp_path):
    text = json.dumps(SPHERE)
    path = tmp_path / "sphere.json"
    path.write_text(text)
    a = renderer.render(illum.Scene.from_json(text))
    b = renderer.render(illum.Scene.from_dict(SPHERE))
    c = renderer.render(illum.load_scene(str(path)))
    assert np.array_equal(a, b) and np.array_equal(b, c)
    assert illum.load_scene(str(path)).source == str(path)


def test_a_model_file_loads_in_a_scene_of_its_own(renderer):
    box = "/usr/share/assimp/models/OBJ/box.obj"
    if not os.path.exists(box):
        pytest.skip("assimp-testmodels is not installed")
    scene = illum.load_scene(box)
    assert len(scene.objects) >= 1 and scene.objects[0].triangles == 12
    assert renderer.render(scene, width=32, height=24).max() > 0


def test_input_errors_name_the_file_and_the_json_path(tmp_path):
    bad = dict(SPHERE, objects=[{"primitive": "sphere", "material": "m", "radius": -1}])
    with pytest.raises(illum.InputError, match=r"objects\[0\]\.radius"):
        illum.Scene.from_dict(bad)
    with pytest.raises(illum.InputError, match=r"<json>: .*line 1"):
        illum.Scene.from_json("{ nope")
    with pytest.raises(illum.InputError, match=r"materials\.m\.model"):
        illum.Scene.from_dict(dict(SPHERE, materials={"m": {"model": "toon"}}))
    missing = tmp_path / "missing.json"
    with pytest.raises(illum.InputError, match=str(missing)):
        illum.load_scene(str(missing))
    assert issubclass(illum.InputError, ValueError)
    assert issubclass(illum.OutputError, OSError)
    assert "JSON path" in illum.InputError.__doc__


def test_aov_shadowmap_gives_each_lights_depth_map(renderer):
    scene = illum.Scene.from_dict(dict(SPHERE, lights=[
        {"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 64}},
        {"type": "point", "position": [0, 3, 0], "shadow": {"resolution": 32}},
        {"type": "point", "position": [3, 3, 3]}]))
    image, aovs = renderer.render(scene, aov=("shadowmap",))
    assert image.shape == (48, 64, 3)
    assert sorted(aovs) == sorted(["shadowmap.0"] + [f"shadowmap.1.{s}{a}" for s in "+-"
                                                      for a in "xyz"])
    depth = aovs["shadowmap.0"]
    assert depth.shape == (64, 64) and depth.dtype == np.float32
    assert 0 <= depth.min() < 1 and depth.max() == 1
    assert aovs["shadowmap.1.-y"].shape == (32, 32)
    assert np.array_equal(renderer.render(scene), image)
    with pytest.raises(ValueError, match=r'unknown AOV "diffuse2" \(ambient, .*, shadowmap\)'):
        renderer.render(scene, aov=["diffuse2"])


def test_aov_terms_add_up_to_the_image(renderer):
    scene = illum.Scene.from_dict(dict(SPHERE, ambient=[0.2, 0.2, 0.2], lights=[
        {"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 64}},
        {"type": "point", "position": [3, 3, 3]}]))
    terms = ("ambient", "diffuse", "specular", "emission", "environment")
    for shading in ("flat", "gouraud", "phong"):
        image, aovs = renderer.render(scene, shading=shading,
                                      aov=terms + ("normal", "depth", "visibility"))
        assert sorted(aovs) == sorted(terms + ("normal", "depth", "visibility.0"))
        total = sum(aovs[t] for t in terms)
        assert np.allclose(total, image, rtol=1e-5, atol=1e-6), shading
        assert aovs["diffuse"].max() > 0.1 and aovs["ambient"].max() > 0.01
        assert aovs["normal"].shape == image.shape and aovs["depth"].shape == image.shape[:2]
        lit = aovs["visibility.0"]
        assert lit.min() >= 0 and lit.max() <= 1
        assert np.isinf(aovs["depth"]).any() and np.isfinite(aovs["depth"]).any()
        assert np.array_equal(renderer.render(scene, shading=shading), image)


def test_encode_to_bytes(renderer):
    image = np.array([[[0, 0.5, 1], [2, -1, 0.0031308]]], dtype=np.float32)
    srgb = illum.encode(image, "srgb")
    assert srgb.dtype == np.uint8 and srgb.shape == (1, 2, 3)
    assert srgb.tolist() == [[[0, 188, 255], [255, 0, 10]]]
    assert illum.encode(image, "linear").tolist() == [[[0, 128, 255], [255, 0, 1]]]
    assert illum.encode(image.astype(np.float64)).tolist() == srgb.tolist()
    with pytest.raises(ValueError, match="encoding"):
        illum.encode(image, "gamma")
    with pytest.raises(ValueError, match="shape"):
        illum.encode(np.zeros((4, 4)))


def test_save_by_extension(renderer, tmp_path):
    image = renderer.render(sphere())
    for name, magic in [("a.png", b"\x89PNG"), ("a.jpg", b"\xff\xd8\xff"),
                        ("a.JPEG", b"\xff\xd8\xff"), ("a.exr", b"\x76\x2f\x31\x01")]:
        illum.save(str(tmp_path / name), image)
        assert (tmp_path / name).read_bytes()[:len(magic)] == magic, name
    illum.save(str(tmp_path / "b16.png"), image, bit_depth=16)
    assert (tmp_path / "b16.png").read_bytes()[24] == 16  # IHDR's bit depth
    illum.save(str(tmp_path / "bytes.png"), illum.encode(image))
    assert (tmp_path / "bytes.png").read_bytes() == (tmp_path / "a.png").read_bytes()
    assert (tmp_path / "a.png").read_bytes() == illum.png_bytes(image)
    (tmp_path / "old.tiff").write_bytes(b"old")
    with pytest.raises(ValueError, match=r'unknown image format "\.tiff"'):
        illum.save(str(tmp_path / "old.tiff"), image)
    assert (tmp_path / "old.tiff").read_bytes() == b"old"
    with pytest.raises(ValueError, match="16 is for PNG only"):
        illum.save(str(tmp_path / "x.jpg"), image, bit_depth=16)
    assert not (tmp_path / "x.jpg").exists()
    with pytest.raises(illum.OutputError, match="nonexistent"):
        illum.save(str(tmp_path / "nonexistent" / "x.png"), image)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["a.png", "a.jpg", "a.JPEG", "a.exr", "b16.png", "bytes.png", "old.tiff"])  # no temporaries


def test_image_wrapper_shows_in_a_notebook(renderer):
    array = renderer.render(sphere())
    img = illum.Image(array)
    png = img._repr_png_()
    assert png[:4] == b"\x89PNG" and png == illum.png_bytes(array)
    assert img.width == 64 and img.height == 48 and np.asarray(img) is array
    assert "64x48" in repr(img)
    with pytest.raises(ValueError):
        illum.Image(np.zeros((2, 2)))


def test_materials_edit_in_place(renderer):
    scene = sphere()
    before = renderer.render(scene)
    m = scene.material("m")
    assert scene.materials[1].name == "m" and m.model == "phong"
    assert m.kd == pytest.approx((0.8, 0.3, 0.2)) and m.shininess == 20
    m.shininess = 200
    assert scene.material("m").shininess == 200
    sharper = renderer.render(scene)
    # A higher exponent: a smaller highlight.
    assert 0 < (sharper[..., 1] > 0.7).sum() < (before[..., 1] > 0.7).sum()
    m.kd = (0.1, 0.1, 0.9)
    blue = renderer.render(scene)
    assert blue[24, 20, 2] > blue[24, 20, 0]
    m.ka = (0, 0, 0)
    m.ks = (0, 0, 0)
    m.emission = (0.5, 0, 0)
    assert m.emission == (0.5, 0, 0)
    m.model = "lambert"
    assert m.model == "lambert" and m.kd == pytest.approx((0.1, 0.1, 0.9))
    with pytest.raises(ValueError, match="the lambert model has no shininess"):
        m.shininess = 5
    with pytest.raises(ValueError, match="unknown model"):
        m.model = "toon"
    m.model = "cook-torrance"
    m.roughness = 0.3
    m.metallic = 1
    assert m.roughness == pytest.approx(0.3) and m.metallic == 1
    with pytest.raises(ValueError):
        m.roughness = 2
    with pytest.raises(KeyError):
        scene.material("nope")
    assert "cook-torrance" in repr(m)


def test_lights_edit_in_place(renderer):
    scene = sphere()
    light = scene.lights[0]
    assert light.type == "point" and light.position == pytest.approx((2, 2, 4))
    left = renderer.render(scene)
    scene.lights[0].position = (-2, 2, 4)
    right = renderer.render(scene)
    # Lit from the other side: the brighter half moves.
    assert left[:, :32].sum() < left[:, 32:].sum()
    assert right[:, :32].sum() > right[:, 32:].sum()
    with pytest.raises(AttributeError, match="point light has no direction"):
        light.direction
    light.radiance = (0, 0, 0)
    dark = renderer.render(scene)
    # Only the ambient term is left: I_a k_a = 0.1 * 0.8, k_d's red channel aside.
    assert dark.max() == pytest.approx(0.08, abs=1e-6)
    with pytest.raises(IndexError):
        scene.lights[5]


def test_a_directional_and_the_default_light(renderer):
    scene = illum.Scene.from_dict(dict(SPHERE, lights=[{"type": "directional",
                                                          "direction": [0, 0, -2]}]))
    light = scene.lights[0]
    assert light.direction == pytest.approx((0, 0, -1))
    light.direction = (1, 0, 0)
    assert light.direction == pytest.approx((1, 0, 0))
    with pytest.raises(AttributeError, match="directional light has no position"):
        light.position = (1, 2, 3)
    with pytest.raises(ValueError):
        light.direction = (0, 0, 0)
    # No lights in the file: the default light, made explicit, renders the same.
    default = illum.Scene.from_dict({k: v for k, v in SPHERE.items() if k != "lights"})
    before = renderer.render(default)
    assert len(default.lights) == 1 and default.lights[0].type == "directional"
    assert np.array_equal(renderer.render(default), before)


def test_camera_image_settings_and_objects(renderer):
    scene = sphere()
    cam = scene.camera
    assert cam.position == pytest.approx((0, 0, 3.6)) and cam.fov_y == 40
    cam.position = (0, 0, 8)
    far = renderer.render(scene)
    assert (far.sum(axis=2) > 0).sum() < (renderer.render(sphere()).sum(axis=2) > 0).sum()
    with pytest.raises(ValueError):
        cam.fov_y = 0
    scene.width, scene.height, scene.samples = 40, 30, 4
    scene.background = (0, 0, 1)
    assert renderer.render(scene).shape == (30, 40, 3)
    assert renderer.render(scene)[0, 0].tolist() == [0, 0, 1]
    with pytest.raises(ValueError):
        scene.samples = 2
    scene.shading = "gouraud"
    assert scene.shading == "gouraud"
    scene.ambient = (0, 0, 0)
    scene.encoding = "linear"
    assert scene.encoding == "linear"
    obj = scene.objects[0]
    assert obj.material == 1 and obj.triangles > 0
    assert np.allclose(obj.transform, np.eye(4))
    obj.set_transform(translate=(1, 0, 0), rotate=(0, 90, 0), scale=2)
    m = obj.transform
    assert m[:3, 3] == pytest.approx([1, 0, 0]) and m[0, 2] == pytest.approx(2)
    moved = renderer.render(scene)
    obj.transform = np.eye(4)
    assert not np.array_equal(moved, renderer.render(scene))
    with pytest.raises(ValueError, match="invertible"):
        obj.transform = np.zeros((4, 4))
    with pytest.raises(ValueError, match="zero"):
        obj.set_transform(scale=(1, 0, 1))
    obj.material = 0
    with pytest.raises(IndexError):
        obj.material = 9
    copy = scene.copy()
    copy.width = 10
    assert scene.width == 40


def test_stb_comes_from_debians_libstb():
    """As tests/link/stb_binding.sh checks for the command line: the module's
    stbi_* calls bind to Debian's libstb, not to libdraco's bundled copy."""
    import subprocess
    import sys
    env = dict(os.environ, LD_BIND_NOW="1", LD_DEBUG="bindings")
    r = subprocess.run([sys.executable, "-c", "import illum"], env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0
    lines = [line for line in r.stderr.splitlines()
             if "_illum" in line.split(" to ")[0] and "stbi_load_from_memory" in line]
    assert lines and all("/libstb.so" in line for line in lines), lines

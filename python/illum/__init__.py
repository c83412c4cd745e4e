"""illum from Python: load scenes, edit them, render them to numpy arrays.

    import illum
    scene = illum.load_scene("scene.json")        # or Scene.from_dict / from_json
    scene.lights[0].position = (1, 2, 3)          # edits apply to the next render
    image = illum.Renderer().render(scene, width=320, height=240)  # float32 (H, W, 3), linear
    illum.save("out.png", image)                  # .png, .jpg, .exr, by extension

In a notebook, ``illum.Image(image)`` shows the picture.
"""

from ._illum import (  # noqa: F401 (re-exported)
    Camera,
    InputError,
    Light,
    Material,
    Object,
    OutputError,
    Renderer,
    Scene,
    __version__,
    encode,
    load_scene,
    png_bytes,
    save,
)

__all__ = [
    "Camera", "Image", "InputError", "Light", "Material", "Object", "OutputError", "Renderer",
    "Scene", "encode", "load_scene", "png_bytes", "save",
]


class Image:
    """A rendered image for display: Jupyter shows it as a PNG (``_repr_png_``).

    ``Image(array, encoding="srgb")`` wraps a linear float (H, W, 3) array as
    Renderer.render returns it (or a uint8 one already encoded), without
    copying it; ``.array`` is that array, and numpy takes the object itself
    (``np.asarray(img)``).
    """

    def __init__(self, array, encoding="srgb"):
        import numpy as np

        self.array = np.asarray(array)
        if self.array.ndim != 3 or self.array.shape[2] != 3:
            raise ValueError("expected an array of shape (height, width, 3)")
        if encoding not in ("srgb", "linear"):
            raise ValueError('encoding must be "srgb" or "linear"')
        self.encoding = encoding

    @property
    def width(self):
        return self.array.shape[1]

    @property
    def height(self):
        return self.array.shape[0]

    def __array__(self, dtype=None):
        return self.array if dtype is None else self.array.astype(dtype)

    def _repr_png_(self):
        return png_bytes(self.array, self.encoding)

    def save(self, path, bit_depth=8):
        """Writes the image as illum.save does."""
        save(path, self.array, self.encoding, bit_depth)

    def __repr__(self):
        return f"<illum.Image {self.width}x{self.height} {self.encoding}>"

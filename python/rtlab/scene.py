"""Scenes: load, render, benchmark, statistics, through librtlab's C API."""
import ctypes
from collections import namedtuple

import numpy as np

from ._lib import BenchResult, lib
from .errors import RtlabError

Camera = namedtuple("Camera", "index id image_name width height samples path_tracing")


def _error():
    return RtlabError(lib.rtl_get_error(), lib.rtl_get_error_message().decode())


def _text(b):
    return b.decode() if b is not None else None


class _Settings:
    """An rtl_settings handle for one call; keyword names use _ for - ."""

    def __init__(self, options):
        self.handle = lib.rtl_settings_new()
        if not self.handle:
            raise _error()
        try:
            for key, value in options.items():
                if value is None:
                    continue
                if isinstance(value, bool):
                    value = "on" if value else "off"
                if lib.rtl_settings_set(self.handle, key.replace("_", "-").encode(), str(value).encode()):
                    raise _error()
        except Exception:
            self.close()
            raise

    def close(self):
        if self.handle:
            lib.rtl_settings_release(self.handle)
            self.handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class _ImageOwner:
    """Releases an rtl_image when the last numpy view of it goes away."""

    def __init__(self, handle):
        self.handle = handle

    def __del__(self):
        if self.handle:
            lib.rtl_image_release(self.handle)
            self.handle = None


class Image(np.ndarray):
    """A render: an H x W x 3 float32 array of radiance (0..255 units), with
    what its pixels' samples were. samples: H x W counts, variance: H x W x 3
    variances of each channel's mean (sample variance / count), both None
    for one sample a pixel; render_ms: the tracing time; nonfinite: samples
    whose radiance came out NaN or infinite (taken as black; a correct
    render has none)."""

    samples = None
    variance = None
    render_ms = 0.0
    nonfinite = 0


def _plane(img, ptr, n, owner, shape):
    """n floats at ptr (the image's own), as an array of shape, or None."""
    if not ptr:
        return None
    buf = (ctypes.c_float * n).from_address(ctypes.addressof(ptr.contents))
    buf._rtlab_owner = owner
    return np.frombuffer(buf, dtype=np.float32).reshape(shape)


def _as_array(img, with_samples=False):
    """The rtl_image's own buffer as an H x W x 3 float32 array (an Image,
    with its samples and variance, when with_samples); the image is
    released with the last view of any of them."""
    owner = _ImageOwner(img)
    w, h = lib.rtl_image_width(img), lib.rtl_image_height(img)
    rgb = _plane(img, lib.rtl_image_data(img), w * h * 3, owner, (h, w, 3))
    if not with_samples:
        return rgb
    out = rgb.view(Image)
    out.samples = _plane(img, lib.rtl_image_samples(img), w * h, owner, (h, w))
    out.variance = _plane(img, lib.rtl_image_variance(img), w * h * 3, owner, (h, w, 3))
    out.render_ms = lib.rtl_image_render_ms(img)
    out.nonfinite = lib.rtl_image_nonfinite_samples(img)
    return out


def write_image(path, pixels, samples=None, variance=None):
    """Writes H x W x 3 radiance (0..255 units; with a sampled render's H x W
    samples and H x W x 3 variance where given) to path with the library's
    writer (rtl_image_write): the file a render of those values gives, PNG
    or EXR by the name, byte for byte."""
    pixels = np.ascontiguousarray(pixels, dtype=np.float32)
    h, w = pixels.shape[:2]
    sampled = samples is not None and variance is not None
    img = lib.rtl_image_new(w, h, int(sampled))
    if not img:
        raise _error()
    try:
        planes = [(lib.rtl_image_data(img), pixels)]
        if sampled:
            planes += [(lib.rtl_image_samples(img), samples), (lib.rtl_image_variance(img), variance)]
        for ptr, values in planes:
            values = np.ascontiguousarray(values, dtype=np.float32)
            ctypes.memmove(ptr, values.ctypes.data, values.nbytes)
        if lib.rtl_image_write(img, str(path).encode()):
            raise _error()
    finally:
        lib.rtl_image_release(img)


def accelerators():
    """{name: description} of the structures this library was built with."""
    return {lib.rtl_accel_name(i).decode(): lib.rtl_accel_description(i).decode()
            for i in range(lib.rtl_accel_count())}


def settings():
    """[(key, default, description)] of the library's settings table, in its order."""
    return [(lib.rtl_setting_name(i).decode(), lib.rtl_setting_default(i).decode(),
             lib.rtl_setting_description(i).decode()) for i in range(lib.rtl_setting_count())]


class Scene:
    """A loaded scene. Use as a context manager, or call close(): the C side
    is freed then, not whenever the garbage collector runs.

        with Scene.load("scene.json") as scene:
            image = scene.render(accel="bvh-sah", threads=2)   # H x W x 3 float32
    """

    def __init__(self, handle, path):
        self._handle = handle
        self.path = str(path)
        self.last_render_ms = None

    @classmethod
    def load(cls, path):
        handle = lib.rtl_scene_load(str(path).encode())
        if not handle:
            raise _error()
        return cls(handle, path)

    @classmethod
    def load_next(cls, prev, path):
        """The next scene of a sequence (frames, a sweep over cameras or
        lights): path loaded, taking over prev's laid-out geometry and built
        structure when its geometry is exactly prev's (rtl_scene_load_next).
        prev (a Scene or None) stays open, without them."""
        handle = lib.rtl_scene_load_next(prev._h() if prev is not None else None, str(path).encode())
        if not handle:
            raise _error()
        return cls(handle, path)

    @property
    def reused(self):
        """Whether this scene took over its predecessor's geometry."""
        return bool(lib.rtl_scene_reused(self._h()))

    @property
    def reused_ms(self):
        """The layout and build milliseconds that reuse saved."""
        return lib.rtl_scene_reused_ms(self._h())

    @property
    def ply_saved_ms(self):
        """Milliseconds of PLY reading this scene took from the one before
        (unchanged files are copied, not read again)."""
        return lib.rtl_scene_ply_saved_ms(self._h())

    def close(self):
        if self._handle:
            lib.rtl_scene_release(self._handle)
            self._handle = None

    @property
    def closed(self):
        return self._handle is None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()

    def _h(self):
        if not self._handle:
            raise RtlabError(1, f"{self.path}: the scene is closed")
        return self._handle

    # ---- what the file holds --------------------------------------------
    @property
    def cameras(self):
        h = self._h()
        return [Camera(i, _text(lib.rtl_scene_camera_id(h, i)), _text(lib.rtl_scene_camera_image_name(h, i)),
                       lib.rtl_scene_camera_width(h, i), lib.rtl_scene_camera_height(h, i),
                       lib.rtl_scene_camera_samples(h, i), bool(lib.rtl_scene_camera_path_tracing(h, i)))
                for i in range(lib.rtl_scene_camera_count(h))]

    @property
    def unsupported(self):
        """What the scene uses that rtlab does not implement, one line each;
        rendering it needs allow_unsupported=True."""
        h = self._h()
        return [lib.rtl_scene_unsupported(h, i).decode() for i in range(lib.rtl_scene_unsupported_count(h))]

    @property
    def primitive_count(self):
        return lib.rtl_scene_primitive_count(self._h())

    @property
    def area_light_count(self):
        return lib.rtl_scene_area_light_count(self._h())

    @property
    def image_texture_count(self):
        return lib.rtl_scene_image_texture_count(self._h())

    def light_count(self, kind=None):
        """The scene's lights of one kind (its element name, as
        "SphericalDirectionalLight"), or all of them."""
        return lib.rtl_scene_light_count(self._h(), kind.encode() if kind else None)

    @property
    def max_recursion_depth(self):
        """The scene's MaxRecursionDepth, which the max_depth setting caps."""
        return lib.rtl_scene_max_recursion_depth(self._h())

    @property
    def parse_ms(self):
        return lib.rtl_scene_parse_ms(self._h())

    @property
    def build_ms(self):
        return lib.rtl_scene_build_ms(self._h())

    @property
    def layout_ms(self):
        """Milliseconds the last layout of the geometry took (instances shared or baked)."""
        return lib.rtl_scene_layout_ms(self._h())

    @property
    def accel_note(self):
        return lib.rtl_scene_accel_note(self._h()).decode()

    def _camera_index(self, camera):
        if isinstance(camera, str):
            index = lib.rtl_scene_camera_find(self._h(), camera.encode())
            if index < 0:
                raise RtlabError(1, f"{self.path}: no camera with _id '{camera}'")
            return index
        return int(camera)

    # ---- work -------------------------------------------------------------
    def commit(self, **settings):
        """Builds the accelerator the settings name; returns its build ms."""
        with _Settings(settings) as st:
            if lib.rtl_scene_commit(self._h(), st.handle):
                raise _error()
        return self.build_ms

    def render(self, camera=0, **settings):
        """Renders one camera (index or _id) with settings such as accel,
        cull, threads, split_axis, sah_bins, stats, instances, levels,
        simd, allow_unsupported, and the sampling ones: spp, seed, sampler,
        adaptive, adaptive_min, light_samples. Returns an Image: an
        H x W x 3 float32 array of radiance (0..255 units) that is the
        library's own buffer, not a copy (freed with the last view of it),
        with .samples and .variance per pixel for a sampled render."""
        index = self._camera_index(camera)
        with _Settings(settings) as st:
            img = lib.rtl_render(self._h(), index, st.handle)
        if not img:
            raise _error()
        self.last_render_ms = lib.rtl_image_render_ms(img)
        return _as_array(img, with_samples=True)

    def render_region(self, x0, y0, x1, y1, camera=0, **settings):
        """The pixels [x0, x1) x [y0, y1) of render()'s image alone, as an
        Image of (y1 - y0) x (x1 - x0): each the value it has in the whole
        image (not under scale below 1 or adaptive sampling)."""
        index = self._camera_index(camera)
        with _Settings(settings) as st:
            img = lib.rtl_render_region(self._h(), index, st.handle, x0, y0, x1, y1)
        if not img:
            raise _error()
        self.last_render_ms = lib.rtl_image_render_ms(img)
        return _as_array(img, with_samples=True)

    def render_file(self, path, camera=0, **settings):
        """Renders one camera as render() does and writes it to path (PNG,
        or EXR by the name, with the camera's tone maps as rtlab writes
        them: rtl_image_write_camera), the files rtlab writes: the same
        bytes."""
        index = self._camera_index(camera)
        with _Settings(settings) as st:
            img = lib.rtl_render(self._h(), index, st.handle)
            if not img:
                raise _error()
            try:
                self.last_render_ms = lib.rtl_image_render_ms(img)
                if lib.rtl_image_write_camera(img, self._h(), index, st.handle, str(path).encode()):
                    raise _error()
            finally:
                lib.rtl_image_release(img)

    def tonemaps(self, camera=0, **settings):
        """The file suffixes of the tone maps the camera's LDR images take
        under these settings (its Tonemap list, or the tonemap setting's)."""
        index = self._camera_index(camera)
        with _Settings(settings) as st:
            n = lib.rtl_scene_camera_tonemap_count(self._h(), index, st.handle)
            return [lib.rtl_scene_camera_tonemap_extension(self._h(), index, st.handle, i).decode() for i in range(n)]

    def tonemap(self, pixels, which=0, camera=0, **settings):
        """H x W x 3 radiance (0..255 units, a render()) under the camera's
        tone map `which` (rtl_image_tonemap): display values 0..255, what
        the LDR file holds before truncation to bytes."""
        index = self._camera_index(camera)
        pixels = np.ascontiguousarray(pixels, dtype=np.float32)
        h, w = pixels.shape[:2]
        src = lib.rtl_image_new(w, h, 0)
        if not src:
            raise _error()
        try:
            ctypes.memmove(lib.rtl_image_data(src), pixels.ctypes.data, pixels.nbytes)
            with _Settings(settings) as st:
                out = lib.rtl_image_tonemap(src, self._h(), index, st.handle, which)
            if not out:
                raise _error()
            return _as_array(out)
        finally:
            lib.rtl_image_release(src)

    def heatmap(self, what="nodes", camera=0, **settings):
        """(image, top): the false-colour picture of rtlab --heatmap (what =
        "nodes" or "tests": the cost of each camera ray; "spp": the samples
        each pixel of the render took), H x W' x 3 float32 colours, and the
        count at the top of its colour bar."""
        index = self._camera_index(camera)
        top = ctypes.c_double()
        with _Settings(settings) as st:
            img = lib.rtl_render_heatmap(self._h(), index, st.handle, what.encode(), ctypes.byref(top))
        if not img:
            raise _error()
        return _as_array(img), top.value

    def bench(self, camera=-1, seconds=1.0, **settings):
        """rtlab bench for one camera (-1: all) as a dict."""
        index = -1 if camera == -1 else self._camera_index(camera)
        result = BenchResult()
        with _Settings(settings) as st:
            if lib.rtl_bench(self._h(), index, st.handle, float(seconds), ctypes.byref(result)):
                raise _error()
        return {name: getattr(result, name) for name, _ in BenchResult._fields_}

    def stats(self):
        """{name: value}: "accel.*" of the committed structure, "render.*" of
        the last render made with stats=True."""
        h = self._h()
        return {lib.rtl_scene_stat_name(h, i).decode(): lib.rtl_scene_stat_value(h, i)
                for i in range(lib.rtl_scene_stat_count(h))}


def version():
    return lib.rtl_version().decode()


def build_info():
    return lib.rtl_build_info().decode()


def sequence(paths):
    """Each scene of paths in order, loaded as the next of the one before
    (Scene.load_next: unchanged PLY files are not read again, and a scene
    whose geometry is the previous one's takes over its laid-out geometry
    and built structure): an animation's frames, or a sweep over camera or
    light parameters written as scene files. A yielded scene is closed
    when the next is loaded, and the last when the loop ends.

        for scene in rtlab.sequence(sorted(Path("anim").glob("*.json"))):
            img = scene.render(accel="bvh-sah")
    """
    prev = None
    try:
        for path in paths:
            scene = Scene.load_next(prev, path)
            if prev is not None:
                prev.close()
            prev = scene
            yield scene
    finally:
        if prev is not None:
            prev.close()

"""Finds librtlab.so and declares its C functions for ctypes (include/rtlab.h).

Search order: $RTLAB_LIBRARY (a path to the .so); the build tree of this
checkout (build/, or $RTLAB_BUILD_DIR); the libdir meson installed into
(recorded in _installed.py by `meson install`); the system's library path.
"""
import ctypes
import ctypes.util
import os
from pathlib import Path

c_char_p, c_int, c_double, c_void_p = ctypes.c_char_p, ctypes.c_int, ctypes.c_double, ctypes.c_void_p


class BenchResult(ctypes.Structure):
    _fields_ = [("build_ms", c_double), ("primary_mrays", c_double), ("shadow_mrays", c_double),
                ("primary_rays", ctypes.c_longlong), ("shadow_rays", ctypes.c_longlong),
                ("hits", ctypes.c_longlong), ("checksum", ctypes.c_ulonglong), ("threads", c_int),
                ("frames", c_int), ("seconds", c_double),
                ("occluded", ctypes.c_longlong)]


# name: (restype, argtypes)
_PROTOTYPES = {
    "rtl_version": (c_char_p, []),
    "rtl_build_info": (c_char_p, []),
    "rtl_get_error": (c_int, []),
    "rtl_get_error_message": (c_char_p, []),
    "rtl_accel_count": (c_int, []),
    "rtl_accel_name": (c_char_p, [c_int]),
    "rtl_accel_description": (c_char_p, [c_int]),
    "rtl_stage_count": (c_int, []),
    "rtl_stage_name": (c_char_p, [c_int]),
    "rtl_stage_description": (c_char_p, [c_int]),
    "rtl_bug_count": (c_int, []),
    "rtl_bug_name": (c_char_p, [c_int]),
    "rtl_bug_description": (c_char_p, [c_int]),
    "rtl_sampler_count": (c_int, []),
    "rtl_sampler_name": (c_char_p, [c_int]),
    "rtl_sampler_description": (c_char_p, [c_int]),
    "rtl_setting_count": (c_int, []),
    "rtl_setting_name": (c_char_p, [c_int]),
    "rtl_setting_default": (c_char_p, [c_int]),
    "rtl_setting_description": (c_char_p, [c_int]),
    "rtl_integrator_count": (c_int, []),
    "rtl_integrator_name": (c_char_p, [c_int]),
    "rtl_integrator_description": (c_char_p, [c_int]),
    "rtl_settings_new": (c_void_p, []),
    "rtl_settings_set": (c_int, [c_void_p, c_char_p, c_char_p]),
    "rtl_settings_get": (c_char_p, [c_void_p, c_char_p]),
    "rtl_settings_release": (None, [c_void_p]),
    "rtl_scene_load": (c_void_p, [c_char_p]),
    "rtl_scene_load_next": (c_void_p, [c_void_p, c_char_p]),
    "rtl_scene_reused": (c_int, [c_void_p]),
    "rtl_scene_reused_ms": (c_double, [c_void_p]),
    "rtl_scene_ply_saved_ms": (c_double, [c_void_p]),
    "rtl_scene_max_recursion_depth": (c_int, [c_void_p]),
    "rtl_scene_area_light_count": (c_int, [c_void_p]),
    "rtl_scene_image_texture_count": (c_int, [c_void_p]),
    "rtl_scene_release": (None, [c_void_p]),
    "rtl_scene_unsupported_count": (c_int, [c_void_p]),
    "rtl_scene_unsupported": (c_char_p, [c_void_p, c_int]),
    "rtl_scene_primitive_count": (ctypes.c_longlong, [c_void_p]),
    "rtl_scene_parse_ms": (c_double, [c_void_p]),
    "rtl_scene_light_count": (c_int, [c_void_p, c_char_p]),
    "rtl_scene_camera_count": (c_int, [c_void_p]),
    "rtl_scene_camera_find": (c_int, [c_void_p, c_char_p]),
    "rtl_scene_camera_id": (c_char_p, [c_void_p, c_int]),
    "rtl_scene_camera_image_name": (c_char_p, [c_void_p, c_int]),
    "rtl_scene_camera_width": (c_int, [c_void_p, c_int]),
    "rtl_scene_camera_height": (c_int, [c_void_p, c_int]),
    "rtl_scene_camera_samples": (c_int, [c_void_p, c_int]),
    "rtl_scene_camera_path_tracing": (c_int, [c_void_p, c_int]),
    "rtl_scene_commit": (c_int, [c_void_p, c_void_p]),
    "rtl_scene_build_ms": (c_double, [c_void_p]),
    "rtl_scene_layout_ms": (c_double, [c_void_p]),
    "rtl_scene_accel_note": (c_char_p, [c_void_p]),
    "rtl_scene_stat_count": (c_int, [c_void_p]),
    "rtl_scene_stat_name": (c_char_p, [c_void_p, c_int]),
    "rtl_scene_stat_value": (c_double, [c_void_p, c_int]),
    "rtl_scene_progress": (c_double, [c_void_p]),
    "rtl_scene_cancel": (None, [c_void_p]),
    "rtl_render": (c_void_p, [c_void_p, c_int, c_void_p]),
    "rtl_render_region": (c_void_p, [c_void_p, c_int, c_void_p, c_int, c_int, c_int, c_int]),
    "rtl_image_width": (c_int, [c_void_p]),
    "rtl_image_height": (c_int, [c_void_p]),
    "rtl_image_data": (ctypes.POINTER(ctypes.c_float), [c_void_p]),
    "rtl_image_render_ms": (c_double, [c_void_p]),
    "rtl_image_nonfinite_samples": (ctypes.c_longlong, [c_void_p]),
    "rtl_image_samples": (ctypes.POINTER(ctypes.c_float), [c_void_p]),
    "rtl_image_variance": (ctypes.POINTER(ctypes.c_float), [c_void_p]),
    "rtl_image_write": (c_int, [c_void_p, c_char_p]),
    "rtl_image_new": (c_void_p, [c_int, c_int, c_int]),
    "rtl_image_release": (None, [c_void_p]),
    "rtl_scene_camera_tonemap_count": (c_int, [c_void_p, c_int, c_void_p]),
    "rtl_scene_camera_tonemap_extension": (c_char_p, [c_void_p, c_int, c_void_p, c_int]),
    "rtl_image_tonemap": (c_void_p, [c_void_p, c_void_p, c_int, c_void_p, c_int]),
    "rtl_image_write_camera": (c_int, [c_void_p, c_void_p, c_int, c_void_p, c_char_p]),
    "rtl_render_heatmap": (c_void_p, [c_void_p, c_int, c_void_p, c_char_p, ctypes.POINTER(c_double)]),
    "rtl_bench": (c_int, [c_void_p, c_int, c_void_p, c_double, ctypes.POINTER(BenchResult)]),
}


def _candidates():
    if os.environ.get("RTLAB_LIBRARY"):
        yield Path(os.environ["RTLAB_LIBRARY"])
        return
    root = Path(__file__).resolve().parent.parent.parent
    for build in filter(None, (os.environ.get("RTLAB_BUILD_DIR"), "build")):
        yield (root / build / "librtlab.so") if not Path(build).is_absolute() else Path(build) / "librtlab.so"
    try:
        from . import _installed  # written by meson install
        yield Path(_installed.LIBDIR) / "librtlab.so"
    except ImportError:
        pass
    found = ctypes.util.find_library("rtlab")
    if found:
        yield Path(found)


def load():
    tried = []
    for path in _candidates():
        tried.append(str(path))
        if path.is_absolute() and not path.exists():
            continue
        try:
            lib = ctypes.CDLL(str(path))
        except OSError:
            continue
        for name, (restype, argtypes) in _PROTOTYPES.items():
            fn = getattr(lib, name)
            fn.restype, fn.argtypes = restype, argtypes
        lib.path = str(path)
        return lib
    raise ImportError("rtlab: cannot find librtlab.so (tried: " + ", ".join(tried) +
                      "); build it with `make build` or set RTLAB_LIBRARY")


lib = load()

"""rtlab: Python access to librtlab (ctypes) and the ablation harness.

    import rtlab
    with rtlab.Scene.load("scene.json") as scene:
        img = scene.render(accel="bvh-sah", threads=2)
"""
from .errors import RtlabError
from .scene import Camera, Image, Scene, accelerators, build_info, sequence, settings, version, write_image
from .sweep import sweep

__all__ = ["Camera", "Image", "RtlabError", "Scene", "accelerators", "build_info", "sequence", "settings", "sweep", "version",
           "write_image"]

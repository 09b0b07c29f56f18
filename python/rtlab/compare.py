"""Image comparison through OpenImageIO: what the ablation tables report.

Images are compared as the 8-bit PNGs a user would look at: radiance is
clamped and rounded exactly as librtlab's PNG writer does.
"""
import numpy as np
import OpenImageIO as oiio

# A channel off by more than 8 (of 255) counts as a pixel "off".
OFF_BY = 8


def to_bytes(radiance):
    """Radiance (0..255 units, float) to uint8 as rtl_image_write's PNG does:
    NaN and negatives to 0, 255 and above to 255, else rounded half up."""
    v = np.asarray(radiance, dtype=np.float32)
    out = np.floor(v + np.float32(0.5))
    out = np.where(v >= 255, 255, out)
    return np.where(v > 0, out, 0).astype(np.uint8)


def images(scene, settings):
    """Every camera of a loaded rtlab.Scene rendered with settings, as the
    8-bit images this module compares."""
    return [to_bytes(scene.render(cam.index, **settings)) for cam in scene.cameras]


def read_image(path):
    """An image file as H x W x 3 uint8 (alpha dropped)."""
    buf = oiio.ImageBuf(str(path))
    if buf.has_error:
        raise OSError(f"{path}: {buf.geterror()}")
    pixels = buf.get_pixels(oiio.UINT8)
    if pixels is None or pixels.size == 0:
        raise OSError(f"{path}: cannot read pixels")
    return np.ascontiguousarray(pixels[:, :, :3])


def write_image(path, pixels):
    pixels = np.ascontiguousarray(pixels)
    buf = oiio.ImageBuf(oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, oiio.UINT8))
    buf.set_pixels(oiio.ROI(), pixels)
    if not buf.write(str(path)):
        raise OSError(f"{path}: {buf.geterror()}")


def _buf(pixels):
    buf = oiio.ImageBuf(oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, oiio.UINT8))
    buf.set_pixels(oiio.ROI(), np.ascontiguousarray(pixels))
    return buf


def diff(a, b):
    """Compares two H x W x 3 uint8 images with ImageBufAlgo.compare:
    {"mae": mean absolute error in 0..255 units over all channels,
     "pct_off": % of pixels with a channel off by more than OFF_BY,
     "psnr": dB (inf when identical), "identical": bool}."""
    if a.shape != b.shape:
        raise ValueError(f"image sizes differ: {a.shape[1]}x{a.shape[0]} and {b.shape[1]}x{b.shape[0]}")
    thresh = (OFF_BY + 0.5) / 255.0
    r = oiio.ImageBufAlgo.compare(_buf(a), _buf(b), thresh, thresh)
    npixels = a.shape[0] * a.shape[1]
    identical = r.maxerror == 0
    return {"mae": r.meanerror * 255.0, "pct_off": 100.0 * r.nfail / npixels,
            "psnr": float("inf") if identical else r.PSNR, "identical": bool(identical)}

"""Image content parts for OpenAI-format vision messages.

    part = image_content_part(bgr_array)                    # numpy HxWx3 uint8, BGR (OpenCV / cv_bridge order)
    part = image_content_part(rgb_array, bgr=False)
    part = image_content_part(jpeg_bytes, mime="image/jpeg") # already encoded
    messages = [{"role": "user", "content": [{"type": "text", "text": "Is there a cup here?"}, part]}]

Arrays are encoded with OpenCV when importable, else Pillow, else a built-in PNG writer (stdlib zlib; the mime type
then becomes ``image/png``).  Grayscale (HxW) and 4-channel arrays are accepted.
"""
import base64
import struct
import zlib
from typing import Any, Dict, Optional

MIME_TYPES = ("image/jpeg", "image/png", "image/webp")


def _to_uint8_rgb(img: Any, bgr: bool):
    import numpy as np
    a = np.asarray(img)
    if a.ndim == 2:
        a = np.stack([a, a, a], axis=-1)
    if a.ndim != 3 or a.shape[2] not in (1, 3, 4):
        raise ValueError("image_content_part: expected an HxW, HxWx3 or HxWx4 array, got shape %s" % (a.shape,))
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    if a.shape[2] == 4:
        a = a[:, :, :3]
    if a.dtype != np.uint8:
        if a.dtype.kind == "f":
            a = np.clip(a * (255.0 if float(np.nanmax(a) if a.size else 0.0) <= 1.0 else 1.0), 0, 255)
        a = np.clip(a, 0, 255).astype(np.uint8)
    if bgr:
        a = a[:, :, ::-1]
    return np.ascontiguousarray(a)


def encode_png_rgb(rgb) -> bytes:
    """Minimal PNG (8-bit RGB, no filter) of an HxWx3 uint8 array; stdlib only."""
    h, w = int(rgb.shape[0]), int(rgb.shape[1])
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def encode_image(img: Any, mime: str = "image/jpeg", bgr: bool = True, quality: int = 90):
    """Encode an array to bytes; returns ``(bytes, mime actually used)``."""
    rgb = _to_uint8_rgb(img, bgr)
    try:
        import cv2
        ext = ".png" if mime == "image/png" else (".webp" if mime == "image/webp" else ".jpg")
        params = [int(cv2.IMWRITE_JPEG_QUALITY), int(quality)] if ext == ".jpg" else []
        ok, buf = cv2.imencode(ext, rgb[:, :, ::-1], params)
        if ok:
            return buf.tobytes(), ("image/jpeg" if ext == ".jpg" else mime)
    except ImportError:
        pass
    try:
        import io
        from PIL import Image
        fmt = {"image/png": "PNG", "image/webp": "WEBP"}.get(mime, "JPEG")
        bio = io.BytesIO()
        Image.fromarray(rgb).save(bio, format=fmt, **({"quality": int(quality)} if fmt == "JPEG" else {}))
        return bio.getvalue(), ("image/jpeg" if fmt == "JPEG" else mime)
    except ImportError:
        pass
    return encode_png_rgb(rgb), "image/png"


def image_content_part(image: Any, mime: str = "image/jpeg", bgr: bool = True,
                       detail: Optional[str] = None) -> Dict[str, Any]:
    """``{"type": "image_url", "image_url": {"url": "data:<mime>;base64,..."}}`` from an array or encoded bytes."""
    if mime not in MIME_TYPES:
        raise ValueError("image_content_part: mime must be one of %s, got '%s'" % (", ".join(MIME_TYPES), mime))
    if isinstance(image, (bytes, bytearray, memoryview)):
        data = bytes(image)
        if not data:
            raise ValueError("image_content_part: empty image bytes")
    else:
        data, mime = encode_image(image, mime, bgr)
    url = {"url": "data:%s;base64,%s" % (mime, base64.b64encode(data).decode("ascii"))}  # type: Dict[str, Any]
    if detail:
        url["detail"] = detail
    return {"type": "image_url", "image_url": url}

"""Images for requests and results: RGB arrays to data URLs (through the shared
:mod:`osmag_llm.llm.images` encoder: OpenCV, else Pillow, else a stdlib PNG writer) and
downscaling (OpenCV area averaging, else nearest neighbour with numpy)."""
import numpy as np

FORMATS = ('jpeg', 'png')


def mime_of(fmt):
    if fmt not in FORMATS:
        raise ValueError('unknown image format %r (jpeg or png)' % (fmt,))
    return 'image/' + fmt


def content_part(rgb, fmt='jpeg'):
    """An OpenAI ``image_url`` content part of an RGB array."""
    from osmag_llm.llm.images import image_content_part
    return image_content_part(np.ascontiguousarray(rgb), mime=mime_of(fmt), bgr=False)


def data_url(rgb, fmt='jpeg'):
    """``data:image/...;base64,...`` of an RGB array."""
    return content_part(rgb, fmt)['image_url']['url']


def downscale(image, max_side):
    """``image`` shrunk so that its longer side is at most ``max_side`` pixels; unchanged when
    already small enough or ``max_side <= 0``."""
    arr = np.asarray(image)
    h, w = arr.shape[:2]
    if max_side is None or max_side <= 0 or max(h, w) <= max_side:
        return arr
    scale = float(max_side) / max(h, w)
    nw, nh = max(1, int(round(w * scale))), max(1, int(round(h * scale)))
    try:
        import cv2
        return cv2.resize(arr, (nw, nh), interpolation=cv2.INTER_AREA)
    except ImportError:
        ys = np.minimum((np.arange(nh) / scale).astype(int), h - 1)
        xs = np.minimum((np.arange(nw) / scale).astype(int), w - 1)
        return arr[ys][:, xs]

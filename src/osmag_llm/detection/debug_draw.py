"""The debug image: the frame with every candidate box coloured by what became of it and a
label "name 0.83 yes" (text needs OpenCV; without it only the boxes are drawn)."""
import numpy as np

from .image_codec import downscale

COLOURS = {            # RGB
    'accepted': (0, 220, 0),
    'rejected': (230, 30, 30),
    'error': (230, 30, 230),
    'no_depth': (255, 160, 0),
    'skipped': (160, 160, 160),
}


def _rect(img, x1, y1, x2, y2, colour, t):
    h, w = img.shape[:2]
    x1, x2 = max(0, min(w - 1, x1)), max(0, min(w - 1, x2))
    y1, y2 = max(0, min(h - 1, y1)), max(0, min(h - 1, y2))
    img[y1:min(h, y1 + t), x1:x2 + 1] = colour
    img[max(0, y2 - t + 1):y2 + 1, x1:x2 + 1] = colour
    img[y1:y2 + 1, x1:min(w, x1 + t)] = colour
    img[y1:y2 + 1, max(0, x2 - t + 1):x2 + 1] = colour


def draw(rgb, candidates, max_side_px=640, title=''):
    """A copy of ``rgb`` (downscaled to ``max_side_px``) with the candidates drawn."""
    src = np.asarray(rgb)
    img = np.ascontiguousarray(downscale(src, max_side_px)).copy()
    s = float(img.shape[1]) / src.shape[1]
    try:
        import cv2
    except ImportError:
        cv2 = None
    for c in candidates:
        b = c.detection.box
        colour = COLOURS.get(c.status, COLOURS['skipped'])
        x1, y1, x2, y2 = int(b.x * s), int(b.y * s), int(b.x2 * s) - 1, int(b.y2 * s) - 1
        _rect(img, x1, y1, x2, y2, colour, 2)
        if cv2 is not None:
            verdict = {'accepted': 'yes', 'rejected': 'no', 'no_depth': 'no depth', 'error': 'error'}.get(c.status, '')
            text = '%s %.2f %s' % (c.detection.label, c.detection.confidence, verdict)
            cv2.putText(img, text.strip(), (x1 + 3, max(12, y1 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour, 1,
                        cv2.LINE_AA)
    if title and cv2 is not None:
        cv2.putText(img, title, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return img

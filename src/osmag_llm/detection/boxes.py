"""Pixel boxes and labelled detections, and cropping a box out of an image with a margin."""
from dataclasses import dataclass, field
from typing import Any, Dict


@dataclass(frozen=True)
class Box:
    """An axis-aligned pixel box: top-left corner ``(x, y)``, ``width`` x ``height`` pixels
    (the convention of ``sensor_msgs/RegionOfInterest``)."""

    x: int
    y: int
    width: int
    height: int

    @classmethod
    def from_xyxy(cls, x1, y1, x2, y2):
        """From corners (floats allowed; rounded outwards, swapped if given in the wrong order)."""
        import math
        lo_x, hi_x = (x1, x2) if x1 <= x2 else (x2, x1)
        lo_y, hi_y = (y1, y2) if y1 <= y2 else (y2, y1)
        x, y = int(math.floor(lo_x)), int(math.floor(lo_y))
        return cls(x, y, max(0, int(math.ceil(hi_x)) - x), max(0, int(math.ceil(hi_y)) - y))

    @property
    def x2(self):
        return self.x + self.width

    @property
    def y2(self):
        return self.y + self.height

    @property
    def area(self):
        return max(0, self.width) * max(0, self.height)

    @property
    def center(self):
        """The centre in pixel coordinates (floats)."""
        return (self.x + self.width / 2.0, self.y + self.height / 2.0)

    def xyxy(self):
        return (self.x, self.y, self.x2, self.y2)

    def clipped(self, image_width, image_height):
        """The part of the box inside a ``image_width`` x ``image_height`` image (may be empty)."""
        x1 = min(max(self.x, 0), image_width)
        y1 = min(max(self.y, 0), image_height)
        x2 = min(max(self.x2, 0), image_width)
        y2 = min(max(self.y2, 0), image_height)
        return Box(x1, y1, max(0, x2 - x1), max(0, y2 - y1))

    def expanded(self, margin, image_width=None, image_height=None):
        """Grown by ``margin`` x its size on every side (0.15 = 15 %), clipped to the image if given."""
        dx = int(round(self.width * margin))
        dy = int(round(self.height * margin))
        grown = Box(self.x - dx, self.y - dy, self.width + 2 * dx, self.height + 2 * dy)
        if image_width is not None and image_height is not None:
            return grown.clipped(image_width, image_height)
        return grown

    def scaled(self, sx, sy):
        """The box in an image scaled by ``sx`` horizontally and ``sy`` vertically."""
        return Box.from_xyxy(self.x * sx, self.y * sy, self.x2 * sx, self.y2 * sy)

    def shrunk_to(self, fraction):
        """The central part of the box, ``fraction`` of its width and height (at least 1 x 1 px)."""
        fraction = min(max(float(fraction), 0.0), 1.0)
        w = max(1, int(round(self.width * fraction)))
        h = max(1, int(round(self.height * fraction)))
        return Box(self.x + (self.width - w) // 2, self.y + (self.height - h) // 2, w, h)


def iou(a, b):
    """Intersection over union of two boxes (0 when either is empty)."""
    ix = max(0, min(a.x2, b.x2) - max(a.x, b.x))
    iy = max(0, min(a.y2, b.y2) - max(a.y, b.y))
    inter = ix * iy
    union = a.area + b.area - inter
    return float(inter) / union if union > 0 else 0.0


@dataclass
class Detection:
    """A labelled box proposed by a detector backend (``confidence`` in 0..1)."""

    label: str
    confidence: float
    box: Box
    source: str = ''
    extra: Dict[str, Any] = field(default_factory=dict)


def crop_with_margin(image, box, margin=0.15, min_size_px=0):
    """The pixels of ``box`` grown by ``margin`` (fraction of the box size per side) out of an
    ``H x W [x C]`` array, clipped to the image; the crop is grown further around its centre to
    at least ``min_size_px`` on each side where the image allows.  Returns ``(crop, crop_box)``
    (a copy, so the caller may keep it) or ``(None, empty box)`` when nothing is left."""
    h, w = int(image.shape[0]), int(image.shape[1])
    grown = box.expanded(margin, w, h)
    if min_size_px and grown.area > 0:
        cx, cy = grown.center
        gw = min(w, max(grown.width, int(min_size_px)))
        gh = min(h, max(grown.height, int(min_size_px)))
        x = int(round(cx - gw / 2.0))
        y = int(round(cy - gh / 2.0))
        x = min(max(x, 0), w - gw)
        y = min(max(y, 0), h - gh)
        grown = Box(x, y, gw, gh)
    if grown.area <= 0:
        return None, grown
    return image[grown.y:grown.y2, grown.x:grown.x2].copy(), grown


def normalize_label(text):
    """Lower case, single spaces, no articles / punctuation, naive singular: for label matching."""
    import re
    words = re.findall(r"[a-z0-9]+", (text or '').lower())
    words = [w for w in words if w not in ('a', 'an', 'the', 'some')]
    out = []
    for w in words:
        if len(w) > 3 and w.endswith('ies'):
            w = w[:-3] + 'y'
        elif len(w) > 3 and w.endswith('es') and w[-3] in 'sxz':
            w = w[:-2]
        elif len(w) > 2 and w.endswith('s') and not w.endswith('ss'):
            w = w[:-1]
        out.append(w)
    return ' '.join(out)


def label_matches(query, label):
    """True when every word of ``query`` occurs in ``label`` (after :func:`normalize_label`):
    "cup" matches "measuring cup" and "Cups"; "measuring cup" does not match "cup"."""
    q = normalize_label(query).split()
    lab = normalize_label(label).split()
    return bool(q) and all(word in lab for word in q)


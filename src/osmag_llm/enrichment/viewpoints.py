"""Keyframes -> viewpoint nodes: read camera poses, subsample, ask a VLM "What objects are in this image?", parse.

Keyframes file (docs/enrichment.md), in the **scan frame**: a JSON list (or ``{"keyframes": [...]}``) of

``image`` (str, required)
    image file (PNG / JPEG / WebP), relative to the keyframes file's folder.
``position`` ([x, y, z]) or ``x``, ``y``, ``z``
    the camera centre (z optional, default 0).  Not needed when ``pose`` is given.
heading: one of
    ``yaw`` (radians, CCW from the scan's +x), ``quaternion`` ([qx, qy, qz, qw], camera -> scan rotation) or
    ``pose`` (4 x 4 camera -> scan matrix, row-major list of rows, as ScanNet-style ``pose/*.txt`` files).
    With a rotation the heading is the camera's optical axis (+z of the camera, OpenCV convention) projected on
    the floor plane.
``id`` (str, optional), ``level`` (str, optional), ``observed`` (str or list, optional: an answer computed
before; used as is, without asking the VLM).

or a CSV file with a header row naming the same columns (``image,x,y,z,yaw`` or ``image,x,y,z,qx,qy,qz,qw``, plus
optional ``id``, ``level``, ``observed``).
"""
import csv
import io
import json
import logging
import math
import os
import re
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence

from .errors import EnrichInputError
from .instances import read_json
from .scan_alignment import wrap_angle

log = logging.getLogger("osmag_llm.enrichment")

IMAGE_MIME = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".webp": "image/webp"}


@dataclass
class Keyframe:
    kid: str
    image: str                  # absolute path
    x: float                    # scan frame
    y: float
    z: float
    yaw: float                  # scan frame, rad
    level: Optional[str] = None
    observed: Optional[str] = None


# ---- reading ----------------------------------------------------------------------------------------------------
def _f(v: Any, path: str, entry: str, fld: str) -> float:
    if isinstance(v, str):
        try:
            v = float(v)
        except ValueError:
            raise EnrichInputError(path, "must be a number, got '%s'" % v[:40], entry, fld)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise EnrichInputError(path, "must be a number, got %s" % json.dumps(v)[:40], entry, fld)
    if not math.isfinite(float(v)):
        raise EnrichInputError(path, "must be finite", entry, fld)
    return float(v)


def quaternion_to_matrix(qx: float, qy: float, qz: float, qw: float) -> List[List[float]]:
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if n < 1e-9:
        raise ValueError("zero quaternion")
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    return [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]


def heading_of_rotation(r: Sequence[Sequence[float]]) -> float:
    """Heading (rad, CCW from +x) of the camera's optical axis (+z column of the camera -> world rotation);
    a camera looking straight down uses the image's up direction (-y column) instead."""
    fx, fy = r[0][2], r[1][2]
    if math.hypot(fx, fy) < 1e-6:
        fx, fy = -r[0][1], -r[1][1]
    return math.atan2(fy, fx)


def read_keyframes(path: str) -> List[Keyframe]:
    """Parse a keyframes file (JSON or CSV, format above).  Raises :class:`EnrichInputError`."""
    if path.lower().endswith(".csv"):
        rows = _read_csv(path)
    else:
        doc = read_json(path, "keyframes")
        rows = doc.get("keyframes") if isinstance(doc, dict) else doc
        if not isinstance(rows, list):
            raise EnrichInputError(path, "expected a JSON list of keyframes or {\"keyframes\": [...]}")
    base = os.path.dirname(os.path.abspath(path))
    out = []  # type: List[Keyframe]
    for i, row in enumerate(rows):
        entry = "keyframe #%d" % i
        if not isinstance(row, dict):
            raise EnrichInputError(path, "must be an object {image, position, yaw | quaternion | pose}", entry)
        kid = str(row.get("id") or i).strip()
        entry = "keyframe #%d (id %s)" % (i, kid) if row.get("id") not in (None, "") else entry
        img = row.get("image")
        if not isinstance(img, str) or not img.strip():
            raise EnrichInputError(path, "missing or not a file name", entry, "image")
        img_path = os.path.join(base, img.strip())
        if os.path.splitext(img_path)[1].lower() not in IMAGE_MIME:
            raise EnrichInputError(path, "'%s': not a .png/.jpg/.jpeg/.webp file" % img, entry, "image")
        rot = None
        pos = None
        if row.get("pose") not in (None, ""):
            pose = row["pose"]
            if (not isinstance(pose, list) or len(pose) not in (3, 4)
                    or not all(isinstance(r, list) and len(r) == 4 for r in pose)):
                raise EnrichInputError(path, "must be a 4 x 4 (or 3 x 4) row-major matrix", entry, "pose")
            m = [[_f(v, path, entry, "pose") for v in r] for r in pose]
            rot = [r[:3] for r in m[:3]]
            pos = (m[0][3], m[1][3], m[2][3])
        if row.get("position") not in (None, ""):
            p = row["position"]
            if not isinstance(p, list) or len(p) not in (2, 3):
                raise EnrichInputError(path, "must be [x, y] or [x, y, z]", entry, "position")
            v = [_f(c, path, entry, "position") for c in p]
            pos = (v[0], v[1], v[2] if len(v) == 3 else 0.0)
        elif row.get("x") not in (None, "") or row.get("y") not in (None, ""):
            pos = (_f(row.get("x"), path, entry, "x"), _f(row.get("y"), path, entry, "y"),
                   _f(row["z"], path, entry, "z") if row.get("z") not in (None, "") else 0.0)
        if pos is None:
            raise EnrichInputError(path, "missing (give 'position' [x, y, z], 'x'/'y'/'z' or 'pose')", entry,
                                   "position")
        if row.get("yaw") not in (None, ""):
            yaw = _f(row["yaw"], path, entry, "yaw")
        elif row.get("quaternion") not in (None, "") or row.get("qw") not in (None, ""):
            q = row.get("quaternion")
            if q in (None, ""):
                q = [row.get("qx"), row.get("qy"), row.get("qz"), row.get("qw")]
            if not isinstance(q, list) or len(q) != 4:
                raise EnrichInputError(path, "must be [qx, qy, qz, qw]", entry, "quaternion")
            qv = [_f(c, path, entry, "quaternion") for c in q]
            try:
                yaw = heading_of_rotation(quaternion_to_matrix(*qv))
            except ValueError as e:
                raise EnrichInputError(path, str(e), entry, "quaternion")
        elif rot is not None:
            yaw = heading_of_rotation(rot)
        else:
            raise EnrichInputError(path, "missing heading (give 'yaw', 'quaternion' or 'pose')", entry, "yaw")
        level = row.get("level")
        level = str(level).strip() if level not in (None, "") else None
        obs = row.get("observed")
        if isinstance(obs, list):
            obs = ", ".join(str(o) for o in obs)
        obs = str(obs) if obs not in (None, "") else None
        out.append(Keyframe(kid, img_path, pos[0], pos[1], pos[2], wrap_angle(yaw), level, obs))
    return out


def _read_csv(path: str) -> List[Dict[str, Any]]:
    try:
        with open(path, encoding="utf-8", newline="") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise EnrichInputError(path, "cannot read the keyframes file: %s" % (getattr(e, "strerror", None) or e))
    rd = csv.DictReader(io.StringIO(text))
    if not rd.fieldnames or "image" not in [h.strip() for h in rd.fieldnames]:
        raise EnrichInputError(path, "a CSV keyframes file needs a header row with an 'image' column")
    return [{(k or "").strip(): (v.strip() if isinstance(v, str) else v) for k, v in r.items()} for r in rd]


def subsample(kfs: Sequence[Keyframe], min_dist_m: float = 0.5,
              min_angle_rad: float = math.radians(30)) -> List[Keyframe]:
    """Greedy, in file order: keep a keyframe unless a kept one is within ``min_dist_m`` **and** looks within
    ``min_angle_rad`` of the same heading (then it would show the same view)."""
    kept = []  # type: List[Keyframe]
    for k in kfs:
        dup = any(math.hypot(k.x - o.x, k.y - o.y) < min_dist_m and abs(wrap_angle(k.yaw - o.yaw)) < min_angle_rad
                  and k.level == o.level for o in kept)
        if not dup:
            kept.append(k)
    return kept


# ---- parsing the VLM's answer ------------------------------------------------------------------------------------
_PREFIX = re.compile(
    r"^\s*(?:(?:sure|certainly|okay|ok|yes)[,.!:]?\s*)?"
    r"(?:(?:here\s+(?:is|are)\s+(?:a\s+|the\s+)?(?:list\s+of\s+)?(?:the\s+)?(?:objects?|items?|things?)"
    r"(?:\s+(?:i\s+(?:can\s+)?see|visible|in\s+(?:this|the)\s+image))?\s*[:.]?)"
    r"|(?:in\s+(?:this|the)\s+(?:image|picture|photo)\s*,?\s*)?(?:i\s+(?:can\s+)?(?:see|observe|notice|spot)"
    r"|there\s+(?:is|are)|we\s+(?:can\s+)?see|the\s+(?:image|picture|photo)\s+(?:shows|contains|depicts|features)"
    r"|(?:this|the)\s+(?:image|picture|photo)\s+(?:shows|contains|depicts|features)|(?:the\s+)?objects?\s+"
    r"(?:in\s+(?:this|the)\s+image\s+)?(?:are|is|include)|visible\s+objects?\s*(?:are|:)|objects?\s*:))\s*",
    re.I)
_REFUSAL = re.compile(r"^\s*(?:i'?m\s+sorry|sorry|i\s+(?:can(?:no|')t|am\s+unable|cannot)|unable\s+to|as\s+an\s+ai"
                      r"|i\s+do\s+not\s+see|i\s+don'?t\s+see|no\s+image)", re.I)
_ITEM_LEAD = re.compile(r"^(?:[-*\u2022]+|\d+[.)]|\(?[a-z]\))\s*", re.I)
_ARTICLE = re.compile(r"^(?:also|a|an|the|some|several|many|few|a\s+few|a\s+couple\s+of|couple\s+of|one|two|three|four|"
                      r"five|six|seven|eight|nine|ten|\d+|multiple|various)\s+", re.I)
_NONE_ITEMS = {"none", "nothing", "n/a", "unknown", "no objects", "etc", "and so on", "others", "other objects",
               "other things", "things", "objects", "items", "other items", "more", "stuff"}
MAX_ITEM_WORDS = 4


def _strip_fences(text: str) -> str:
    t = text.strip()
    if t.startswith("```"):
        t = re.sub(r"^```[a-zA-Z]*\s*", "", t)
        t = re.sub(r"```\s*$", "", t)
    return t.strip()


def _json_items(text: str) -> Optional[List[str]]:
    if not text or text[0] not in "[{":
        return None
    try:
        doc = json.loads(text)
    except ValueError:
        return None
    if isinstance(doc, dict):
        for k in ("objects", "items", "observed_objects", "observed", "answer"):
            if k in doc:
                doc = doc[k]
                break
    if isinstance(doc, str):
        return [doc]
    if isinstance(doc, list):
        return [d if isinstance(d, str) else str(d.get("name", "")) if isinstance(d, dict) else str(d) for d in doc]
    return None


def _clean_item(s: str) -> str:
    s = _ITEM_LEAD.sub("", s.strip())
    s = re.sub(r"\s*\([^)]*\)", "", s)                    # "mug (white)" -> "mug"
    s = s.strip(" \t\"'`*_.:;!?[]{}").lower()
    s = re.sub(r"^and\s+", "", s)
    for _ in range(2):
        s = _ARTICLE.sub("", s)
    s = re.sub(r"\s+(?:on|in|at|near|next\s+to|behind|under|beside)\s+(?:the|a|an)\s+.*$", "", s)
    return " ".join(s.split())


def parse_object_list(text: str) -> Optional[List[str]]:
    """A VLM answer -> de-duplicated, lower-case object names (``None`` when nothing usable is in it: a refusal,
    an empty answer, only prose).  Accepts plain lists (commas, semicolons, new lines, bullets, "and"), JSON lists /
    ``{"objects": [...]}``, code fences and "I see ..."-style lead-ins."""
    if text is None:
        return None
    t = _strip_fences(str(text))
    if not t or _REFUSAL.match(t):
        return None
    items = _json_items(t)
    if items is None:
        t = re.sub(r"[.!]\s+(?=[A-Za-z])", "\n", t)         # sentences -> separate chunks
        t = "\n".join(_PREFIX.sub("", ln, count=1) for ln in t.splitlines())
        items = re.split(r"[,;\n]|\s+and\s+|\s+&\s+", t)
    out = []  # type: List[str]
    for it in items:
        s = _clean_item(it)
        if (not s or s in _NONE_ITEMS or len(s) < 2 or len(s.split()) > MAX_ITEM_WORDS
                or not re.search(r"[a-z]", s)):
            continue
        if s not in out:
            out.append(s)
    return out or None


# ---- the VLM ----------------------------------------------------------------------------------------------------
class VlmClient(object):
    """What objects are in this image?  ``observe`` returns the model's raw answer text; raises on failure
    (``osmag_llm.llm.ChatError`` or ``OSError``).  ``name`` goes into ``semantic_osmAG:source`` (``vlm:<name>``)."""

    name = "vlm"

    def observe(self, image_path: str) -> str:
        raise NotImplementedError


class OpenAIVlm(VlmClient):
    """A VLM behind an OpenAI-compatible chat server (``osmag_llm.llm.OpenAIChat``): one user message with the
    prompt text and the image as a ``data:`` URL."""

    def __init__(self, chat, prompt: str, max_tokens: int = 200):
        self.chat = chat
        self.prompt = prompt
        self.max_tokens = max_tokens
        self.name = getattr(getattr(chat, "cfg", None), "model", "vlm") or "vlm"

    def observe(self, image_path: str) -> str:
        from ..llm import image_content_part
        mime = IMAGE_MIME.get(os.path.splitext(image_path)[1].lower(), "image/png")
        with open(image_path, "rb") as f:
            data = f.read()
        if not data:
            raise OSError("%s: empty image file" % image_path)
        msg = {"role": "user", "content": [{"type": "text", "text": self.prompt}, image_content_part(data, mime=mime)]}
        return self.chat.complete([msg], max_tokens=self.max_tokens).text

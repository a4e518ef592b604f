"""An OpenAI-compatible vision-language model as the detector: it is asked (prompt
``config/prompts/ground_object.txt``) for the boxes of the object as JSON.

``box_format`` says how the model writes boxes: ``pixels`` (x1, y1, x2, y2 in the pixels of the
image sent, e.g. Qwen2.5-VL, GPT-4o when told the size), ``norm1000`` (x1, y1, x2, y2 in 0..1000,
e.g. Qwen2-VL), ``norm1000_yxyx`` (y1, x1, y2, x2 in 0..1000, Gemini) or ``norm1`` (0..1).
The image is downscaled to ``max_side_px`` before sending; boxes are scaled back.
"""
import os

from ..boxes import Box, Detection
from ..detector import Detector
from ..image_codec import FORMATS, content_part, downscale
from ..outcome import DetectorError

BOX_FORMATS = ('pixels', 'norm1000', 'norm1000_yxyx', 'norm1')
DEFAULT_PROMPT = ('Find every {object} in this image ({width} x {height} pixels). Answer with JSON only: '
                  '{"objects": [{"label": "{object}", "confidence": 0.9, "box": [x1, y1, x2, y2]}]} with the box '
                  'corners in pixels (x to the right, y down), or {"objects": []} if there is none.')
PROMPT_FILE = 'ground_object.txt'

SCHEMA = {
    'type': 'object',
    'properties': {
        'objects': {
            'type': 'array',
            'items': {
                'type': 'object',
                'properties': {
                    'label': {'type': 'string'},
                    'confidence': {'type': 'number'},
                    'box': {'type': 'array', 'items': {'type': 'number'}, 'minItems': 4, 'maxItems': 4},
                },
                'required': ['label', 'box'],
            },
        },
    },
    'required': ['objects'],
}


def parse_boxes(text, object_name, box_format, sent_size, scale, default_confidence=0.5):
    """Detections from the model's answer.  ``sent_size`` = (width, height) of the image sent,
    ``scale`` = original / sent.  Raises DetectorError when the answer holds no JSON or no list
    of objects; items without a usable box are skipped."""
    from osmag_llm.llm import NotJSON, extract_json
    try:
        js = extract_json(text)
    except NotJSON as exc:
        raise DetectorError('vlm_grounding: the answer is not JSON: %s' % exc)
    if isinstance(js, dict):
        for key in ('objects', 'boxes', 'detections', 'results'):
            if key in js:
                js = js[key]
                break
        else:
            js = [js] if any(k in js for k in ('box', 'bbox', 'bbox_2d')) else None
    if not isinstance(js, list):
        raise DetectorError('vlm_grounding: the answer has no list of objects')
    sw, sh = sent_size
    out = []
    for item in js:
        if not isinstance(item, dict):
            continue
        box = item.get('box', item.get('bbox', item.get('bbox_2d')))
        try:
            c = [float(v) for v in box]
        except (TypeError, ValueError):
            continue
        if len(c) != 4:
            continue
        if box_format == 'norm1000':
            c = [c[0] * sw / 1000.0, c[1] * sh / 1000.0, c[2] * sw / 1000.0, c[3] * sh / 1000.0]
        elif box_format == 'norm1000_yxyx':
            c = [c[1] * sw / 1000.0, c[0] * sh / 1000.0, c[3] * sw / 1000.0, c[2] * sh / 1000.0]
        elif box_format == 'norm1':
            c = [c[0] * sw, c[1] * sh, c[2] * sw, c[3] * sh]
        c = [v * scale for v in c]
        b = Box.from_xyxy(*c).clipped(int(round(sw * scale)), int(round(sh * scale)))
        if b.area <= 0:
            continue
        try:
            conf = float(item.get('confidence', item.get('score', default_confidence)))
        except (TypeError, ValueError):
            conf = default_confidence
        out.append(Detection(str(item.get('label') or object_name), min(max(conf, 0.0), 1.0), b, 'vlm_grounding'))
    return out


class VlmGroundingDetector(Detector):
    name = 'vlm_grounding'

    def __init__(self, chat_factory=None, prompt_file='', box_format='pixels', max_side_px=1024, image_format='jpeg',
                 max_tokens=512, default_confidence=0.5, prompt_dir='', **chat_options):
        super(VlmGroundingDetector, self).__init__()
        if box_format not in BOX_FORMATS:
            raise DetectorError('detector/vlm_grounding/box_format %r is not one of %s'
                                % (box_format, ', '.join(BOX_FORMATS)))
        if image_format not in FORMATS:
            raise DetectorError('detector/vlm_grounding/image_format %r is not one of %s'
                                % (image_format, ', '.join(FORMATS)))
        self.chat_factory = chat_factory
        self.prompt_file = prompt_file
        self.prompt_dir = prompt_dir
        self.box_format = box_format
        self.max_side_px = int(max_side_px)
        self.image_format = image_format
        self.max_tokens = int(max_tokens) if max_tokens else None
        self.default_confidence = float(default_confidence)
        self.chat_options = dict(chat_options)
        self.chat_options.setdefault('response_format', 'auto')
        self._chat = None
        self._prompt = DEFAULT_PROMPT

    def _load(self):
        from ..verifier import load_prompt, make_chat
        path = self.prompt_file or (os.path.join(self.prompt_dir, PROMPT_FILE) if self.prompt_dir else '')
        try:
            self._prompt = load_prompt(path, PROMPT_FILE, DEFAULT_PROMPT)
        except ValueError as exc:
            raise DetectorError(str(exc))
        try:
            self._chat = (self.chat_factory or make_chat)(self.chat_options)
        except (ValueError, TypeError) as exc:
            raise DetectorError('bad detector/vlm_grounding parameters: %s' % exc)

    def _detect(self, capture, object_name):
        from osmag_llm.llm import ChatError
        from ..verifier import fill_prompt
        img = downscale(capture.rgb, self.max_side_px)
        sh, sw = img.shape[:2]
        scale = float(capture.rgb.shape[1]) / sw
        messages = [{'role': 'user', 'content': [
            {'type': 'text', 'text': fill_prompt(self._prompt, object_name, width=sw, height=sh)},
            content_part(img, self.image_format),
        ]}]
        try:
            reply = self._chat.complete(messages, json_schema=SCHEMA, max_tokens=self.max_tokens)
        except ChatError as exc:
            raise DetectorError('vlm_grounding request failed: %s: %s' % (type(exc).__name__, exc))
        return parse_boxes(reply.text, object_name, self.box_format, (sw, sh), scale, self.default_confidence)

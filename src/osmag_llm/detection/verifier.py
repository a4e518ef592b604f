"""VLM verification of detector boxes: crop each box with a margin and ask an
OpenAI-compatible vision model "Is there a {object} here? Answer yes or no." (the prompt of
``config/prompts/verify_object.txt``), parse the yes / no robustly.

Backends (``verifier/backend``): ``openai`` (the shared :mod:`osmag_llm.llm` client), ``none``
(trust the detector) and ``ground_truth`` (the simulator's visible boxes, wrong with a
configurable probability).  The selection among candidates (stop at the first confirmed box or
keep the best; at most ``max_crops_per_view`` per view) is the search's (:mod:`.search`).
"""
import json
import logging
import os
import random
import re
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional

from ..resources import source_root
from .boxes import crop_with_margin, iou, label_matches
from .image_codec import FORMATS, content_part, downscale
from .outcome import DetectionFailure, VerifierError

log = logging.getLogger('osmag_llm.detection.verifier')

DEFAULT_PROMPT = 'Is there a {object} here? Answer yes or no.'
PROMPT_FILE = 'verify_object.txt'
BACKENDS = ('openai', 'none', 'ground_truth')
UNCLEAR_POLICIES = ('reject', 'accept')


def default_prompt_dir():
    """``config/prompts`` of the source tree (the ROS layer passes the installed one)."""
    return os.path.join(source_root(), 'config', 'prompts')


def load_prompt(path='', name=PROMPT_FILE, default=DEFAULT_PROMPT):
    """The prompt template in ``path`` (lines starting with ``#`` are comments).  With an empty
    ``path``: ``config/prompts/<name>`` of the source tree if it exists, else ``default``.
    A ``path`` that does not exist raises ValueError naming it."""
    if not path:
        candidate = os.path.join(default_prompt_dir(), name)
        if not os.path.isfile(candidate):
            return default
        path = candidate
    try:
        with open(os.path.expanduser(path)) as f:
            lines = [line.rstrip('\n') for line in f if not line.lstrip().startswith('#')]
    except (IOError, OSError) as exc:
        raise ValueError('cannot read prompt file %s: %s' % (path, exc))
    text = '\n'.join(lines).strip()
    if not text:
        raise ValueError('prompt file %s is empty' % path)
    return text


def fill_prompt(template, object_name, **fields):
    """``{object}`` (and any ``{field}`` given) replaced; other braces are left alone."""
    out = template.replace('{object}', object_name)
    for k, v in fields.items():
        out = out.replace('{%s}' % k, str(v))
    return out


_YES = frozenset(['yes', 'y', 'yeah', 'yep', 'yup', 'true', 'correct', 'affirmative', 'positive'])
_NO = frozenset(['no', 'n', 'nope', 'false', 'incorrect', 'negative'])
_JSON_KEYS = ('answer', 'result', 'verdict', 'present', 'visible', 'is_present', 'exists')


def parse_yes_no(text):
    # type: (Optional[str]) -> Optional[bool]
    """True for a yes, False for a no, None when the answer says neither (or both).

    Accepts "Yes", "yes.", "**No**", "Answer: yes", "No, it is a mug.", "There is no cup.",
    ``{"answer": "yes"}`` / ``{"present": true}``, answers in a ``<think>`` wrapper, and the
    Chinese 是 / 有 / 对 vs 不 / 没 / 否 / 无 at the start.  The first word decides when it is a yes
    or no word; otherwise a single kind of yes / no word anywhere decides.
    """
    if text is None:
        return None
    s = re.sub(r'<think>.*?</think>', '', str(text), flags=re.S).strip().lower()
    if not s:
        return None
    if s[:1] in '{[':
        try:
            js = json.loads(s)
        except ValueError:
            js = None
        if isinstance(js, list) and js:
            js = js[0]
        if isinstance(js, dict):
            for k in _JSON_KEYS:
                if k in js:
                    v = js[k]
                    if isinstance(v, bool):
                        return v
                    return parse_yes_no(str(v))
            return None
        if isinstance(js, bool):
            return js
    stripped = s.lstrip(' \t\n*_`"\'>#-:.([')
    if stripped[:1] in (u'\u662f', u'\u6709', u'\u5bf9'):          # 是 有 对
        return True
    if stripped[:1] in (u'\u4e0d', u'\u6ca1', u'\u5426', u'\u65e0'):  # 不 没 否 无
        return False
    words = re.findall(r'[a-z]+', s)
    if not words:
        return None
    for w in words[:3]:
        if w in ('answer', 'final', 'is'):   # "Answer: yes", "Final answer: no"
            continue
        if w in _YES:
            return True
        if w in _NO:
            return False
        break
    has_yes = any(w in ('yes', 'yeah', 'yep') for w in words)
    has_no = any(w in ('no', 'nope') for w in words)
    if has_yes != has_no:
        return has_yes
    return None


@dataclass
class Verdict:
    """The verifier's decision on one candidate: ``accepted``, the model's ``answer`` (trimmed),
    what it parsed to (True / False / None), an ``error`` (when the request failed and the policy
    was to reject), and ``latency_s``."""

    accepted: bool
    answer: str = ''
    parsed: Optional[bool] = None
    error: str = ''
    latency_s: float = 0.0


class Verifier(object):
    name = 'verifier'

    def load(self):
        """Check configuration; raises VerifierError."""

    def verify(self, capture, detection, object_name):
        # type: (Any, Any, str) -> Verdict
        """Does ``detection.box`` of ``capture.rgb`` show ``object_name``?  Raises VerifierError."""
        raise NotImplementedError

    def close(self):
        pass


class NoneVerifier(Verifier):
    """Trusts the detector: every box is accepted."""

    name = 'none'

    def verify(self, capture, detection, object_name):
        return Verdict(True, 'not verified (verifier backend none)', True)


class OpenAIVerifier(Verifier):
    """Asks an OpenAI-compatible vision model about each crop.  ``chat`` has
    ``complete(messages, json_schema=None, max_tokens=None) -> reply`` with ``reply.text``
    (:class:`osmag_llm.llm.OpenAIChat`)."""

    name = 'openai'

    def __init__(self, chat, prompt=DEFAULT_PROMPT, crop_margin=0.15, min_crop_px=64, max_side_px=512,
                 image_format='jpeg', max_tokens=10, on_unclear='reject'):
        if on_unclear not in UNCLEAR_POLICIES:
            raise VerifierError('verifier/on_unclear %r is not one of %s' % (on_unclear, ', '.join(UNCLEAR_POLICIES)))
        if image_format not in FORMATS:
            raise VerifierError('verifier/openai/image_format %r is not one of %s' % (image_format, ', '.join(FORMATS)))
        self.chat = chat
        self.prompt = prompt
        self.crop_margin = float(crop_margin)
        self.min_crop_px = int(min_crop_px)
        self.max_side_px = int(max_side_px)
        self.image_format = image_format
        self.max_tokens = int(max_tokens) if max_tokens else None
        self.on_unclear = on_unclear

    def messages(self, crop, object_name):
        """The chat request for one crop: the question, then the image."""
        return [{'role': 'user', 'content': [
            {'type': 'text', 'text': fill_prompt(self.prompt, object_name)},
            content_part(crop, self.image_format),
        ]}]

    def crop(self, capture, detection):
        crop, _ = crop_with_margin(capture.rgb, detection.box, self.crop_margin, self.min_crop_px)
        if crop is None:
            return None
        return downscale(crop, self.max_side_px)

    def verify(self, capture, detection, object_name):
        from osmag_llm.llm import ChatError
        crop = self.crop(capture, detection)
        if crop is None:
            return Verdict(False, '', None, 'the box %s is outside the image' % (detection.box,))
        t0 = time.monotonic()
        try:
            reply = self.chat.complete(self.messages(crop, object_name), max_tokens=self.max_tokens)
        except ChatError as exc:
            raise VerifierError('verifier request failed: %s: %s' % (type(exc).__name__, exc))
        text = ' '.join(str(reply.text or '').split())[:200]
        parsed = parse_yes_no(reply.text)
        accepted = parsed if parsed is not None else (self.on_unclear == 'accept')
        if parsed is None:
            log.info('verifier: unclear answer %r for %r; %s', text, object_name,
                     'accepted' if accepted else 'rejected')
        return Verdict(bool(accepted), text, parsed, '', time.monotonic() - t0)


class GroundTruthVerifier(Verifier):
    """Accepts a box when the simulator sees an object with a matching label overlapping it
    (IoU >= ``min_iou``), and answers wrongly with probability ``error_rate`` (a seeded RNG)."""

    name = 'ground_truth'

    def __init__(self, query=None, error_rate=0.0, seed=0, min_iou=0.3, service='visible_objects', timeout_s=2.0):
        if not 0.0 <= float(error_rate) <= 1.0:
            raise VerifierError('verifier/ground_truth/error_rate %r is not in [0, 1]' % (error_rate,))
        self.query = query
        self.error_rate = float(error_rate)
        self.min_iou = float(min_iou)
        self.service = service
        self.timeout_s = float(timeout_s)
        self._rng = random.Random(seed)

    def load(self):
        if self.query is None:
            raise VerifierError('verifier backend ground_truth needs the %s service client (run it in the ROS node)'
                                % self.service)

    def verify(self, capture, detection, object_name):
        self.load()
        try:
            visible = self.query(capture)
        except DetectionFailure as exc:
            raise VerifierError(str(exc))
        except Exception as exc:  # noqa: BLE001
            raise VerifierError('ground truth service %s failed: %s: %s' % (self.service, type(exc).__name__, exc))
        truth = any(label_matches(object_name, v.label) and iou(v.box, detection.box) >= self.min_iou
                    for v in visible)
        flipped = self._rng.random() < self.error_rate
        answer = truth != flipped
        return Verdict(answer, '%s (ground truth%s)' % ('yes' if answer else 'no', ', flipped' if flipped else ''),
                       answer)


def make_chat(options):
    """An :class:`osmag_llm.llm.OpenAIChat` from ``options`` (keys of
    :class:`osmag_llm.llm.ChatConfig`; an unknown key raises ValueError naming it)."""
    from osmag_llm.llm import ChatConfig, OpenAIChat
    return OpenAIChat(ChatConfig.from_dict(dict(options)))


_OPENAI_OWN = ('prompt_file', 'min_crop_px', 'max_side_px', 'image_format', 'max_tokens')


def create_verifier(backend, options=None, ground_truth=None, chat_factory=None, on_unclear='reject',
                    crop_margin=0.15, prompt_dir=''):
    # type: (str, Optional[Dict[str, Any]], Optional[Callable], Optional[Callable], str, float, str) -> Verifier
    """The verifier ``backend`` with its ``verifier/<backend>`` ``options``.  ``ground_truth``:
    the visible-objects query for the ground_truth backend; ``chat_factory(options)`` builds the
    chat client (default :func:`make_chat`); ``prompt_dir``: where ``verify_object.txt`` is when
    ``prompt_file`` is empty.  Raises VerifierError for bad configuration."""
    opts = dict(options or {})
    if backend == 'none':
        return NoneVerifier()
    if backend == 'ground_truth':
        try:
            return GroundTruthVerifier(query=ground_truth, **opts)
        except TypeError as exc:
            raise VerifierError('bad verifier/ground_truth parameters: %s' % exc)
    if backend != 'openai':
        raise VerifierError('unknown verifier backend %r (one of %s)' % (backend, ', '.join(BACKENDS)))
    prompt_file = opts.get('prompt_file') or ''
    if not prompt_file and prompt_dir:
        prompt_file = os.path.join(prompt_dir, PROMPT_FILE)
    try:
        prompt = load_prompt(prompt_file)
    except ValueError as exc:
        raise VerifierError(str(exc))
    chat_opts = dict((k, v) for k, v in opts.items() if k not in _OPENAI_OWN)
    chat_opts.setdefault('response_format', 'text')
    try:
        chat = (chat_factory or make_chat)(chat_opts)
    except (ValueError, TypeError) as exc:
        raise VerifierError('bad verifier/openai parameters: %s' % exc)
    own = dict((k, opts[k]) for k in _OPENAI_OWN if k in opts and k != 'prompt_file')
    own['crop_margin'] = crop_margin
    return OpenAIVerifier(chat, prompt=prompt, on_unclear=on_unclear, **own)


__all__ = ['Verdict', 'Verifier', 'NoneVerifier', 'OpenAIVerifier', 'GroundTruthVerifier', 'parse_yes_no',
           'load_prompt', 'fill_prompt', 'create_verifier', 'make_chat', 'DEFAULT_PROMPT']

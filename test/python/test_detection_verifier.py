"""The VLM verifier (osmag_llm.detection.verifier) against a local HTTP server speaking the
OpenAI chat-completions API (osmag_llm.testing.fake_openai), with a real offline photo
(scikit-image's coffee(): an espresso cup on a saucer with a spoon)."""
import base64
import io
import logging
import os

import numpy as np
import pytest

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.boxes import Box, Detection
from osmag_llm.detection.config import load_config
from osmag_llm.detection.interfaces import Capture, IdentityTransformer
from osmag_llm.detection.verifier import (DEFAULT_PROMPT, GroundTruthVerifier, NoneVerifier, OpenAIVerifier,
                                          create_verifier, default_prompt_dir, load_prompt, parse_yes_no)
from osmag_llm.testing.fake_openai import FakeOpenAIServer

CUP = Box(170, 15, 240, 290)
SPOON = Box(325, 65, 100, 260)
TABLE = Box(480, 20, 110, 120)
SECRET = 'sk-osmag-test-0123456789-SECRET-KEY'


@pytest.fixture(scope='module')
def coffee():
    data = pytest.importorskip('skimage.data')
    return data.coffee()


def capture_of(rgb, depth_m=1.0):
    h, w = rgb.shape[:2]
    depth = np.full((h, w), depth_m, np.float32)
    return Capture(rgb, depth, [500.0, 0, w / 2.0, 0, 500.0, h / 2.0, 0, 0, 1], 'cam', 1.0)


def decode(url):
    assert url.startswith('data:image/')
    mime, b64 = url[5:].split(';base64,')
    raw = base64.b64decode(b64)
    try:
        import cv2
        img = cv2.imdecode(np.frombuffer(raw, np.uint8), 1)[:, :, ::-1]
    except ImportError:
        from PIL import Image
        img = np.asarray(Image.open(io.BytesIO(raw)).convert('RGB'))
    return mime, img


def openai_verifier(server, **opts):
    o = {'base_url': server.base_url, 'model': 'fake-vlm', 'timeout_s': 2.0, 'max_retries': 0,
         'retry_backoff_s': 0.0}
    o.update(opts)
    return create_verifier('openai', o, crop_margin=0.15)


# ------------------------------------------------------------------ parsing
@pytest.mark.parametrize('text,want', [
    ('Yes', True), ('yes.', True), ('YES!', True), ('**Yes**', True), ('Yes, there is a cup.', True),
    ('Answer: yes', True), ('Final answer: No', False), ('No', False), ('no.', False),
    ('No, it is a mug.', False), ('There is no cup in the image.', False), ('Yeah', True), ('Nope', False),
    ('{"answer": "yes"}', True), ('{"answer": "no"}', False), ('{"present": true}', True),
    ('```\nyes\n```', True), ('<think>the cup is left... no wait</think>Yes', True), ('true', True),
    (u'\u662f\u7684', True), (u'\u4e0d\u662f', False), (u'\u6ca1\u6709', False),
    ('', None), ('   ', None), (None, None), ('I like turtles', None), ('Maybe', None),
    ('I cannot tell whether the answer is yes or no', None), ('Not sure', None), ('{"foo": 1}', None),
])
def test_parse_yes_no(text, want):
    assert parse_yes_no(text) is want


def test_prompt_file_is_the_issue_prompt():
    assert load_prompt() == DEFAULT_PROMPT == 'Is there a {object} here? Answer yes or no.'
    assert os.path.isfile(os.path.join(default_prompt_dir(), 'verify_object.txt'))


def test_prompt_file_comments_and_errors(tmp_path):
    p = tmp_path / 'p.txt'
    p.write_text('# a comment\nIs a {object} in the crop? Say yes or no.\n')
    assert load_prompt(str(p)) == 'Is a {object} in the crop? Say yes or no.'
    with pytest.raises(ValueError, match='nope.txt'):
        load_prompt(str(tmp_path / 'nope.txt'))
    with pytest.raises(oc.VerifierError, match='nope.txt'):
        create_verifier('openai', {'prompt_file': str(tmp_path / 'nope.txt')})


def test_create_verifier_rejects_bad_configuration():
    with pytest.raises(oc.VerifierError, match='unknown verifier backend'):
        create_verifier('oracle')
    with pytest.raises(oc.VerifierError, match='bogus'):
        create_verifier('openai', {'bogus': 1})
    with pytest.raises(oc.VerifierError, match='error_rate'):
        create_verifier('ground_truth', {'error_rate': 1.5})
    with pytest.raises(oc.VerifierError, match='image_format'):
        create_verifier('openai', {'image_format': 'bmp'})


# ------------------------------------------------------------------ against the fake server
def test_request_shape(coffee, monkeypatch):
    monkeypatch.setenv('OPENAI_API_KEY', SECRET)
    with FakeOpenAIServer([{'content': 'Yes.'}]) as srv:
        v = openai_verifier(srv)
        verdict = v.verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'espresso cup')
        assert verdict.accepted and verdict.parsed is True and verdict.answer == 'Yes.'
        assert len(srv.requests) == 1
        req = srv.requests[0]
        assert req['path'] == '/v1/chat/completions'
        assert req['headers'].get('Authorization') == 'Bearer ' + SECRET   # the key is sent ...
        body = req['json']
        assert body['model'] == 'fake-vlm' and body['max_tokens'] == 10 and body['temperature'] == 0.0
        assert 'response_format' not in body
        (msg,) = body['messages']
        assert msg['role'] == 'user'
        text, image = msg['content']
        assert text == {'type': 'text', 'text': 'Is there a espresso cup here? Answer yes or no.'}
        assert image['type'] == 'image_url'
        mime, img = decode(image['image_url']['url'])
        assert mime == 'image/jpeg'
        # the crop: the box grown by 15 % per side (36 px, 44 px), clipped to the image (400 x 600)
        assert img.shape == (349, 312, 3)
        assert abs(float(img.astype(float).mean()) - float(coffee[0:349, 134:446].astype(float).mean())) < 3.0


def test_large_crops_are_downscaled(coffee):
    with FakeOpenAIServer([{'content': 'no'}]) as srv:
        v = openai_verifier(srv, max_side_px=128, image_format='png')
        verdict = v.verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'cup')
        assert not verdict.accepted and verdict.parsed is False
        mime, img = decode(srv.chat_requests[0]['messages'][0]['content'][1]['image_url']['url'])
        assert mime == 'image/png' and max(img.shape[:2]) == 128


def test_small_boxes_get_a_minimum_crop(coffee):
    with FakeOpenAIServer([{'content': 'yes'}]) as srv:
        openai_verifier(srv, min_crop_px=64).verify(capture_of(coffee), Detection('cup', 0.7, Box(5, 5, 10, 10)), 'x')
        _, img = decode(srv.chat_requests[0]['messages'][0]['content'][1]['image_url']['url'])
        assert img.shape[:2] == (64, 64)


def test_yes_no_garbage(coffee):
    with FakeOpenAIServer([{'content': 'No, that is a spoon.'}, {'content': 'I like turtles'},
                           {'content': 'I like turtles'}]) as srv:
        v = openai_verifier(srv)
        cap = capture_of(coffee)
        no = v.verify(cap, Detection('cup', 0.7, SPOON), 'cup')
        assert not no.accepted and no.parsed is False
        garbage = v.verify(cap, Detection('cup', 0.7, CUP), 'cup')
        assert not garbage.accepted and garbage.parsed is None and garbage.answer == 'I like turtles'
        lenient = create_verifier('openai', {'base_url': srv.base_url, 'model': 'm', 'max_retries': 0},
                                  on_unclear='accept')
        assert lenient.verify(cap, Detection('cup', 0.7, CUP), 'cup').accepted


def test_garbage_body_is_a_verifier_error(coffee):
    with FakeOpenAIServer([{'raw_body': '<html>gateway</html>', 'content_type': 'text/html'}]) as srv:
        with pytest.raises(oc.VerifierError, match='ChatBadResponse'):
            openai_verifier(srv).verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'cup')


def test_timeout_is_a_verifier_error(coffee):
    with FakeOpenAIServer([{'content': 'yes', 'delay_s': 2.0}]) as srv:
        with pytest.raises(oc.VerifierError, match='ChatTimeout'):
            openai_verifier(srv, timeout_s=0.4).verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'cup')


def test_http_500_is_retried_then_a_verifier_error(coffee):
    with FakeOpenAIServer([{'status': 500}, {'status': 500}]) as srv:
        with pytest.raises(oc.VerifierError, match='HTTP 500'):
            openai_verifier(srv, max_retries=1).verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'cup')
        assert len(srv.chat_requests) == 2
    with FakeOpenAIServer([{'status': 500}, {'content': 'yes'}]) as srv:
        assert openai_verifier(srv, max_retries=1).verify(capture_of(coffee), Detection('cup', 0.7, CUP), 'c').accepted


class _Head(object):
    def current_pan(self):
        return 0.0

    def limits(self):
        return (-1.57, 1.57)

    def move_to(self, view, timeout_s, should_stop):
        return 0.0


class _Camera(object):
    def __init__(self, rgb):
        self.rgb = rgb

    def capture(self, not_before, timeout_s, should_stop):
        return capture_of(self.rgb, 0.8)

    def deproject(self, u, v, z, capture):
        from osmag_llm.detection.depth3d import deproject
        return deproject(u, v, z, capture.K)


class _Detector(object):
    name = 'scripted'

    def load(self):
        pass

    def detect(self, capture, object_name):
        return [Detection('cup', 0.9, SPOON), Detection('cup', 0.6, CUP), Detection('cup', 0.3, TABLE)]


def _search(rgb, verifier, **over):
    from osmag_llm.detection.search import DetectionSearch
    cfg = load_config({'verifier': over, 'camera': {'capture_delay_s': 0.0}})
    return DetectionSearch(_Head(), _Camera(rgb), _Detector(), verifier, IdentityTransformer(), cfg)


def test_search_stops_at_the_first_confirmed_box(coffee):
    with FakeOpenAIServer([{'content': 'No.'}, {'content': 'Yes.'}, {'content': 'Yes.'}]) as srv:
        r = _search(coffee, openai_verifier(srv)).run('cup', [0.0])
        assert r.found and r.box == CUP and r.verifier_answer == 'Yes.' and r.confidence == pytest.approx(0.6)
        assert len(srv.chat_requests) == 2
        assert [c.status for c in r.candidates] == ['rejected', 'accepted', 'skipped']
        assert r.position[2] == pytest.approx(0.8)
        assert r.crop.shape[:2] == (349, 312)


def test_search_with_every_box_rejected(coffee):
    with FakeOpenAIServer([{'content': 'no'}]) as srv:
        r = _search(coffee, openai_verifier(srv), max_crops_per_view=2).run('cup', [0.0])
        assert r.outcome == oc.NOT_FOUND and r.action_state == 'SUCCEEDED'
        assert len(srv.chat_requests) == 2 and '2 rejected by the verifier' in r.message


def test_search_verifier_server_down(coffee):
    with FakeOpenAIServer([{'status': 503}]) as srv:
        r = _search(coffee, openai_verifier(srv)).run('cup', [0.0])
        assert r.outcome == oc.VERIFIER_ERROR and r.action_state == 'ABORTED' and 'HTTP 503' in r.message
        r = _search(coffee, openai_verifier(srv), on_error='reject').run('cup', [0.0])
        assert r.outcome == oc.NOT_FOUND


def test_api_key_is_never_logged(coffee, monkeypatch, caplog, capsys):
    monkeypatch.setenv('OPENAI_API_KEY', SECRET)
    caplog.set_level(logging.DEBUG)
    seen = []
    with FakeOpenAIServer([{'status': 500}, {'status': 401}, {'content': 'garbage answer'},
                           {'content': 'yes', 'delay_s': 1.0}, {'raw_body': 'not json'}, {'content': 'yes'}]) as srv:
        v = openai_verifier(srv, max_retries=1, timeout_s=0.5)
        cap = capture_of(coffee)
        for _ in range(5):
            try:
                seen.append(repr(v.verify(cap, Detection('cup', 0.7, CUP), 'cup')))
            except oc.VerifierError as exc:
                seen.append(str(exc))
        r = _search(coffee, v).run('cup', [0.0])
        seen.append(r.message)
        seen.append(repr(v.chat))
        auth = [req['headers'].get('Authorization') for req in srv.requests]
    out = capsys.readouterr()
    assert any(a == 'Bearer ' + SECRET for a in auth)          # it was used ...
    for text in [caplog.text, out.out, out.err] + seen:
        assert SECRET not in text                                # ... but never shown
        assert SECRET[-10:] not in text
    assert 'HTTP 500' in caplog.text                             # the retry was logged
    assert 'HTTP 401' in ' '.join(seen) and 'OPENAI_API_KEY' in ' '.join(seen)


# ------------------------------------------------------------------ none / ground truth
def test_none_verifier_accepts():
    v = NoneVerifier()
    assert v.verify(None, Detection('cup', 0.1, CUP), 'cup').accepted


def test_ground_truth_verifier_iou_label_and_error_rate():
    visible = [Detection('coffee cup', 1.0, CUP), Detection('spoon', 1.0, SPOON)]
    v = GroundTruthVerifier(query=lambda cap: visible)
    assert v.verify(None, Detection('cup', 0.5, Box(175, 20, 230, 280)), 'cup').accepted
    assert not v.verify(None, Detection('cup', 0.5, SPOON), 'cup').accepted      # a spoon there
    assert not v.verify(None, Detection('cup', 0.5, TABLE), 'cup').accepted      # nothing there
    always_wrong = GroundTruthVerifier(query=lambda cap: visible, error_rate=1.0)
    w = always_wrong.verify(None, Detection('cup', 0.5, CUP), 'cup')
    assert not w.accepted and 'flipped' in w.answer
    half = GroundTruthVerifier(query=lambda cap: visible, error_rate=0.3, seed=7)
    wrong = sum(not half.verify(None, Detection('cup', 0.5, CUP), 'cup').accepted for _ in range(400))
    assert 80 < wrong < 160
    with pytest.raises(oc.VerifierError, match='service'):
        GroundTruthVerifier().verify(None, Detection('cup', 0.5, CUP), 'cup')

    def broken(cap):
        raise RuntimeError('service call failed: unable to connect')
    with pytest.raises(oc.VerifierError, match='unable to connect'):
        GroundTruthVerifier(query=broken).verify(None, Detection('cup', 0.5, CUP), 'cup')


def test_openai_verifier_direct_construction():
    v = OpenAIVerifier(chat=None)
    assert v.prompt == DEFAULT_PROMPT and v.max_tokens == 10
    with pytest.raises(oc.VerifierError):
        OpenAIVerifier(chat=None, on_unclear='maybe')

"""Detector backends (osmag_llm.detection.backends): every loading path ends in a
DetectorError naming the missing package / file / variable, never a crash; the backends'
request / result handling against local fakes (fake modules for ultralytics / transformers, a
local DINO-X HTTP server, the fake OpenAI server for vlm_grounding)."""
import json
import os
import subprocess
import sys
import threading
import types
from http.server import BaseHTTPRequestHandler, HTTPServer

import numpy as np
import pytest

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.boxes import Box, Detection
from osmag_llm.detection.detector import BACKENDS, create_detector
from osmag_llm.detection.interfaces import Capture
from osmag_llm.detection.search import DetectionSearch
from osmag_llm.testing.fake_openai import FakeOpenAIServer

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def capture(w=200, h=100):
    rgb = np.zeros((h, w, 3), np.uint8)
    rgb[20:60, 50:100] = (200, 20, 20)
    return Capture(rgb, np.ones((h, w), np.float32), [100.0, 0, w / 2.0, 0, 100.0, h / 2.0, 0, 0, 1], 'cam', 1.0)


def load_error(backend, **opts):
    det = create_detector(backend, opts)
    with pytest.raises(oc.DetectorError) as info:
        det.load()
    return str(info.value)


@pytest.fixture
def no_module(monkeypatch):
    """no_module('torch'): importing it raises ImportError even if it is installed."""
    def hide(*names):
        for n in names:
            monkeypatch.setitem(sys.modules, n, None)
    return hide


@pytest.fixture
def files(tmp_path):
    w = tmp_path / 'yolov8s-worldv2.pt'
    c = tmp_path / 'ViT-B-32.pt'
    w.write_bytes(b'weights')
    c.write_bytes(b'clip')
    return str(w), str(c)


def test_importing_the_backends_imports_no_heavy_library():
    code = ('import sys; sys.path.insert(0, %r)\n'
            'import importlib\n'
            'from osmag_llm.detection.detector import BACKENDS\n'
            'for mod, cls in BACKENDS.values(): getattr(importlib.import_module(mod), cls)\n'
            'heavy = [m for m in ("torch", "ultralytics", "transformers", "clip", "openai", "cv2", "PIL") '
            'if m in sys.modules]\n'
            'print(",".join(heavy))\n') % os.path.join(REPO, 'src')
    out = subprocess.run([sys.executable, '-c', code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ''


def test_unknown_backend_and_bad_options():
    with pytest.raises(oc.DetectorError, match='unknown detector backend'):
        create_detector('sam')
    with pytest.raises(oc.DetectorError, match='bad detector/yolo_world parameters.*weigths'):
        create_detector('yolo_world', {'weigths': 'x.pt'})
    assert set(BACKENDS) == {'yolo_world', 'owl', 'dinox', 'vlm_grounding', 'ground_truth'}


# ------------------------------------------------------------------ yolo_world
def test_yolo_world_missing_files(tmp_path, files):
    weights, clip_path = files
    assert 'weights is not set' in load_error('yolo_world')
    missing = str(tmp_path / 'nope.pt')
    assert missing in load_error('yolo_world', weights=missing, clip_model=clip_path)
    assert 'clip_model is not set' in load_error('yolo_world', weights=weights)
    assert 'downloads' in load_error('yolo_world', weights=weights)
    assert missing in load_error('yolo_world', weights=weights, clip_model=missing)


def test_yolo_world_missing_packages(files, no_module, monkeypatch):
    weights, clip_path = files
    no_module('torch')
    msg = load_error('yolo_world', weights=weights, clip_model=clip_path)
    assert "'torch'" in msg and 'yolo_world' in msg
    monkeypatch.setitem(sys.modules, 'torch', types.ModuleType('torch'))
    no_module('ultralytics')
    assert "'ultralytics'" in load_error('yolo_world', weights=weights, clip_model=clip_path)


class _Tensor(object):
    def __init__(self, a):
        self.a = np.asarray(a, float)

    def cpu(self):
        return self

    def numpy(self):
        return self.a


def _fake_ultralytics(calls, clip_ok=True):
    ul = types.ModuleType('ultralytics')

    class World(object):
        def to(self, device):
            calls.append(('to', device))

        def set_classes(self, names):
            calls.append(('world.set_classes', names, getattr(self, 'clip_model', None)))

    class YOLOWorld(object):
        def __init__(self, path):
            calls.append(('YOLOWorld', path, os.environ.get('YOLO_OFFLINE')))
            self.model = World()

        def set_classes(self, names):
            assert self.model.clip_model is not None, 'set_classes before the local CLIP encoder was set'
            self.model.set_classes(names)

        def predict(self, img, **kw):
            calls.append(('predict', img.shape, img[30, 60].tolist(), kw))
            r = types.SimpleNamespace(boxes=types.SimpleNamespace(
                xyxy=_Tensor([[50, 20, 100, 60], [0, 0, 10, 10]]), conf=_Tensor([0.8, 0.2])))
            return [r]

    ul.YOLOWorld = YOLOWorld
    clip = types.ModuleType('clip')

    def load(path, device='cpu'):
        if not clip_ok:
            raise RuntimeError('not a CLIP checkpoint')
        calls.append(('clip.load', path, device))
        return ('text-encoder', None)
    clip.load = load
    return ul, clip


def test_yolo_world_uses_the_local_clip_encoder(files, monkeypatch):
    weights, clip_path = files
    calls = []
    ul, clip = _fake_ultralytics(calls)
    monkeypatch.setitem(sys.modules, 'torch', types.ModuleType('torch'))
    monkeypatch.setitem(sys.modules, 'ultralytics', ul)
    monkeypatch.setitem(sys.modules, 'ultralytics.nn', None)              # an old ultralytics: raw clip model
    monkeypatch.setitem(sys.modules, 'ultralytics.nn.text_model', None)
    monkeypatch.setitem(sys.modules, 'clip', clip)
    monkeypatch.delenv('YOLO_OFFLINE', raising=False)
    det = create_detector('yolo_world', {'weights': weights, 'clip_model': clip_path})
    out = det.detect(capture(), 'red mug')
    out2 = det.detect(capture(), 'red mug')
    assert calls[0] == ('YOLOWorld', weights, '1')
    assert ('clip.load', clip_path, 'cpu') in calls
    sets = [c for c in calls if c[0] == 'world.set_classes']
    assert sets == [('world.set_classes', ['red mug'], 'text-encoder')]   # once per object name
    pred = [c for c in calls if c[0] == 'predict'][0]
    assert pred[1] == (100, 200, 3) and pred[2] == [20, 20, 200]            # BGR to ultralytics
    assert [(d.label, round(d.confidence, 2), d.box) for d in out] == [('red mug', 0.8, Box(50, 20, 50, 40)),
                                                                          ('red mug', 0.2, Box(0, 0, 10, 10))]
    assert len(out2) == 2


def test_yolo_world_missing_clip_package_or_bad_checkpoint(files, monkeypatch, no_module):
    weights, clip_path = files
    calls = []
    ul, clip = _fake_ultralytics(calls, clip_ok=False)
    monkeypatch.setitem(sys.modules, 'torch', types.ModuleType('torch'))
    monkeypatch.setitem(sys.modules, 'ultralytics', ul)
    monkeypatch.setitem(sys.modules, 'ultralytics.nn', None)
    monkeypatch.setitem(sys.modules, 'ultralytics.nn.text_model', None)
    no_module('clip')
    msg = load_error('yolo_world', weights=weights, clip_model=clip_path)
    assert "'clip'" in msg and 'ultralytics/CLIP' in msg
    monkeypatch.setitem(sys.modules, 'clip', clip)
    msg = load_error('yolo_world', weights=weights, clip_model=clip_path)
    assert clip_path in msg and 'not a CLIP checkpoint' in msg


# ------------------------------------------------------------------ owl
def test_owl_missing_dir_config_and_packages(tmp_path, no_module, monkeypatch):
    assert 'model_dir is not set' in load_error('owl')
    missing = str(tmp_path / 'owlv2-base')
    assert missing in load_error('owl', model_dir=missing)
    d = tmp_path / 'owlv2'
    d.mkdir()
    assert 'config.json' in load_error('owl', model_dir=str(d))
    (d / 'config.json').write_text(json.dumps({'model_type': 'clip'}))
    assert "'clip' is neither" in load_error('owl', model_dir=str(d))
    (d / 'config.json').write_text(json.dumps({'model_type': 'owlv2'}))
    no_module('torch')
    assert "'torch'" in load_error('owl', model_dir=str(d))
    monkeypatch.setitem(sys.modules, 'torch', types.ModuleType('torch'))
    no_module('transformers')
    assert "'transformers'" in load_error('owl', model_dir=str(d))
    with pytest.raises(oc.DetectorError, match='model_type'):
        create_detector('owl', {'model_dir': str(d), 'model_type': 'yolo'})


def test_owl_weights_that_do_not_load(tmp_path, monkeypatch):
    d = tmp_path / 'gdino'
    d.mkdir()
    (d / 'config.json').write_text(json.dumps({'model_type': 'grounding-dino'}))
    tf = types.ModuleType('transformers')

    class Auto(object):
        @staticmethod
        def from_pretrained(path, local_files_only=False):
            assert local_files_only
            raise OSError('no file named model.safetensors in %s' % path)
    tf.AutoProcessor = Auto
    tf.AutoModelForZeroShotObjectDetection = Auto
    monkeypatch.setitem(sys.modules, 'torch', types.ModuleType('torch'))
    monkeypatch.setitem(sys.modules, 'transformers', tf)
    pil = types.ModuleType('PIL')
    pil.Image = types.ModuleType('PIL.Image')
    monkeypatch.setitem(sys.modules, 'PIL', pil)
    monkeypatch.setitem(sys.modules, 'PIL.Image', pil.Image)
    msg = load_error('owl', model_dir=str(d))
    assert 'grounding_dino' in msg and 'model.safetensors' in msg and str(d) in msg


# ------------------------------------------------------------------ dinox
class _DinoX(BaseHTTPRequestHandler):
    def log_message(self, *a):
        pass

    def _json(self, code, body):
        data = json.dumps(body).encode()
        self.send_response(code)
        self.send_header('Content-Type', 'application/json')
        self.send_header('Content-Length', str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def do_POST(self):
        body = json.loads(self.rfile.read(int(self.headers['Content-Length'])).decode())
        self.server.seen.append((self.path, dict(self.headers.items()), body))
        if self.headers.get('Token') != 'dds-token':
            return self._json(401, {'code': 401, 'msg': 'bad token'})
        self._json(200, {'code': 0, 'data': {'task_uuid': 'abc'}})

    def do_GET(self):
        self.server.seen.append((self.path, dict(self.headers.items()), None))
        self.server.polls += 1
        if self.server.mode == 'fail':
            return self._json(200, {'code': 0, 'data': {'status': 'failed', 'error': 'image too large'}})
        if self.server.polls < 2:
            return self._json(200, {'code': 0, 'data': {'status': 'running'}})
        self._json(200, {'code': 0, 'data': {'status': 'success', 'result': {'objects': [
            {'bbox': [50.5, 20.2, 99.7, 60.1], 'category': 'cup', 'score': 0.77},
            {'bbox': [1, 2], 'category': 'broken'}]}}})


@pytest.fixture
def dinox_server():
    srv = HTTPServer(('127.0.0.1', 0), _DinoX)
    srv.seen, srv.polls, srv.mode = [], 0, 'ok'
    t = threading.Thread(target=srv.serve_forever, kwargs={'poll_interval': 0.05})
    t.daemon = True
    t.start()
    yield srv
    srv.shutdown()
    srv.server_close()


def test_dinox_needs_the_token_variable(monkeypatch):
    monkeypatch.delenv('DDS_CLOUDAPI_TOKEN', raising=False)
    assert 'DDS_CLOUDAPI_TOKEN' in load_error('dinox')
    monkeypatch.delenv('MY_TOKEN', raising=False)
    assert 'MY_TOKEN' in load_error('dinox', api_key_env='MY_TOKEN')


def test_dinox_request_and_polling(dinox_server, monkeypatch):
    monkeypatch.setenv('DDS_CLOUDAPI_TOKEN', 'dds-token')
    det = create_detector('dinox', {'endpoint': 'http://127.0.0.1:%d' % dinox_server.server_port,
                                    'poll_interval_s': 0.05})
    out = det.detect(capture(), 'cup')
    path, headers, body = dinox_server.seen[0]
    assert path == '/v2/task/dinox/detection' and headers['Token'] == 'dds-token'
    assert body['prompt'] == {'type': 'text', 'text': 'cup'} and body['model'] == 'DINO-X-1.0'
    assert body['image'].startswith('data:image/jpeg;base64,') and body['targets'] == ['bbox']
    assert [p for p, _, _ in dinox_server.seen[1:]] == ['/v2/task_status/abc'] * 2
    assert [(d.label, d.confidence, d.box) for d in out] == [('cup', 0.77, Box(50, 20, 50, 41))]


def test_dinox_errors_never_show_the_token(dinox_server, monkeypatch):
    port = dinox_server.server_port
    monkeypatch.setenv('DDS_CLOUDAPI_TOKEN', 'wrong-secret-token')
    with pytest.raises(oc.DetectorError) as info:
        create_detector('dinox', {'endpoint': 'http://127.0.0.1:%d' % port}).detect(capture(), 'cup')
    assert 'HTTP 401' in str(info.value) and 'wrong-secret-token' not in str(info.value)
    monkeypatch.setenv('DDS_CLOUDAPI_TOKEN', 'dds-token')
    dinox_server.mode = 'fail'
    with pytest.raises(oc.DetectorError, match='image too large'):
        create_detector('dinox', {'endpoint': 'http://127.0.0.1:%d' % port}).detect(capture(), 'cup')
    with pytest.raises(oc.DetectorError, match='request failed'):
        create_detector('dinox', {'endpoint': 'http://127.0.0.1:1', 'timeout_s': 1.0}).detect(capture(), 'cup')


# ------------------------------------------------------------------ vlm_grounding
def vlm(server, **opts):
    o = {'base_url': server.base_url, 'model': 'fake-vlm', 'max_retries': 0, 'timeout_s': 2.0}
    o.update(opts)
    return create_detector('vlm_grounding', o)


@pytest.mark.parametrize('fmt,box', [('pixels', [50, 20, 100, 60]), ('norm1000', [250, 200, 500, 600]),
                                     ('norm1000_yxyx', [200, 250, 600, 500]), ('norm1', [0.25, 0.2, 0.5, 0.6])])
def test_vlm_grounding_box_formats(fmt, box):
    answer = json.dumps({'objects': [{'label': 'cup', 'confidence': 0.9, 'box': box}]})
    with FakeOpenAIServer([{'content': answer}]) as srv:
        out = vlm(srv, box_format=fmt).detect(capture(), 'cup')
        assert [(d.label, d.confidence, d.box) for d in out] == [('cup', 0.9, Box(50, 20, 50, 40))]
        req = srv.chat_requests[0]
        assert req['response_format']['type'] == 'json_schema'
        text, image = req['messages'][0]['content']
        assert 'Find every cup in this image (200 x 100 pixels)' in text['text'] and image['type'] == 'image_url'


def test_vlm_grounding_downscales_and_scales_boxes_back():
    answer = '```json\n[{"bbox_2d": [25, 10, 50, 30], "label": "cup"}]\n```'
    with FakeOpenAIServer([{'content': answer}]) as srv:
        out = vlm(srv, max_side_px=100).detect(capture(200, 100), 'cup')
        assert [(d.confidence, d.box) for d in out] == [(0.5, Box(50, 20, 50, 40))]
        assert '(100 x 50 pixels)' in srv.chat_requests[0]['messages'][0]['content'][0]['text']


def test_vlm_grounding_errors():
    with FakeOpenAIServer([{'content': 'I see a cup on the left.'}]) as srv:
        with pytest.raises(oc.DetectorError, match='not JSON'):
            vlm(srv).detect(capture(), 'cup')
    with FakeOpenAIServer([{'content': '{"answer": "cup"}'}]) as srv:
        with pytest.raises(oc.DetectorError, match='no list of objects'):
            vlm(srv).detect(capture(), 'cup')
    with FakeOpenAIServer([{'content': '{"objects": []}', 'delay_s': 1.5}]) as srv:
        with pytest.raises(oc.DetectorError, match='ChatTimeout'):
            vlm(srv, timeout_s=0.3).detect(capture(), 'cup')
    with FakeOpenAIServer([{'content': '{"objects": [{"box": "left"}, {"box": [1, 2, 3]}]}'}]) as srv:
        assert vlm(srv).detect(capture(), 'cup') == []
    with pytest.raises(oc.DetectorError, match='box_format'):
        create_detector('vlm_grounding', {'box_format': 'xywh'})
    with pytest.raises(oc.DetectorError, match='colour'):
        create_detector('vlm_grounding', {'colour': 'red'}).load()


# ------------------------------------------------------------------ ground_truth
def test_ground_truth_backend():
    assert 'visible_objects' in load_error('ground_truth')
    seen = [Detection('Coffee Cup', 1.0, Box(1, 1, 5, 5)), Detection('spoon', 1.0, Box(9, 9, 5, 5))]
    det = create_detector('ground_truth', {'service': 'sim/visible'}, ground_truth=lambda cap: seen)
    assert [d.label for d in det.detect(capture(), 'cup')] == ['Coffee Cup']

    def broken(cap):
        raise RuntimeError('service [/sim/visible] unavailable')
    with pytest.raises(oc.DetectorError, match='unavailable'):
        create_detector('ground_truth', {}, ground_truth=broken).detect(capture(), 'cup')


def test_search_reports_a_missing_package_as_detector_error(no_module, files):
    """The search turns the backend's loading error into the goal's DETECTOR_ERROR."""
    from detection_fakes import FakeCamera, FakeHead, FakeVerifier, FakeWorld, ShiftTransformer
    from osmag_llm.detection.config import load_config
    weights, clip_path = files
    no_module('torch')
    det = create_detector('yolo_world', {'weights': weights, 'clip_model': clip_path})
    head = FakeHead()
    s = DetectionSearch(head, FakeCamera(FakeWorld(), head), det, FakeVerifier(), ShiftTransformer(), load_config())
    r = s.run('cup', [0.0])
    assert r.outcome == oc.DETECTOR_ERROR and r.action_state == 'ABORTED' and "'torch'" in r.message
    assert head.visited == []     # failed before moving the head

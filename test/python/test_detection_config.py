"""Parameters of the detection server (osmag_llm.detection.config, config/detection.yaml),
outcome codes and their actionlib states, and the parameter tables of docs/detection.md."""
import os
import re

import pytest
import yaml

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.config import DEFAULTS, backend_options, load_config

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def flat(d, prefix=''):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flat(v, prefix + k + '/'))
        else:
            out[prefix + k] = v
    return out


def test_yaml_equals_the_defaults():
    with open(os.path.join(REPO, 'config', 'detection.yaml')) as f:
        y = yaml.safe_load(f)
    assert flat(y) == flat(DEFAULTS)
    assert load_config(y) == load_config()


def test_fetch_defaults():
    c = load_config()
    assert c['camera']['rgb_topic'] == '/head_camera/rgb/image_raw'
    assert c['camera']['depth_topic'] == '/head_camera/depth_registered/image_raw'
    assert c['camera']['camera_info_topic'] == '/head_camera/rgb/camera_info'
    assert c['head']['point_head_action'] == 'head_controller/point_head'
    assert c['head']['pan_limits'] == [-1.57, 1.57] and c['head']['tilt_limits'] == [-0.76, 1.45]
    assert c['schedule']['pan_angles'] == [0.0, 0.785, -0.785, 1.57, -1.57]


def test_overrides_merge_and_convert():
    c = load_config({'timeout_s': 5, 'camera': {'timeout_s': 1}, 'verifier': {'max_crops_per_view': 2.0,
                     'ground_truth': {'error_rate': 1}}, 'detector': {'backend': 'ground_truth'}})
    assert c['timeout_s'] == 5.0 and isinstance(c['timeout_s'], float)
    assert c['camera']['timeout_s'] == 1.0 and c['camera']['rgb_topic'] == '/head_camera/rgb/image_raw'
    assert c['verifier']['max_crops_per_view'] == 2 and isinstance(c['verifier']['max_crops_per_view'], int)
    assert c['verifier']['ground_truth'] == {'service': 'visible_objects', 'error_rate': 1, 'seed': 0, 'min_iou': 0.3}
    assert backend_options(c, 'detector') == ('ground_truth', {'service': 'visible_objects', 'timeout_s': 2.0})
    c = load_config({'detector': {'backend': 'mine', 'mine': {'x': 1}}})
    assert backend_options(c, 'detector') == ('mine', {'x': 1})


@pytest.mark.parametrize('over,match', [
    ({'timeout': 3}, 'unknown detection parameter timeout'),
    ({'camera': {'rgb': '/x'}}, 'camera/rgb'),
    ({'camera': {'timeout_s': 'fast'}}, 'camera/timeout_s must be a number'),
    ({'camera': {'timeout_s': 0}}, 'camera/timeout_s must be > 0'),
    ({'depth': {'require': 'yes'}}, 'depth/require must be true or false'),
    ({'head': {'interface': 'neck'}}, 'head/interface'),
    ({'head': {'pan_limits': [1, -1]}}, 'pan_limits'),
    ({'schedule': {'order': 'random'}}, 'schedule/order'),
    ({'schedule': {'pan_angles': []}}, 'pan_angles is empty'),
    ({'verifier': {'selection': 'any'}}, 'verifier/selection'),
    ({'verifier': {'on_error': 'retry'}}, 'verifier/on_error'),
    ({'verifier': {'max_crops_per_view': 0}}, 'max_crops_per_view'),
    ({'verifier': {'max_crops_per_view': 1.5}}, 'must be an integer'),
    ({'verifier': {'openai': 'gpt'}}, 'verifier/openai must be a mapping'),
    ({'head': 3}, 'head must be a mapping'),
])
def test_bad_parameters_are_named(over, match):
    with pytest.raises(ValueError, match=match):
        load_config(over)


def test_outcomes_and_action_states():
    assert (oc.SUCCESS, oc.NOT_FOUND, oc.CAMERA_TIMEOUT, oc.HEAD_ERROR, oc.DETECTOR_ERROR, oc.VERIFIER_ERROR,
            oc.PREEMPTED, oc.TIMEOUT, oc.TF_ERROR, oc.CAMERA_ERROR) == tuple(range(10))
    assert oc.action_state(oc.SUCCESS) == oc.action_state(oc.NOT_FOUND) == 'SUCCEEDED'
    assert oc.action_state(oc.PREEMPTED) == 'PREEMPTED'
    for code in (oc.CAMERA_TIMEOUT, oc.HEAD_ERROR, oc.DETECTOR_ERROR, oc.VERIFIER_ERROR, oc.TIMEOUT, oc.TF_ERROR,
                 oc.CAMERA_ERROR):
        assert oc.action_state(code) == 'ABORTED'
    assert oc.name(oc.TF_ERROR) == 'TF_ERROR' and oc.name(42) == 'UNKNOWN(42)'
    assert oc.CameraTimeout('x').outcome == oc.CAMERA_TIMEOUT and oc.DetectionFailure('x', oc.TIMEOUT).outcome == 7


def test_action_constants_match_the_outcomes():
    text = open(os.path.join(REPO, 'action', 'DetectObject.action')).read()
    consts = dict((m.group(1), int(m.group(2))) for m in re.finditer(r'^uint32 ([A-Z_]+)=(\d+)', text, re.M))
    assert consts == dict((name, code) for code, name in oc.NAMES.items())


def test_docs_describe_every_parameter():
    path = os.path.join(REPO, 'docs', 'detection.md')
    if not os.path.isfile(path):
        pytest.skip('docs/detection.md not written yet')
    doc = open(path).read()
    missing = [name for name in flat(DEFAULTS) if '`~%s`' % name not in doc]
    assert not missing, 'parameters without a line in docs/detection.md: %s' % missing
    for name in oc.NAMES.values():
        assert name in doc

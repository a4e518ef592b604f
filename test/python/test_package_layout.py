"""The package's build layout: package.xml, CMakeLists.txt, setup.py and the message files.

The ROS-free tests run under both pythons; the `ros` ones check, with the catkin devel space,
that every msg / srv / action file is valid and that its generated Python type matches it.
"""
import glob
import importlib
import os
import re
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PKG = 'osmag_llm'

# Contract of the package (see docs/building.md).
REQUIRED_DEPENDS = {
    'roscpp', 'rospy', 'tf2', 'tf2_ros', 'tf2_geometry_msgs', 'actionlib', 'actionlib_msgs',
    'nav_msgs', 'geometry_msgs', 'sensor_msgs', 'visualization_msgs', 'std_msgs', 'std_srvs',
    'move_base_msgs', 'trajectory_msgs', 'message_filters', 'image_geometry', 'cv_bridge',
    'pcl_conversions', 'pluginlib', 'dynamic_reconfigure', 'costmap_2d', 'nav_core', 'control_msgs',
}
MSG_DEPENDENCIES = ['std_msgs', 'geometry_msgs', 'sensor_msgs', 'nav_msgs', 'actionlib_msgs',
                    'visualization_msgs']


def _files(kind):
    return sorted(glob.glob(os.path.join(ROOT, kind, '*.' + kind)))


def _package_root():
    return ET.parse(os.path.join(ROOT, 'package.xml')).getroot()


def _all_deps(root):
    tags = ('depend', 'build_depend', 'build_export_depend', 'exec_depend', 'test_depend', 'run_depend')
    return {el.text.strip() for tag in tags for el in root.findall(tag)}


def test_package_xml_format_name_and_deps():
    root = _package_root()
    assert root.tag == 'package' and root.get('format') == '3'
    assert root.findtext('name') == PKG
    deps = _all_deps(root)
    assert REQUIRED_DEPENDS <= deps, 'missing in package.xml: %s' % sorted(REQUIRED_DEPENDS - deps)
    assert {'message_generation', 'message_runtime'} <= deps
    # message packages generate_messages() depends on must be declared too
    assert set(MSG_DEPENDENCIES) <= deps
    assert root.findtext('buildtool_depend') == 'catkin'


def test_package_xml_exports_plugin_descriptions():
    export = _package_root().find('export')
    assert export is not None
    assert export.find('costmap_2d').get('plugin') == '${prefix}/costmap_plugins.xml'
    assert export.find('nav_core').get('plugin') == '${prefix}/bgp_plugins.xml'


def test_cmakelists_generates_every_file_and_ends_with_fragments():
    text = open(os.path.join(ROOT, 'CMakeLists.txt')).read()
    for call in ('add_message_files(DIRECTORY msg)', 'add_service_files(DIRECTORY srv)',
                 'add_action_files(DIRECTORY action)', 'catkin_python_setup()'):
        assert call in text
    deps = re.search(r'generate_messages\(DEPENDENCIES([^)]*)\)', text).group(1).split()
    assert deps == MSG_DEPENDENCIES
    code = [line.strip() for line in text.splitlines() if line.strip() and not line.strip().startswith('#')]
    assert code[-4:] == ['file(GLOB _part_cmake ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake)',
                         'foreach(f ${_part_cmake})', 'include(${f})', 'endforeach()']


def test_setup_py_finds_the_python_package():
    setuptools = pytest.importorskip('setuptools')
    packages = setuptools.find_packages(os.path.join(ROOT, 'src'))
    if os.path.isfile(os.path.join(ROOT, 'src', PKG, '__init__.py')):
        assert PKG in packages
    assert all(p == PKG or p.startswith(PKG + '.') for p in packages), packages


def test_message_files_are_utf8_and_nonempty():
    files = _files('msg') + _files('srv') + _files('action')
    assert files, 'no msg/srv/action files'
    for path in files:
        with open(path, 'rb') as f:
            text = f.read().decode('utf-8')
        assert re.search(r'^\s*[A-Za-z]', text, re.M), '%s declares nothing' % path


# ---------------------------------------------------------------- with ROS

def _genmsg():
    genmsg = pytest.importorskip('genmsg')
    from genmsg import msg_loader
    return genmsg, msg_loader


def _slots(cls):
    return list(cls.__slots__)


@pytest.mark.ros
def test_package_xml_is_valid_for_catkin_pkg():
    from catkin_pkg.package import parse_package
    package = parse_package(os.path.join(ROOT, 'package.xml'))
    package.validate()
    assert package.name == PKG
    exports = {e.tagname: e.attributes.get('plugin') for e in package.exports}
    assert exports.get('costmap_2d') == '${prefix}/costmap_plugins.xml'


@pytest.mark.ros
@pytest.mark.parametrize('path', _files('msg'), ids=os.path.basename)
def test_msg_file_valid_and_generated(path):
    genmsg, msg_loader = _genmsg()
    name = os.path.basename(path)[:-4]
    spec = msg_loader.load_msg_from_file(msg_loader.MsgContext.create_default(), path, '%s/%s' % (PKG, name))
    cls = getattr(importlib.import_module(PKG + '.msg'), name)
    assert cls._type == '%s/%s' % (PKG, name)
    assert _slots(cls) == spec.names, 'generated %s is stale: rebuild (make build)' % name
    msg = cls()
    buf = __import__('io').BytesIO()
    msg.serialize(buf)
    assert cls().deserialize(buf.getvalue()) == msg


@pytest.mark.ros
@pytest.mark.parametrize('path', _files('srv'), ids=os.path.basename)
def test_srv_file_valid_and_generated(path):
    genmsg, msg_loader = _genmsg()
    name = os.path.basename(path)[:-4]
    spec = msg_loader.load_srv_from_file(msg_loader.MsgContext.create_default(), path, '%s/%s' % (PKG, name))
    module = importlib.import_module(PKG + '.srv')
    srv = getattr(module, name)
    assert srv._type == '%s/%s' % (PKG, name)
    assert _slots(srv._request_class) == spec.request.names, 'generated %s is stale' % name
    assert _slots(srv._response_class) == spec.response.names, 'generated %s is stale' % name


@pytest.mark.ros
@pytest.mark.parametrize('path', _files('action'), ids=os.path.basename)
def test_action_file_valid_and_generated(path):
    genmsg, msg_loader = _genmsg()
    name = os.path.basename(path)[:-7]
    with open(path) as f:
        parts = re.split(r'^---\s*$', f.read(), flags=re.M)
    assert len(parts) == 3, '%s needs goal --- result --- feedback' % path
    module = importlib.import_module(PKG + '.msg')
    ctx = msg_loader.MsgContext.create_default()
    for suffix, text in zip(('Goal', 'Result', 'Feedback'), parts):
        spec = msg_loader.load_msg_from_string(ctx, text, '%s/%s%s' % (PKG, name, suffix))
        assert _slots(getattr(module, name + suffix)) == spec.names, 'generated %s%s is stale' % (name, suffix)
    for suffix in ('Action', 'ActionGoal', 'ActionResult', 'ActionFeedback'):
        assert getattr(module, name + suffix)._type == '%s/%s%s' % (PKG, name, suffix)


@pytest.mark.ros
def test_python_package_and_generated_messages_share_the_name():
    """The devel space's osmag_llm package exposes both the generated msg/srv modules and
    the ROS-free code in src/osmag_llm (catkin_python_setup)."""
    pkg = importlib.import_module(PKG)
    importlib.import_module(PKG + '.msg')
    if os.path.isdir(os.path.join(ROOT, 'src', PKG)):
        paths = [os.path.realpath(p) for p in pkg.__path__]
        assert os.path.realpath(os.path.join(ROOT, 'src', PKG)) in paths, paths

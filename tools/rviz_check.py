#!/usr/bin/env python3
"""The rviz screenshot check (tools/rviz_check.sh, docs/monitoring.md): start launch/sim_demo.launch with rviz on
the X display $DISPLAY (Xvfb, started by rviz_check.sh) under its own ROS master, run the searches, and save
screenshots at the start, mid-search and after each find to OUT (default .ws/demo/rviz_*.png).

Without osmag_navigator (not built) the waypoint stand-in move_base of the rostests drives the robot.
Exit 0 when every screenshot was taken and every object was found.
"""
import argparse
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
QUERIES = ['find the measuring cup', 'kettle']


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def built(name):
    return os.access(os.path.join(ROOT, '.ws', 'catkin', 'devel', 'lib', 'osmag_llm', name), os.X_OK)


def screenshot(out_dir, name):
    """The whole X screen to OUT/rviz_NAME.png (ImageMagick import), written atomically."""
    path = os.path.join(out_dir, 'rviz_%s.png' % name)
    tmp = path + '.tmp.png'
    rc = subprocess.call(['import', '-window', 'root', tmp])
    if rc != 0 or not os.path.isfile(tmp):
        raise RuntimeError('import -window root failed (code %s) for %s' % (rc, path))
    os.replace(tmp, path)
    print('rviz_check: %s' % os.path.relpath(path, ROOT))
    sys.stdout.flush()
    return path


def write_launch(path, navigator):
    with open(path + '.tmp', 'w') as f:
        f.write('<launch>\n  <include file="$(find osmag_llm)/launch/sim_demo.launch">\n')
        f.write('    <arg name="rviz" value="true"/>\n    <arg name="camera_rate" value="2.0"/>\n')
        f.write('    <arg name="navigator" value="%s"/>\n  </include>\n' % ('true' if navigator else 'false'))
        if not navigator:
            f.write('  <node pkg="osmag_llm" type="sim_waypoint_move_base.py" name="move_base">\n'
                    '    <param name="map_file" value="$(find osmag_llm)/maps/demo_building.osm"/>\n  </node>\n')
        f.write('</launch>\n')
    os.replace(path + '.tmp', path)


def stop(proc):
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        proc.wait()


def run(a, launch):
    import actionlib
    import rosgraph
    import rospy
    from osmag_llm.msg import FindObjectAction, FindObjectGoal
    deadline = time.monotonic() + a.startup_timeout
    while not rosgraph.Master('/rviz_check').is_online():
        if launch.poll() is not None or time.monotonic() > deadline:
            print('rviz_check: no ROS master (roslaunch code %s; see %s)' % (launch.poll(), a.log))
            return 1
        time.sleep(0.2)
    rospy.init_node('rviz_check', anonymous=True, disable_signals=True)
    client = actionlib.SimpleActionClient('find_object', FindObjectAction)
    while not client.wait_for_server(rospy.Duration(0.5)):
        if launch.poll() is not None or time.monotonic() > deadline:
            print('rviz_check: find_object did not come up (see %s)' % a.log)
            return 1
    time.sleep(a.settle)              # rviz draws the latched map and markers
    screenshot(a.out, 'start')
    ok = True
    for qi, q in enumerate(a.queries):
        tag = 'q%d' % (qi + 1)
        state = {'mid': False, 't0': time.monotonic(), 'fb': None}

        def feedback(fb):
            state['fb'] = fb
        print('rviz_check: "%s"' % q)
        client.send_goal(FindObjectGoal(query=q, timeout_s=float(a.timeout)), feedback_cb=feedback)
        t_end = time.monotonic() + a.timeout + 10.0
        while not client.wait_for_result(rospy.Duration(0.5)):
            fb = state['fb']
            # mid-search: the robot has driven a while towards (or is looking at) a response node
            if not state['mid'] and fb is not None and fb.rank >= 1 and \
                    time.monotonic() - state['t0'] > a.mid_after:
                screenshot(a.out, '%s_mid' % tag)
                state['mid'] = True
            if time.monotonic() > t_end:
                client.cancel_goal()
                print('rviz_check: no result within %.0f s' % a.timeout)
                return 1
        r = client.get_result()
        time.sleep(a.settle)
        if not state['mid']:
            screenshot(a.out, '%s_mid' % tag)
        screenshot(a.out, '%s_%s' % (tag, 'found' if r is not None and r.found else 'end'))
        print('rviz_check:   %s' % (r.message if r is not None else client.get_goal_status_text()))
        ok = ok and r is not None and r.found
    rospy.signal_shutdown('done')
    return 0 if ok else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', default=os.path.join(ROOT, '.ws', 'demo'), help='screenshot directory')
    ap.add_argument('--query', action='append', dest='queries', help='default: %s' % ' / '.join(QUERIES))
    ap.add_argument('--timeout', type=float, default=150.0, help='seconds per search')
    ap.add_argument('--startup-timeout', type=float, default=90.0)
    ap.add_argument('--settle', type=float, default=6.0, help='seconds for rviz to draw before a screenshot')
    ap.add_argument('--mid-after', type=float, default=12.0, help='mid-search screenshot after this many seconds')
    ap.add_argument('--log', default=os.path.join(ROOT, '.ws', 'logs', 'rviz_check.log'))
    a = ap.parse_args(argv)
    a.queries = a.queries or QUERIES
    if not os.environ.get('DISPLAY'):
        print('rviz_check: no $DISPLAY (run tools/rviz_check.sh, which starts Xvfb)')
        return 2
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(os.path.dirname(a.log), exist_ok=True)
    nav = built('osmag_navigator')
    lf = os.path.join(os.path.dirname(a.log), 'rviz_check.launch')
    write_launch(lf, nav)
    port = free_port()
    os.environ['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % port
    # a fresh ROS_HOME: the executive's observation memory (sim_demo.launch) starts empty, as on a first run
    ros_home = os.path.join(ROOT, '.ws', 'ros_home', 'rviz_check')
    shutil.rmtree(ros_home, ignore_errors=True)
    os.makedirs(ros_home)
    os.environ['ROS_HOME'] = ros_home
    print('rviz_check: roslaunch -p %d %s (move_base: %s; log %s)'
          % (port, lf, 'osmag_navigator' if nav else 'waypoint stand-in', a.log))
    with open(a.log, 'w') as log_f:
        launch = subprocess.Popen(['roslaunch', '-p', str(port), lf], stdout=log_f, stderr=subprocess.STDOUT,
                                  preexec_fn=os.setsid)
        try:
            return run(a, launch)
        finally:
            stop(launch)


if __name__ == '__main__':
    sys.exit(main())

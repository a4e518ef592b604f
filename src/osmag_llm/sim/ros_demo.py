"""``run_sim_demo``: the simulated search, headless.  Starts ``launch/sim_demo.launch`` with its own ROS master on
a free port (nothing else running is disturbed), sends each query to ``find_object``, prints the progress and the
result, stops the launch and exits 0 when every query found its object (docs/simulator.md, "The demo").

    run_sim_demo                                    # "find the measuring cup" (never mapped), "kettle" (moved)
    run_sim_demo --query "pillow" --query "find the toolbox"
    run_sim_demo --no-launch                        # use a running stack (roslaunch osmag_llm sim_demo.launch)
    run_sim_demo --navigator waypoints              # stand-in move_base when osmag_navigator is not built
"""
import argparse
import os
import signal
import socket
import subprocess
import sys
import time

from osmag_llm.resources import find_binary, find_root, source_root

DEFAULT_QUERIES = ['find the measuring cup', 'kettle']
STAND_IN = 'sim_waypoint_move_base.py'      # test/rostest: a door-graph move_base for tests without the navigator


def _free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def _built(name):
    return bool(find_binary(name))


def _package_dir():
    return find_root(os.path.join('launch', 'sim_demo.launch'), 'file') or source_root()


def _write_stand_in_launch(path, pkg, args):
    with open(path, 'w') as f:
        f.write('<launch>\n  <include file="%s/launch/sim_demo.launch">\n' % pkg)
        for k, v in args:
            f.write('    <arg name="%s" value="%s"/>\n' % (k, v))
        f.write('    <arg name="navigator" value="false"/>\n  </include>\n')
        f.write('  <node pkg="osmag_llm" type="%s" name="move_base" output="screen">\n' % STAND_IN)
        f.write('    <param name="map_file" value="%s/maps/demo_building.osm"/>\n  </node>\n</launch>\n' % pkg)


def parse_args(argv):
    ap = argparse.ArgumentParser(prog='run_sim_demo', description=(
        'Run the simulated object search headless: start launch/sim_demo.launch (own ROS master on a free port), '
        'send the queries to find_object, print progress and results; exit 0 when every query was found.'))
    ap.add_argument('--query', action='append', dest='queries', metavar='TEXT',
                    help='a query (repeatable; default: %s)' % ' / '.join('"%s"' % q for q in DEFAULT_QUERIES))
    ap.add_argument('--timeout', type=float, default=100.0, help='seconds per query (default 100)')
    ap.add_argument('--startup-timeout', type=float, default=60.0, help='seconds to wait for find_object')
    ap.add_argument('--no-launch', action='store_true', help='use the ROS master and stack already running')
    ap.add_argument('--navigator', choices=['auto', 'osmag', 'waypoints', 'external'], default='auto',
                    help='move_base: osmag_navigator (auto: when built), the waypoints stand-in (a test helper), '
                         'or external (you run move_base)')
    ap.add_argument('--map-server', choices=['auto', 'yes', 'no'], default='auto',
                    help='start osmag_map_server (auto: when built)')
    ap.add_argument('--camera-rate', type=float, default=4.0, help='simulated camera rate, Hz (default 4)')
    ap.add_argument('--rviz', action='store_true', help='also start rviz with rviz/osmag.rviz')
    ap.add_argument('--allow-not-found', action='store_true', help='exit 0 even when an object was not found')
    ap.add_argument('--log', default='', help='roslaunch output (default .ws/logs/sim_demo.log, else /tmp)')
    return ap.parse_args(argv)


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    queries = a.queries or DEFAULT_QUERIES
    pkg = _package_dir()
    launch = None
    log_f = None
    t_start = time.monotonic()
    if not a.no_launch:
        nav = a.navigator
        if nav == 'auto':
            nav = 'osmag' if _built('osmag_navigator') else ''
            if not nav:
                print('run_sim_demo: osmag_navigator is not built (issue 7); use --navigator waypoints for the '
                      'stand-in move_base, or --navigator external with your own move_base')
                return 2
        elif nav == 'osmag' and not _built('osmag_navigator'):
            print('run_sim_demo: osmag_navigator is not built')
            return 2
        ms = a.map_server
        ms = ('true' if _built('osmag_map_server') else 'false') if ms == 'auto' else \
            ('true' if ms == 'yes' else 'false')
        port = _free_port()
        env = dict(os.environ)
        env['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % port
        env.setdefault('ROS_HOME', os.path.join(pkg, '.ws', 'ros_home') if os.path.isdir(os.path.join(pkg, '.ws'))
                       else '/tmp/osmag_sim_demo_ros_home')
        env.setdefault('OPENBLAS_NUM_THREADS', '1')
        os.environ.update({'ROS_MASTER_URI': env['ROS_MASTER_URI'], 'ROS_HOME': env['ROS_HOME']})
        largs = [('map_server', ms), ('rviz', 'true' if a.rviz else 'false'), ('camera_rate', '%g' % a.camera_rate)]
        log_path = a.log or (os.path.join(pkg, '.ws', 'logs', 'sim_demo.log')
                             if os.path.isdir(os.path.join(pkg, '.ws', 'logs')) else '/tmp/osmag_sim_demo.log')
        if nav == 'waypoints':
            lf = os.path.join(os.path.dirname(log_path), 'sim_demo_waypoints.launch')
            _write_stand_in_launch(lf, pkg, largs)
            cmd = ['roslaunch', '-p', str(port), lf]
        else:
            cmd = ['roslaunch', '-p', str(port), 'osmag_llm', 'sim_demo.launch',
                   'navigator:=%s' % ('true' if nav == 'osmag' else 'false')] + ['%s:=%s' % kv for kv in largs]
        print('run_sim_demo: %s  (log: %s)' % (' '.join(cmd), log_path))
        print('run_sim_demo: map server %s, move_base: %s' % ('on' if ms == 'true' else 'off',
                                                             {'osmag': 'osmag_navigator', 'waypoints':
                                                              'waypoint stand-in (test helper)',
                                                              'external': 'external'}[nav]))
        log_f = open(log_path, 'w')
        launch = subprocess.Popen(cmd, env=env, stdout=log_f, stderr=subprocess.STDOUT, preexec_fn=os.setsid)
    try:
        return _run(a, queries, launch, t_start)
    finally:
        if launch is not None:
            _stop(launch)
        if log_f is not None:
            log_f.close()


def _stop(proc):
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=15)
    except (OSError, subprocess.TimeoutExpired):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        proc.wait()


def _run(a, queries, launch, t_start):
    import actionlib
    import rospy
    from osmag_llm.msg import FindObjectAction, FindObjectGoal, FindObjectResult
    names = {v: k for k, v in FindObjectResult.__dict__.items() if k.isupper() and isinstance(v, int)}
    deadline = time.monotonic() + a.startup_timeout
    # the master comes up with roslaunch: wait for it before init_node
    while True:
        try:
            import rosgraph
            if rosgraph.Master('/run_sim_demo').is_online():
                break
        except Exception:  # noqa: BLE001
            pass
        if launch is not None and launch.poll() is not None:
            print('run_sim_demo: roslaunch ended with code %s before the master came up (see the log)'
                  % launch.returncode)
            return 1
        if time.monotonic() > deadline:
            print('run_sim_demo: no ROS master at %s' % os.environ.get('ROS_MASTER_URI'))
            return 1
        time.sleep(0.2)
    rospy.init_node('run_sim_demo', anonymous=True, disable_signals=True)
    client = actionlib.SimpleActionClient('find_object', FindObjectAction)
    while not client.wait_for_server(rospy.Duration(0.5)):
        if launch is not None and launch.poll() is not None:
            print('run_sim_demo: roslaunch ended with code %s (a node failed to start; see the log)'
                  % launch.returncode)
            return 1
        if time.monotonic() > deadline:
            print('run_sim_demo: find_object did not come up within %.0f s' % a.startup_timeout)
            return 1
    print('run_sim_demo: stack up after %.1f s' % (time.monotonic() - t_start))
    all_found = True
    for q in queries:
        print('\n>>> "%s"' % q)
        last = ['']

        def feedback(fb):
            if fb.message and fb.message != last[0]:
                last[0] = fb.message
                print('  [%5.1f s] %s' % (fb.elapsed_s, fb.message))
                sys.stdout.flush()
        client.send_goal(FindObjectGoal(query=q, timeout_s=float(a.timeout)), feedback_cb=feedback)
        if not client.wait_for_result(rospy.Duration(a.timeout + 10.0)):
            client.cancel_goal()
            print('  no result within %.0f s: cancelled' % (a.timeout + 10.0))
            all_found = False
            continue
        r = client.get_result()
        if r is None:
            print('  no result (%s)' % client.get_goal_status_text())
            all_found = False
            continue
        print('  result: %s - %s' % (names.get(r.outcome, r.outcome), r.message))
        for line in r.visits:
            if not line.split(': ', 1)[-1].startswith('pending'):
                print('    %s' % line)
        if r.found:
            p = r.position.point
            print('  %s is at (%.2f, %.2f, %.2f) in %s; response node %s (%s, %s, rank %d)'
                  % (r.object, p.x, p.y, p.z, r.position.header.frame_id, r.node.node_id, r.node.kind,
                     r.node.room_name, r.node.rank))
        print('  %d of %d response nodes visited, %.1f m driven, %.1f s' % (r.nodes_visited, r.nodes_total,
                                                                           r.path_length_m, r.elapsed_s))
        all_found = all_found and r.found
    print('\nrun_sim_demo: %s (%.1f s in all)' % ('every object found' if all_found else 'NOT every object found',
                                                 time.monotonic() - t_start))
    rospy.signal_shutdown('done')
    return 0 if all_found or a.allow_not_found else 1

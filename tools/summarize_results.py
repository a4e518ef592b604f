#!/usr/bin/env python3
"""Summarize the JUnit XML results of tools/run_tests.sh.

Prints one line per suite, the failed test names, and as the very last line exactly
``N passed, N failed, N skipped``. Exits 1 if anything failed (a suite that crashed or left
no results counts as one failed test), else 0.

Suites (each option may repeat; they are reported in the order given):
  --pytest LABEL RC XML   a pytest run: its exit code and its --junitxml file
                          (exit 5 = no tests collected is fine; 0/1 are normal)
  --catkin LABEL RC DIR   `catkin_make run_tests`: its exit code and the test_results dir;
                          gtest-*.xml, rostest-*.xml + rosunit-*.xml, MISSING-*.xml, ...
  --check LABEL RC        a pass/fail check (e.g. vermin): counts as one test
  --skip LABEL REASON     a suite that could not run here: counts as one skipped test

rostest writes rostest-<file>.xml with one runner test case per <test> tag (named
"test<test-name>"; it fails only if the test node left no results or timed out) and the
node's own rosunit-<test-name>.xml with the real test cases. The real cases are counted,
the runner case only when there are no real results or when it failed on its own.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET


class Counts(object):

    def __init__(self):
        self.passed = 0
        self.failed = 0
        self.skipped = 0
        self.failures = []  # names of failed tests
        self.notes = []

    def add(self, other):
        self.passed += other.passed
        self.failed += other.failed
        self.skipped += other.skipped
        self.failures += other.failures
        self.notes += other.notes

    def fail(self, name):
        self.failed += 1
        self.failures.append(name)


def _testcases(root):
    if root.tag == 'testcase':
        return [root]
    return list(root.iter('testcase'))


def _case_name(case):
    cls = case.get('classname') or ''
    name = case.get('name') or '?'
    return '%s.%s' % (cls, name) if cls else name


def _case_outcome(case):
    """'failed', 'skipped' or 'passed' for one <testcase>."""
    tags = set(child.tag for child in case)
    if tags & {'failure', 'error'}:
        return 'failed'
    if 'skipped' in tags or case.get('status') == 'notrun' or case.get('result') == 'skipped':
        return 'skipped'
    return 'passed'


def parse_junit(path, label):
    """Counts of one JUnit XML file; an unreadable file counts as one failure."""
    counts = Counts()
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        counts.fail('%s: unreadable results %s (%s)' % (label, path, exc))
        return counts
    cases = _testcases(root)
    for case in cases:
        outcome = _case_outcome(case)
        if outcome == 'failed':
            counts.fail('%s: %s' % (label, _case_name(case)))
        elif outcome == 'skipped':
            counts.skipped += 1
        else:
            counts.passed += 1
    if not cases:
        # A <testsuite> with error/failure attributes but no cases (some crash reports).
        bad = sum(int(root.get(a, '0') or 0) for a in ('errors', 'failures'))
        if bad:
            counts.fail('%s: %s reports %d errors without test cases' % (label, os.path.basename(path), bad))
    return counts


def summarize_pytest(label, rc, xml):
    counts = Counts()
    if os.path.isfile(xml):
        counts.add(parse_junit(xml, label))
    elif rc != 5:
        counts.fail('%s: no results (%s missing, exit code %d)' % (label, xml, rc))
        return counts
    if rc == 5:
        counts.notes.append('no tests collected')
    elif rc == 1 and counts.failed == 0:
        counts.fail('%s: pytest exit code 1 without failed tests in %s' % (label, xml))
    elif rc not in (0, 1):
        counts.fail('%s: pytest crashed or was interrupted (exit code %d)' % (label, rc))
    return counts


def summarize_catkin(label, rc, results_dir):
    counts = Counts()
    files = []
    for dirpath, _dirs, names in os.walk(results_dir):
        for name in names:
            if name.endswith('.xml'):
                files.append(os.path.join(dirpath, name))
    files.sort()
    used = set()
    # rostest files first: they decide which rosunit files belong to a rostest.
    for path in files:
        base = os.path.basename(path)
        if not base.startswith('rostest-'):
            continue
        used.add(path)
        sub_label = '%s/%s' % (label, base[:-4])
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError) as exc:
            counts.fail('%s: unreadable results (%s)' % (sub_label, exc))
            continue
        for case in _testcases(root):
            name = case.get('name') or ''
            test_name = name[4:] if name.startswith('test') else name
            node_xml = os.path.join(os.path.dirname(path), 'rosunit-%s.xml' % test_name)
            runner_failed = _case_outcome(case) == 'failed'
            node_counts = None
            if os.path.isfile(node_xml):
                used.add(node_xml)
                node_counts = parse_junit(node_xml, '%s/%s' % (sub_label, test_name))
            if node_counts is not None and (node_counts.passed + node_counts.failed + node_counts.skipped):
                counts.add(node_counts)
                if runner_failed and node_counts.failed == 0:
                    counts.fail('%s: rostest runner %s failed (time limit or node died?)' % (sub_label, name))
            elif runner_failed:
                counts.fail('%s: %s (no results from the test node)' % (sub_label, name))
            else:
                counts.passed += 1
    for path in files:
        if path in used:
            continue
        counts.add(parse_junit(path, '%s/%s' % (label, os.path.basename(path)[:-4])))
    if rc != 0:
        counts.fail('%s: catkin_make run_tests failed (exit code %d): build error? see .ws/logs/run_tests.log'
                    % (label, rc))
    if not files:
        counts.notes.append('no result files')
    return counts


def summarize_check(label, rc):
    counts = Counts()
    if rc == 0:
        counts.passed = 1
    else:
        counts.fail('%s: check failed (exit code %d)' % (label, rc))
    return counts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--pytest', nargs=3, action='append', metavar=('LABEL', 'RC', 'XML'), default=[])
    parser.add_argument('--catkin', nargs=3, action='append', metavar=('LABEL', 'RC', 'DIR'), default=[])
    parser.add_argument('--check', nargs=2, action='append', metavar=('LABEL', 'RC'), default=[])
    parser.add_argument('--skip', nargs=2, action='append', metavar=('LABEL', 'REASON'), default=[])
    # Keep the order of the command line.
    order = []
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser.parse_args(args_list)
    i = 0
    while i < len(args_list):
        opt = args_list[i]
        n = {'--pytest': 3, '--catkin': 3, '--check': 2, '--skip': 2}.get(opt)
        if n is None:
            i += 1
            continue
        order.append((opt, args_list[i + 1:i + 1 + n]))
        i += 1 + n

    total = Counts()
    for opt, vals in order:
        if opt == '--pytest':
            counts = summarize_pytest(vals[0], int(vals[1]), vals[2])
        elif opt == '--catkin':
            counts = summarize_catkin(vals[0], int(vals[1]), vals[2])
        elif opt == '--check':
            counts = summarize_check(vals[0], int(vals[1]))
        else:
            counts = Counts()
            counts.skipped = 1
            counts.notes.append(vals[1])
        note = ' (%s)' % '; '.join(counts.notes) if counts.notes else ''
        print('[summary] %-28s passed=%d failed=%d skipped=%d%s'
              % (vals[0] + ':', counts.passed, counts.failed, counts.skipped, note))
        total.add(counts)
    if total.failures:
        print('[summary] failed:')
        for name in total.failures[:50]:
            print('[summary]   %s' % name)
        if len(total.failures) > 50:
            print('[summary]   ... and %d more' % (len(total.failures) - 50))
    print('%d passed, %d failed, %d skipped' % (total.passed, total.failed, total.skipped))
    return 1 if total.failed else 0


if __name__ == '__main__':
    sys.exit(main())

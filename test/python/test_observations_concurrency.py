"""Observation writers at the same time (the executive's recorder beside `osmag history --revert`, or two tools):
they take turns on the file (src/osmag_llm/map/xml_io.py directory_lock), so every write either lands, with its
revision kept, or is refused as changed underneath; before, 28 of 30 writes reported success and 10 of their misses
and 6 revisions were lost (the second hostile probe of 2026-12-25)."""
import os
import shutil
import subprocess
import sys

from osmag_llm.map import observations as O

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
DEMO = os.path.join(REPO, 'maps', 'demo_building.osm')
KETTLE = 'ocf410c'
WRITER = r'''
import sys
sys.path.insert(0, %r)
from osmag_llm.map.observations import Observations
ok = 0
for _ in range(%d):
    ob = Observations(sys.argv[1], sys.argv[2])
    ob.missed(%r)
    ok += ob.write() == ''
print(ok)
'''


def test_writers_at_once_lose_no_update_and_no_revision(tmp_path):
    mp = str(tmp_path / 'demo.osm')
    shutil.copy(DEMO, mp)
    op = str(tmp_path / 'demo.observations.osm')
    script = tmp_path / 'writer.py'
    script.write_text(WRITER % (os.path.join(REPO, 'src'), 15, KETTLE))
    procs = [subprocess.Popen([sys.executable, str(script), mp, op], stdout=subprocess.PIPE,
                              universal_newlines=True) for _ in range(2)]
    landed = sum(int(p.communicate(timeout=300)[0]) for p in procs)
    assert all(p.returncode == 0 for p in procs)
    merged = O.load_map_with_observations(mp, op)
    assert int(merged.semantic_nodes[KETTLE].tags[O.MISSED_COUNT]) == landed >= 15
    assert [n for n, _ in O.revisions(op)] == list(range(1, landed))       # one per replaced version, none twice


def test_revisions_past_nine_digits_are_listed_and_not_overwritten(tmp_path):
    mp = str(tmp_path / 'demo.osm')
    shutil.copy(DEMO, mp)
    op = str(tmp_path / 'demo.observations.osm')
    ob = O.Observations(mp, op)
    ob.missed(KETTLE)
    assert ob.write() == ''
    os.makedirs(O.history_dir(op), exist_ok=True)
    shutil.copy(op, os.path.join(O.history_dir(op), '999999999.osm'))
    for _ in range(2):
        ob.missed(KETTLE)
        assert ob.write() == ''
    assert [n for n, _ in O.revisions(op)] == [999999999, 1000000000, 1000000001]

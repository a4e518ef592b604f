"""Scale regressions of the map models (issue #13); the full table is bench/bench_scale.py (docs/hardening.md).

Before (3ba84ba): every reference by name scanned all areas (Python and C++; 20,000 rooms by name: 93 s), and the
C++ door graph stored every pair of doors of an area (a corridor with k doors: k^2 links; 7.5 GB at 50,000 rooms)."""
import os
import subprocess
import time

from hostile_maps import corridor_map
from osmag_llm.map.model import Area, OsmagMap
from osmag_llm.map.resolve import BY_NAME, resolve_ref
from test_map_agreement import DUMP, needs_cpp


def test_references_by_name_are_lookups():
    m = OsmagMap(path="<synthetic>", origin_lat=0.0, origin_lon=0.0, origin_source="root")
    n = 20000
    for i in range(n):
        m.areas[str(i)] = Area(id=str(i), name="room %d" % i, level_raw="1", levels=["1"], area_type="room",
                               usage="", height=None, node_ids=[], polygon=[], tags={}, line=i)
    t = time.monotonic()
    got = [resolve_ref(m, "room %d" % i, ["1"]) for i in range(n)]
    assert time.monotonic() - t < 2.0          # was a scan of 20,000 areas per reference: minutes
    assert got[123] == ("123", BY_NAME) and all(g[1] == BY_NAME for g in got)


@needs_cpp
def test_cpp_door_graph_memory_is_linear(tmp_path):
    p = tmp_path / "corridor.osm"
    p.write_text(corridor_map(4000))             # a corridor with 4,000 doors: 16 M stored links (384 MB) before
    bench = os.path.join(os.path.dirname(DUMP), "osmag_bench_map_parse")
    r = subprocess.run([bench, "--repeat", "1", str(p)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    assert r.returncode == 0, r.stderr.decode()
    row = r.stdout.decode().strip().splitlines()[-1].split()
    assert row[3:5] == ["4001", "4000"], row    # areas, passages
    maxrss_kb = int(row[-2])
    assert maxrss_kb < 150 * 1024, row


def test_loading_pauses_the_cyclic_gc_and_restores_it(tmp_path):
    """Loading makes millions of objects on a large map and no cycles: every full collection walked all of them
    (1.1 s of a 3.7 s build at 50,000 rooms).  No collection runs during a load (without the pause: hundreds here); the caller's gc state comes back,
    also after a refused map."""
    import gc
    from osmag_llm.map import MapError, load_map
    p = tmp_path / "corridor.osm"
    p.write_text(corridor_map(3000))
    runs = []

    def count(phase, info):
        if phase == "start":
            runs.append(info["generation"])
    gc.callbacks.append(count)
    try:
        assert gc.isenabled()
        m = load_map(str(p))
        during = list(runs)      # at most the one the first allocation after re-enabling starts
        assert len(m.areas) == 3001 and len(during) <= 1 and 2 not in during, during
        assert gc.isenabled()
        gc.disable()
        load_map(str(p))
        assert not gc.isenabled()
        gc.enable()
        bad = tmp_path / "bad.osm"
        bad.write_text("<osm><node id='1' lat='x' lon='0'/></osm>")
        try:
            load_map(str(bad))
            raise AssertionError("a bad lat must be refused")
        except MapError:
            pass
        assert gc.isenabled()
    finally:
        gc.callbacks.remove(count)
        gc.enable()

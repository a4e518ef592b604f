"""Property test of the loader: any mutation of real map bytes either loads or raises MapError, nothing else."""
import os

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

from conftest import DATA  # noqa: E402
from osmag_llm.map import MapError, load_map_bytes  # noqa: E402

SEEDS = [open(os.path.join(DATA, "maps", n), "rb").read()
         for n in ("two_rooms.osm", "semantic.osm", "stale_refs.osm", "untidy.osm")]

TOKENS = [b"'", b'"', b"<", b">", b"/>", b"</way>", b"<nd ref='-1'/>", b"nan", b"inf", b"-1e400", b"1;2", b";",
          b"&amp;", b"&lol;", b"<!DOCTYPE x>", b"\x00", b"\xff\xfe", b"osmAG:parent", b"level", b"area", b"passage",
          b"semantic_osmAG:object_name", b"<node id='-1' lat='0' lon='0'/>", b"", b"9" * 40]


@st.composite
def mutated(draw):
    data = bytearray(draw(st.sampled_from(SEEDS)))
    for _ in range(draw(st.integers(1, 6))):
        op = draw(st.integers(0, 3))
        i = draw(st.integers(0, max(0, len(data) - 1)))
        if op == 0 and data:                          # flip a byte
            data[i] = draw(st.integers(0, 255))
        elif op == 1:                                 # truncate
            del data[i:]
        elif op == 2 or not data:                     # insert a token
            data[i:i] = draw(st.sampled_from(TOKENS))
        else:                                         # delete a span
            del data[i:i + draw(st.integers(1, 200))]
    return bytes(data)


@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
@given(mutated())
def test_loader_raises_only_map_error(data):
    try:
        m = load_map_bytes(data, "fuzz.osm")
    except MapError as e:
        assert str(e).startswith("fuzz.osm")
        return
    # a map that loads is internally consistent
    for p in m.passages.values():
        assert p.from_area is None or p.from_area in m.areas
    for a in m.areas.values():
        assert len(a.polygon) >= 3 and a.levels


@settings(max_examples=500, deadline=None, derandomize=True)
@given(st.binary(max_size=300))
def test_random_bytes(data):
    try:
        load_map_bytes(data, "rand.osm")
    except MapError:
        pass

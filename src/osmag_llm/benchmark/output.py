"""Writing a benchmark directory: refuses the input map's path and a non-empty directory; every file atomically
(temp + rename), a new directory as a whole (written as ``DIR.tmp-PID``, then renamed)."""
import os
import shutil

from ..map.xml_io import write_atomic
from .errors import BenchmarkError


def check_out_dir(out: str, map_path: str) -> None:
    """Raise BenchmarkError when ``out`` may not be written: it is the input map, an existing file, or a
    non-empty directory."""
    if not out:
        raise BenchmarkError("--out: empty path")
    if os.path.realpath(out) == os.path.realpath(map_path):
        raise BenchmarkError("--out %s: is the input map; give a new directory" % out)
    if os.path.exists(out):
        if not os.path.isdir(out):
            raise BenchmarkError("--out %s: exists and is not a directory" % out)
        if os.listdir(out):
            raise BenchmarkError("--out %s: directory is not empty (refusing to overwrite a benchmark)" % out)


def write_benchmark(bench, out: str, map_path: str) -> None:
    check_out_dir(out, map_path)
    if os.path.isdir(out):
        for name, data in bench.files.items():
            write_atomic(os.path.join(out, name), data)
        return
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise BenchmarkError("--out %s: parent directory %s does not exist" % (out, parent))
    tmp = os.path.abspath(out) + ".tmp-%d" % os.getpid()
    os.mkdir(tmp)
    try:
        for name, data in bench.files.items():
            with open(os.path.join(tmp, name), "wb") as f:
                f.write(data)
        os.rename(tmp, out)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise BenchmarkError("--out %s: cannot write: %s" % (out, e.strerror or e))

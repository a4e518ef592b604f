"""Safe reading and atomic writing of OSM XML (lxml).

The parser never resolves entities, never loads a DTD and never touches the network; a document with a DOCTYPE
that declares entities is refused (billion laughs).  Files over ``max_bytes`` are refused before reading.
"""
import contextlib
import fcntl
import os
import stat
import tempfile
from typing import Optional

from lxml import etree

from .errors import MapError

DEFAULT_MAX_BYTES = 200 * 1024 * 1024


def parser_options() -> dict:
    """The one set of libxml2 options of every reader here (the tree parser and the streaming one)."""
    return dict(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False, huge_tree=False,
                remove_blank_text=False, remove_comments=False)


def _parser() -> "etree.XMLParser":
    return etree.XMLParser(**parser_options())


def _refuse_doctype(data: bytes, path: str) -> None:
    """A DOCTYPE in the prolog (before the root element) is refused before parsing: entities are never expanded."""
    head = data[:data.find(b"<osm")] if b"<osm" in data else data
    i = head.upper().find(b"<!DOCTYPE")
    if i >= 0:
        raise MapError("DOCTYPE/DTD is not allowed in osmAG files (entities are never expanded)", path,
                       head.count(b"\n", 0, i) + 1, "<!DOCTYPE>")


def _refuse_nul(data: bytes, path: str) -> None:
    """A NUL byte is never allowed in XML; libxml2 stops reading at one after the root (the C++ reader refuses it:
    both models refuse).  UTF-16/32 input (NULs in the first two bytes, or a UTF-16 BOM) is left to the parser."""
    i = data.find(b"\0")
    if i < 0 or b"\0" in data[:2] or data[:2] in (b"\xfe\xff", b"\xff\xfe"):
        return
    raise MapError("not well-formed XML: invalid character value 0x0", path, data.count(b"\n", 0, i) + 1)


def check_osm_bytes(data: bytes, path: str) -> None:
    """What is refused before any parser sees the bytes: empty input, a DOCTYPE in the prolog, NUL bytes."""
    if not data.strip():
        raise MapError("empty file", path)
    _refuse_doctype(data, path)
    _refuse_nul(data, path)


def parse_osm_bytes(data: bytes, path: str = "<bytes>") -> "etree._ElementTree":
    check_osm_bytes(data, path)
    try:
        root = etree.fromstring(data, parser=_parser())
    except etree.XMLSyntaxError as e:
        line = e.position[0] if getattr(e, "position", None) else None
        msg = " ".join(str(e.msg if hasattr(e, "msg") else e).split())   # libxml2 messages can hold line breaks
        raise MapError("not well-formed XML: %s" % msg, path, line)
    except ValueError as e:  # e.g. unicode strings with encoding declaration
        raise MapError("not XML: %s" % e, path)
    tree = root.getroottree()
    dt = tree.docinfo
    if dt.internalDTD is not None or (dt.doctype or "").strip():
        raise MapError("DOCTYPE/DTD is not allowed in osmAG files (entities are never expanded)", path,
                       1, "<!DOCTYPE>")
    if not isinstance(root.tag, str) or root.tag != "osm":
        raise MapError("root element is <%s>, expected <osm>" % (root.tag if isinstance(root.tag, str) else "?"),
                       path, root.sourceline, "<%s>" % root.tag)
    for el in root.iter(etree.Entity):   # filtered in C: no Python object per element
        raise MapError("entity references are not allowed", path, el.sourceline, "&%s;" % el.name)
    return tree


def read_osm_file(path: str, max_bytes: int = DEFAULT_MAX_BYTES):
    """Returns (tree, raw bytes) (see :func:`read_osm_bytes`)."""
    data = read_osm_bytes(path, max_bytes)
    return parse_osm_bytes(data, path), data


def read_osm_bytes(path: str, max_bytes: int = DEFAULT_MAX_BYTES) -> bytes:
    """The file's bytes.  Only regular files are read: a FIFO, device, socket or directory is refused without
    blocking (opened non-blocking, checked with fstat).  ``-`` is a file name like any other, not stdin."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise MapError("cannot read file: %s" % e.strerror, path)
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise MapError("not a regular file (%s): osmAG maps are read from regular files only"
                       % _file_kind(st.st_mode), path)
    with os.fdopen(fd, "rb") as f:
        if st.st_size > max_bytes:
            raise MapError("file is %d bytes, over the limit of %d bytes (max_bytes)" % (st.st_size, max_bytes),
                           path)
        try:
            data = f.read(max_bytes + 1)
        except OSError as e:
            raise MapError("cannot read file: %s" % e.strerror, path)
    if len(data) > max_bytes:
        raise MapError("file is over the limit of %d bytes (max_bytes)" % max_bytes, path)
    return data


def _file_kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


TMP_TAG = ".osmag-tmp."


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _clean_stale_temps(path: str) -> None:
    """Removes ``.<name>.osmag-tmp.<pid>.*`` files of processes that no longer run (left by a kill)."""
    d = os.path.dirname(os.path.abspath(path))
    stem = ".%s%s" % (os.path.basename(path), TMP_TAG)
    try:
        names = os.listdir(d)
    except OSError:
        return
    for name in names:
        if not name.startswith(stem):
            continue
        try:
            pid = int(name[len(stem):].split(".", 1)[0])
        except ValueError:
            continue
        if pid == os.getpid() or pid <= 0:
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            try:
                os.unlink(os.path.join(d, name))
            except OSError:
                pass
        except OSError:
            pass   # alive under another user


def output_problem(path: str) -> Optional[str]:
    """Why :func:`write_atomic` could not write ``path`` (a directory, no writable directory to hold it), or None:
    for tools to check their outputs before a long run rather than after it."""
    if os.path.isdir(path):
        return "is a directory"
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        return "no directory %s" % parent
    if not os.access(parent, os.W_OK | os.X_OK):
        return "cannot write in %s" % parent
    return None


@contextlib.contextmanager
def directory_lock(path: str):
    """Holds an exclusive advisory lock (flock) on directory ``path`` (made when missing) for the block: the
    writers of one file that read, compare and replace it take turns, so none overwrites another's update."""
    os.makedirs(path, exist_ok=True)
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)        # the lock goes with the descriptor


def write_atomic(path: str, data: bytes, mode_from: Optional[str] = None) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same directory and an atomic rename.

    Mode: that of the file replaced; for a new file, that of ``mode_from`` (e.g. the input map) when given, else
    0666 minus the umask (as ``open`` would give; mkstemp's 0600 is not kept).  Temp files of killed earlier writes
    to the same path are removed after the rename."""
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".%s%s%d." % (os.path.basename(path), TMP_TAG, os.getpid()), suffix=".tmp",
                               dir=d)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if os.path.exists(path):
            mode = os.stat(path).st_mode & 0o7777
        elif mode_from and os.path.exists(mode_from):
            mode = os.stat(mode_from).st_mode & 0o777
        else:
            mode = _umask_mode()
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    _clean_stale_temps(path)


def tree_to_bytes(tree) -> bytes:
    return etree.tostring(tree, xml_declaration=True, encoding="UTF-8")

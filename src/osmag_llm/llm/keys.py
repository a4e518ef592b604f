"""Where the API key comes from, and keeping it out of every text that leaves the chat client.

Order: the key file ``ChatConfig.api_key_file`` (``~`` expanded) when it exists — refused when group- or
world-readable (mode & 0o044) or not a regular file —, else the environment variable ``ChatConfig.api_key_env``,
else the dummy ``EMPTY`` (local servers need none).  The key is never stored in the config, never logged; answers,
error messages and raw bodies pass through :func:`redact`.
"""
import os
import stat
from typing import Any, Tuple

DUMMY_KEY = "EMPTY"
REDACTED = "[REDACTED]"
MAX_KEY_FILE_BYTES = 4096


class KeyFileError(ValueError):
    """The key file exists but may not (or cannot) be used."""


def read_key_file(path: str) -> str:
    p = os.path.expanduser(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise KeyFileError("API key file %s: %s" % (path, e.strerror))
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        if not stat.S_ISREG(st.st_mode):
            raise KeyFileError("API key file %s is not a regular file" % path)
        if st.st_mode & 0o044:
            raise KeyFileError("API key file %s is readable by group or others (mode %04o): refused; "
                               "run chmod 600 %s" % (path, st.st_mode & 0o777, path))
        data = f.read(MAX_KEY_FILE_BYTES + 1)
    if len(data) > MAX_KEY_FILE_BYTES:
        raise KeyFileError("API key file %s is over %d bytes: not a key" % (path, MAX_KEY_FILE_BYTES))
    key = data.decode("utf-8", "replace").strip()
    if not key or any(c.isspace() for c in key):
        raise KeyFileError("API key file %s must hold the key alone on one line" % path)
    return key


def resolve_key(key_file: str, key_env: str) -> Tuple[str, str]:
    """(key, where it came from: 'file <path>' | '$VAR' | 'none')."""
    if key_file and os.path.lexists(os.path.expanduser(key_file)):
        return read_key_file(key_file), "file %s" % key_file
    v = os.environ.get(key_env, "").strip() if key_env else ""
    if v:
        return v, "$%s" % key_env
    return DUMMY_KEY, "none"


def redact(text: str, key: str) -> str:
    """``text`` with every occurrence of ``key`` replaced (keys shorter than 6 characters, and the dummy, are left:
    replacing them would mangle ordinary text)."""
    if not text or not key or key == DUMMY_KEY or len(key) < 6:
        return text
    return text.replace(key, REDACTED)


def redact_obj(obj: Any, key: str) -> Any:
    """``redact`` applied to every string in a JSON-like value (dicts, lists)."""
    if isinstance(obj, str):
        return redact(obj, key)
    if isinstance(obj, dict):
        return {redact_obj(k, key): redact_obj(v, key) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [redact_obj(v, key) for v in obj]
    return obj

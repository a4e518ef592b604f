"""argparse types for numeric flags: finite, in range, one clear error (``argument --max-mb: ...``)."""
import argparse
import math

MAX_MB_LIMIT = 1e6   # MB: far above any map, low enough that the byte count stays an exact integer


def finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("needs a number, got '%s'" % text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError("needs a finite number, got '%s'" % text)
    return v


def number_in(lo: float, hi: float = math.inf):
    """An argparse type: a finite number in [lo, hi] ("must be in [lo, hi], got 'x'" otherwise)."""
    def parse(text: str) -> float:
        v = finite_float(text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError("must be in [%g, %g], got '%s'" % (lo, hi, text))
        return v
    return parse


def max_mb(text: str) -> float:
    """A file size limit in MB: finite, > 0 and at most 1e6."""
    v = finite_float(text)
    if not 0.0 < v <= MAX_MB_LIMIT:
        raise argparse.ArgumentTypeError("must be in (0, %g] MB, got '%s'" % (MAX_MB_LIMIT, text))
    return v


def mb_to_bytes(mb: float) -> int:
    if not (math.isfinite(mb) and 0.0 < mb <= MAX_MB_LIMIT):
        raise ValueError("max_mb must be in (0, %g] MB, got %r" % (MAX_MB_LIMIT, mb))
    return int(mb * 1024 * 1024)

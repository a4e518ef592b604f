"""Text for rviz text markers: printable, one line per marker, truncated, wrapped (ROS-free)."""
import textwrap
import unicodedata
from typing import List

ELLIPSIS = '...'


def escape(text: str) -> str:
    """Printable single-spaced text: control characters and line breaks become spaces, markup-ish characters that
    rviz renders literally stay, unprintable code points become '?'; runs of white space collapse."""
    out = []
    for ch in str(text):
        cat = unicodedata.category(ch)
        if ch in '\t\r\n\f\v' or cat in ('Zl', 'Zp', 'Zs'):
            out.append(' ')
        elif cat in ('Cc', 'Cf', 'Cs', 'Co', 'Cn'):
            out.append('?' if cat != 'Cf' else '')
        else:
            out.append(ch)
    return ' '.join(''.join(out).split())


def shorten(text: str, limit: int) -> str:
    """``text`` escaped and cut to at most ``limit`` characters (an ellipsis marks the cut)."""
    s = escape(text)
    limit = max(int(limit), len(ELLIPSIS) + 1)
    if len(s) <= limit:
        return s
    return s[:limit - len(ELLIPSIS)].rstrip() + ELLIPSIS


def shorten_list(text: str, max_items: int, item_chars: int = 24, sep: str = ',') -> str:
    """A viewpoint's observed list ("sofa, tv, lamp, plant") cut to ``max_items`` items of ``item_chars`` each,
    with "+N" for the rest."""
    items = [escape(i) for i in str(text).split(sep)]
    items = [i for i in items if i]
    head = [shorten(i, item_chars) for i in items[:max(1, int(max_items))]]
    rest = len(items) - len(head)
    return ', '.join(head) + (' +%d' % rest if rest > 0 else '')


def wrap(text: str, width: int, max_lines: int) -> List[str]:
    """``text`` escaped and wrapped to lines of at most ``width`` characters, at most ``max_lines`` lines (the last
    one ends in an ellipsis when text was left out).  Never returns an empty list."""
    s = escape(text)
    width = max(int(width), 8)
    lines = textwrap.wrap(s, width=width, break_long_words=True, break_on_hyphens=False) or ['']
    if len(lines) > max_lines > 0:
        lines = lines[:max_lines]
        last = lines[-1]
        if len(last) + len(ELLIPSIS) > width:
            last = last[:width - len(ELLIPSIS)].rstrip()
        lines[-1] = last + ELLIPSIS
    return lines

"""Prompt templates of the enrichment pipeline (``config/prompts/enrich_*.txt``)."""
import os
import string
from typing import Dict, Optional

from ..resources import resource_path

OBSERVED_OBJECTS = "enrich_observed_objects.txt"     # VLM: "What objects are in this image?"
ROOM_DESCRIPTION = "enrich_room_description.txt"     # LLM: room contents -> one or two sentences


def default_prompt_dir() -> str:
    """``config/prompts`` of the source tree (or of the installed share directory)."""
    return resource_path(os.path.join("config", "prompts"), "dir", use_rospkg=False)


def load_prompt(name: str, prompt_dir: Optional[str] = None) -> str:
    """The template text without its ``#`` comment lines (stripped)."""
    path = os.path.join(prompt_dir or default_prompt_dir(), name)
    try:
        with open(path, encoding="utf-8") as f:
            lines = [ln for ln in f.read().splitlines() if not ln.lstrip().startswith("#")]
    except OSError as e:
        raise ValueError("cannot read prompt template %s: %s" % (path, e.strerror or e))
    text = "\n".join(lines).strip()
    if not text:
        raise ValueError("prompt template %s is empty" % path)
    return text


def fill(template: str, values: Dict[str, str]) -> str:
    """``$name`` placeholders (``string.Template``); unknown placeholders stay as written."""
    return string.Template(template).safe_substitute(values)

"""Offline enrichment (ROS-free): RGB-D scan results -> semantic-osmAG nodes and room descriptions.

- :mod:`.instances`: 3D instances (LabelMaker / Mask3D export) -> filtered, merged instances
- :mod:`.scan_alignment`: scan frame -> osmag frame, floor heights per level
- :mod:`.viewpoints`: keyframes -> subsampled camera poses, the VLM interface, answer parsing
- :mod:`.room_summary`: room contents -> a one-or-two-sentence description (LLM or offline)
- :mod:`.pipeline`: all of it on an ``OsmagMap`` (editor + atomic write); :mod:`.cli`: ``osmag enrich``

See docs/enrichment.md.
"""
from .errors import EnrichInputError
from .instances import Instance, InstanceFilter, read_instances
from .pipeline import EnrichOptions, EnrichReport, enrich, write_result
from .room_summary import LlmSummarizer, OfflineSummarizer, RoomContents
from .scan_alignment import ScanAlignment, parse_transform
from .viewpoints import Keyframe, OpenAIVlm, VlmClient, parse_object_list, read_keyframes

__all__ = ["EnrichInputError", "Instance", "InstanceFilter", "read_instances", "EnrichOptions", "EnrichReport",
           "enrich", "write_result", "LlmSummarizer", "OfflineSummarizer", "RoomContents", "ScanAlignment",
           "parse_transform", "Keyframe", "OpenAIVlm", "VlmClient", "parse_object_list", "read_keyframes"]

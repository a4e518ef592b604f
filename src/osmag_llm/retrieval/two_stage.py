"""Two-stage LLM retrieval for large maps: (1) the room-level map only (rooms + descriptions), pick rooms;
(2) the chosen rooms in detail (their semantic nodes), pick nodes.  ``auto`` picks two-stage when the one-stage
prompt exceeds the token budget."""
from typing import List, Optional, Tuple

from .backends.openai_backend import OpenAIBackend, Usage
from .prompt import nodes_stage_messages, rooms_stage_messages, simplified_map
from .schema import ParsedAnswer, response_schema, validate_answer


def choose_mode(backend: OpenAIBackend, mode: str, query: str, max_rooms: int, max_nodes: int,
                token_budget: int) -> Tuple[str, int]:
    """``(one_stage | two_stage, one-stage prompt tokens or 0 when not counted)``."""
    if mode != "auto":
        return mode, 0
    n = backend.one_stage_prompt_tokens(query, max_rooms, max_nodes)
    return ("two_stage" if n > token_budget else "one_stage"), n


def two_stage(backend: OpenAIBackend, query: str, max_rooms: int, max_nodes: int, deadline: Optional[float] = None,
              context: str = "") -> Tuple[ParsedAnswer, Usage]:
    """Stage 1: room ids constrained to the map's rooms; stage 2: per chosen room, node ids constrained to its
    nodes (``backend.constrain_ids``)."""
    ix = backend.ix
    msgs = rooms_stage_messages(backend.prompts, backend.rooms_text(), query, max_rooms, max_nodes, context)
    rooms_ans, usage = backend.ask(msgs, response_schema(max_rooms, max_nodes, with_nodes=False,
                                                         rooms=backend.id_enums()),
                                   lambda t: validate_answer(t, ix, max_rooms, 0), max_rooms, max_nodes,
                                   stage="stage 1 (rooms)", deadline=deadline)
    chosen = [r.room_sid for r in rooms_ans.rooms]  # type: List[str]
    detail = simplified_map(ix.map, with_nodes=True, rooms=chosen, index=ix)
    msgs2 = nodes_stage_messages(backend.prompts, detail, query, chosen, max_rooms, max_nodes, context)
    ans, u2 = backend.ask(msgs2, response_schema(max_rooms, max_nodes, rooms=backend.id_enums(chosen)),
                          lambda t: validate_answer(t, ix, max_rooms, max_nodes, allowed_rooms=chosen),
                          max_rooms, max_nodes, stage="stage 2 (nodes)", deadline=deadline, allowed_rooms=chosen)
    usage.add(u2)
    # keep stage 1's room order for rooms stage 2 left out (the robot can still search them)
    have = [r.room_sid for r in ans.rooms]
    for r in rooms_ans.rooms:
        if r.room_sid not in have and len(ans.rooms) < max_rooms:
            ans.rooms.append(type(r)(r.room_sid, []))
            usage.notes.append("room %s of stage 1 kept without nodes" % r.room_sid)
    if not ans.reasoning:
        ans.reasoning = rooms_ans.reasoning
    return ans, usage

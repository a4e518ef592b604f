# Settings of the retrieval part (docs/retrieval.md): loaded by launch/retrieval.launch as the
# retrieval_server's private parameters, and by `osmag retrieve --config config/retrieval.yaml`.
backend: offline            # offline | openai
mode: auto                  # one_stage | two_stage | auto (LLM backend only)
token_budget: 6000          # auto: two-stage when the one-stage prompt has more tokens than this
max_rooms: 3
max_nodes_per_room: 3
prompt_dir: ""              # "" = the package's config/prompts
model_dir: ""               # "" = $OSMAG_MODEL_DIR, else .ws/models/all-MiniLM-L6-v2
cache_dir: ""               # "" = $OSMAG_CACHE_DIR, else ~/.cache/osmag_llm; "none" = memory only
response_cache: true
fallback: true              # answer with the offline retriever when the LLM fails
max_output_tokens: 600
request_timeout_s: 25.0     # a request's whole time when the caller gives timeout_s = 0
fallback_reserve_s: 2.0     # kept for the offline fallback within a request's time
constrain_ids: true         # room / node ids as enums in the response schema (constrained decoding)
chat:                       # any OpenAI-compatible server (recipes in docs/retrieval.md)
  base_url: https://api.openai.com/v1
  model: gpt-4o-mini
  api_key_env: OPENAI_API_KEY   # the NAME of the environment variable holding the key
  temperature: 0.0
  timeout_s: 30.0
  max_retries: 2
  response_format: auto     # json_schema | json_object | text | auto
offline:                    # offline retriever weights (see osmag_llm/retrieval/backends/offline_embedding.py)
  lexical_weight: 0.25
  desc_weight: 0.35
  prior_weight: 1.6
  transit_penalty: 0.15
  room_phrase_min_sim: 0.6
  room_boost: 2.0
  viewpoint_discount: 0.05
  gate_low: 0.75
  gate_high: 0.95
  gate_floor: 0.25
  described_weight: 0.5     # rooms whose description names the query's room phrase as their type
  room_type_weight: 0.6     # times log(P(type|room) / max) for a room type named by the query (soft)
  type_note_below: 0.35     # a named room type no room has with this probability -> a note
  purpose_weight: 0.4       # purpose phrasings: times P(purpose types | room)
  specificity_weight: 0.03  # viewpoints listing the object late / among many items rank lower
  searched_penalty: 1.5     # rooms already searched (searched_room_ids)
  level_bonus: 0.3          # rooms on the robot's level (no floor in the query)
  kin_min_score: 1.0        # a node scoring this is the object itself (a moved object's stale node too) ...
  kin_weight: 0.5           # ... and rooms of its room's type gain this times P(that type)
  kin_share: 0.5            # the sweep's object -> type distribution: this share from those rooms' types

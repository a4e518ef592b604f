# osmag_map_server parameters (docs/rendering.md has the table); launch/osmag_map_server.launch loads this file and
# then sets osmag_file, level and map_to_osmag from its args.
resolution: 0.05          # m per cell
frame_id: osmag           # the grid's frame (the map model's metric frame)
map_frame: map            # parent of the static tf map -> osmag (published when map_to_osmag is set)
extent: map               # map: every level gets the same grid (the whole map's box); level: this level's box
padding: 0.5              # m around the extent
wall_thickness: 0.10      # m, centred on each area outline
passage_margin: 0.05      # m added to the minimal carve depth on each side of a passage
max_passage_depth: 0.60   # m: a passage opens double walls / gaps up to this deep on each side
outside: unknown          # cells outside every area: unknown | lethal | free
furniture: lethal         # osmAG:furniture_* ways: lethal | ignore
closed_passages: []       # passage ids or names rendered closed at start (then osmag/set_passage_state)
closed_from_tags: false   # also close passages tagged osmAG:passage_status=closed
publish_markers: true     # osmag/markers
marker_labels: true       # area names and semantic node labels
marker_text_size: 0.35    # m

"""Every tag key this project reads or writes (documented in docs/semantic_osmag.md)."""

# osmAG (upstream format)
TYPE = "osmAG:type"                 # area | passage
AREA_TYPE = "osmAG:areaType"        # room | structure | outside
AREA_USAGE = "osmAG:area_usage"     # stairs, elevator, lobby, kitchen, ...
PARENT = "osmAG:parent"             # area name or way id
FROM = "osmAG:from"
TO = "osmAG:to"
PASSAGE_TYPE = "osmAG:passage_type"
LEVEL = "level"
HEIGHT = "height"
NAME = "name"
ROOT_NAME = "root"                  # the node tagged name=root anchors the metric frame
FURNITURE_PREFIX = "osmAG:furniture_"

# semantic_osmAG (this project)
OBJECT_NAME = "semantic_osmAG:object_name"        # object node: name of a 3D instance at its centroid
OBSERVED_OBJECT = "semantic_osmAG:observed_object"  # viewpoint node: comma-separated VLM answer
DESCRIPTION = "semantic_osmAG:description"        # area: room description (VLM/LLM summary)
YAW = "semantic_osmAG:yaw"                        # viewpoint: camera heading, rad, CCW from +x (east)
Z = "semantic_osmAG:z"                            # object/viewpoint: height above the floor, m
STABLE_ID = "semantic_osmAG:id"                   # optional explicit stable short id (overrides the derived one)
INSTANCE_ID = "semantic_osmAG:instance_id"        # mapping: id of the 3D instance it came from
SOURCE = "semantic_osmAG:source"                  # mapping: which pipeline/model produced the node
CONFIDENCE = "semantic_osmAG:confidence"          # mapping: detector/segmenter confidence 0..1

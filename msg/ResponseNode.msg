# One node of a retrieval answer (see srv/RetrieveNodes.srv).
string OBJECT=object
string VIEWPOINT=viewpoint
string ROOM=room

string room_id       # stable short id of the room (area) in the map model
string room_name
string level         # level string of the room (levels are strings: "0", "1", "-1", "0.5")
string node_id       # stable short id of the semantic node (equals room_id when kind == ROOM)
string kind          # OBJECT, VIEWPOINT or ROOM
string label         # object name, the viewpoint's observed list, or the room name
geometry_msgs/PointStamped position   # the node itself in the osmag frame (not an approach pose)
uint8 rank           # 1 = most likely

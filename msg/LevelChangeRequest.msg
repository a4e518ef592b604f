# osmag/level_change_request (latched): the robot stands at a level connector and asks an operator to take it to
# another level (ride the elevator with it). Answer with the service osmag/confirm_level_change.
std_msgs/Header header
string request_id                   # '' = no request pending (published when a request ends)
string connector_area_id            # osmAG way id of the connector area (an elevator by default)
string connector_name
string from_level
string to_level
float32 timeout_s                   # the request ends TIMEOUT after this (~operator_timeout_s)
string message                      # human-readable instruction

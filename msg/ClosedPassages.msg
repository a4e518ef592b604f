# The passages (doors) osmag_map_server renders closed, latched on osmag/closed_passages.  The OsmagLayer costmap
# plugin (and any other renderer of the same map) follows it, so every grid of the map shows the same doors shut.
std_msgs/Header header
string osmag_file       # the map file these ids belong to
string[] ids            # passage way ids, sorted

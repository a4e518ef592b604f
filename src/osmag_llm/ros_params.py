"""Parameters that every Python node reads the same way (rospy): ``~osmag_file``, the osmAG map, under the name
the C++ nodes use too (osmag_map_server, osmag_navigator, OsmagLayer).  ``~map_file`` is its deprecated alias
(read, with one warning naming the node); in ``fetch_nav.launch`` ``map_file`` keeps meaning AMCL's map yaml."""
import rospy


def osmag_file() -> str:
    """``~osmag_file`` (or the deprecated ``~map_file``); '' when neither is set."""
    value = rospy.get_param('~osmag_file', '')
    if not value and rospy.has_param('~map_file'):
        value = rospy.get_param('~map_file', '')
        rospy.logwarn('%s: ~map_file is deprecated, use ~osmag_file (same meaning)', rospy.get_name())
    return str(value or '')

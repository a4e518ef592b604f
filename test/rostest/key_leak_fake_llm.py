#!/usr/bin/env python3
"""Key-leak rostest helper: writes the sentinel API key to ~key_file (mode 0600, the only place the key exists), then
serves a key-echoing OpenAI-compatible server on 127.0.0.1:~port; ~got_key (param) turns true once a request
carried the key (proof that the key file was used)."""
import os

import rospy

from osmag_llm.testing.hostile_llm import HostileLLMServer

SENTINEL = "sk-SENTINEL-7f3e9a1c44b2d86e05"


def main():
    rospy.init_node("fake_llm")
    key_file = rospy.get_param("~key_file")
    os.makedirs(os.path.dirname(key_file), mode=0o700, exist_ok=True)
    fd = os.open(key_file, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(SENTINEL + "\n")
    os.chmod(key_file, 0o600)
    with HostileLLMServer("key_echo", port=rospy.get_param("~port")) as srv:
        rospy.set_param("~ready", True)
        rate = rospy.Rate(20)
        while not rospy.is_shutdown():
            if SENTINEL in srv.keys_seen and not rospy.get_param("~got_key", False):
                rospy.set_param("~got_key", True)
            rate.sleep()


if __name__ == "__main__":
    main()

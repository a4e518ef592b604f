# Object retrieval (issue 5): the rospy retrieval_server node and its rostest. See docs/retrieval.md.
catkin_install_python(PROGRAMS scripts/retrieval_server
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/prompts DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES config/retrieval.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES launch/retrieval.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)

if(CATKIN_ENABLE_TESTING)
  add_rostest(test/rostest/retrieval.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  # the API key stays out of logs, caches, params and answers (issue 13; docs/hardening.md)
  add_rostest(test/rostest/key_leak.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
endif()

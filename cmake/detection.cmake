# On-line object detection (issue 6): the rospy detection_server node, its config and launch
# file, and the detection rostests (fake camera, fake head, VisibleObjects test service).
# See docs/detection.md.
catkin_install_python(PROGRAMS scripts/detection_server
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES config/detection.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES config/prompts/verify_object.txt config/prompts/ground_object.txt
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config/prompts)
install(FILES launch/detection.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)

if(CATKIN_ENABLE_TESTING)
  add_rostest(test/rostest/detection.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  add_rostest(test/rostest/detection_16uc1.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  add_rostest(test/rostest/detection_base.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  if(OSMAG_HAVE_CONTROL_MSGS)
    add_rostest(test/rostest/detection_point_head.test DEPENDENCIES ${PROJECT_NAME}_generate_messages)
  endif()
endif()

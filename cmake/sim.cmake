# Simulator, search executive and the simulated demo (docs/simulator.md, docs/executive.md): the rospy nodes
# osmag_sim and search_executive, the demo script run_sim_demo, their configs and launch files, and the rostests
# of the whole stack in simulation.
catkin_install_python(PROGRAMS scripts/osmag_sim
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/sim DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES launch/sim.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
catkin_install_python(PROGRAMS scripts/search_executive
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES config/executive.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(FILES launch/search_executive.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)

cmake_minimum_required(VERSION 3.10)
project(dron_path)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  geometry_msgs
  message_filters
  message_generation
  roscpp
  sensor_msgs
  std_msgs
  trajectory_msgs
)
# The QR tracker: Debian's ViSP 3.5 (built without zbar) for pose and tracking, libzbar to decode.
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_mbt)
find_library(ZBAR_LIBRARY zbar REQUIRED)

catkin_python_setup()

add_message_files(FILES MissionEvent.msg Navdata.msg)
add_service_files(FILES CamSelect.srv CheckPose.srv DropLink.srv FlightAnim.srv LedAnim.srv RecommendPose.srv RecordEnable.srv SetBattery.srv
  SetPose.srv SetSeen.srv
  ToggleFilterProcessing.srv)
add_action_files(FILES MultiDofFollowJointTrajectory.action)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs trajectory_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_filters message_runtime roscpp sensor_msgs std_msgs trajectory_msgs)

add_executable(visp_auto_tracker src/visp_auto_tracker.cpp)
target_include_directories(visp_auto_tracker SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${VISP_INCLUDE_DIRS})
target_link_libraries(visp_auto_tracker ${catkin_LIBRARIES} ${VISP_LIBRARIES} ${ZBAR_LIBRARY})
add_dependencies(visp_auto_tracker ${catkin_EXPORTED_TARGETS})
install(TARGETS visp_auto_tracker RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

catkin_install_python(PROGRAMS
  nodes/points_acomulador
  nodes/pybullet_bridge
  nodes/server_waypoint
  nodes/optimizer
  nodes/ekf_localization
  nodes/simulador_odometry
  nodes/qr_marker
  nodes/world_to_odom
  nodes/flight_guard
  nodes/driver_check
  scripts/coverage_bench
  scripts/sonar_bench
  scripts/simulator_bench
  scripts/planners_bench
  scripts/pid_tuning
  scripts/localization_bench
  scripts/tracker_bench
  scripts/mission_bench
  scripts/fault_bench
  scripts/preflight
  scripts/map_info
  scripts/print_markers
  scripts/render_mission
  scripts/mission_table
  scripts/ekf_replay
  scripts/planners
  scripts/record_mission
  scripts/check_mission
  scripts/mission_result
  scripts/campaign
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY campaigns config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(FILES requirements.txt DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS tools/install-python-deps DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# the installed nodes find the venv of pip-only dependencies the source tree has (dron_path.venv)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/venv_path "${CMAKE_CURRENT_SOURCE_DIR}/.venv\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/venv_path DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/messages.test)
  add_rostest(test/points_acomulador.test)
  add_rostest(test/pybullet_bridge.test)
  add_rostest(test/server_waypoint.test)
  add_rostest(test/optimizer.test)
  add_rostest(test/sweep_continuous.test)
  add_rostest(test/ekf_bag2.test)
  add_rostest(test/ekf_set_pose.test)
  add_rostest(test/visp_auto_tracker.test)
  add_rostest(test/simulador_odometry.test)
  add_rostest(test/flight_guard.test)
  add_rostest(test/preflight.test)
  add_rostest(test/initial_pose.test)
  add_rostest(test/tracker_code_size.test)
  add_rostest(test/ekf_options.test)
  add_rostest(test/ardrone_driver_parity.test)
  add_rostest(test/ekf_spoof.test)
endif()

# The ROS node, its rostests and the ecosystem checks (catkin_lint, roslaunch-check). Included by CMakeLists.txt
# after catkin_package() when catkin is found; the messages and services are declared there.

include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_executable(${PROJECT_NAME}_node
  src/node/contact_service.cpp
  src/node/converter.cpp
  src/node/execute_service.cpp
  src/node/executor.cpp
  src/node/main.cpp
  src/node/markers.cpp
  src/node/master_watch.cpp
  src/node/node_core.cpp
  src/node/parameters.cpp
  src/node/plan3_service.cpp
  src/node/plan_service.cpp
  src/node/planner_node.cpp
  src/node/predict_service.cpp
  src/node/reach_service.cpp
  src/node/reach3_service.cpp
  src/node/reach_target_service.cpp
  src/node/model_estimator.cpp
  src/node/state_tracker.cpp
  src/node/status_table.cpp
  src/node/system.cpp
  src/node/uniform_check.cpp
  src/node/workspace_service.cpp
  src/sim/sim_catheter.cpp)
# The loop corrects the model as the simulator scales it: scaleRodModel, the one function that scales a rod.
target_include_directories(${PROJECT_NAME}_node PRIVATE ${PROJECT_SOURCE_DIR}/src/node ${PROJECT_SOURCE_DIR}/src/sim)
target_link_libraries(${PROJECT_NAME}_node mscr_core Threads::Threads ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# The simulator, the package's stand-in for the catheter and its tip tracker: its own executable beside the node
# (src/sim/), reading the design and the navigation system as the node does (parameters.cpp, system.cpp) and
# publishing with the node's converters.
add_executable(mscr_sim_node
  src/node/converter.cpp
  src/node/parameters.cpp
  src/node/status_table.cpp
  src/node/system.cpp
  src/sim/main.cpp
  src/sim/measurement.cpp
  src/sim/sim_catheter.cpp
  src/sim/sim_node.cpp
  src/sim/sim_parameters.cpp)
target_include_directories(mscr_sim_node PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
target_link_libraries(mscr_sim_node mscr_core ${catkin_LIBRARIES})
add_dependencies(mscr_sim_node ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# The catkin install layout: the core library and its headers (exported by catkin_package), the node and the tool
# in the package's libexec folder (rosrun finds both), and the launch, design and rviz files.
install(TARGETS mscr_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/mscr/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/mscr)
install(TARGETS mscr ${PROJECT_NAME}_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS mscr_sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The static transform from the world frame that planner.launch publishes (Debian has no static_transform_publisher).
catkin_install_python(PROGRAMS src/node/world_transform.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  # The parameter check alone, without a master.
  catkin_add_gtest(test_node_parameters test/ros/test_parameters.cpp src/node/parameters.cpp src/node/system.cpp
                   src/node/status_table.cpp)
  target_include_directories(test_node_parameters PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
  target_link_libraries(test_node_parameters mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_node_parameters ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # The uniform-field check's solves and levels on the 3-coil example, without a master.
  catkin_add_gtest(test_node_uniform_check test/ros/test_uniform_check.cpp src/node/uniform_check.cpp
                   src/node/parameters.cpp src/node/system.cpp src/node/status_table.cpp)
  target_include_directories(test_node_uniform_check PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
  target_compile_definitions(test_node_uniform_check PRIVATE
                             MSCR_THREE_COILS="${PROJECT_SOURCE_DIR}/config/systems/three_coils.yaml")
  target_link_libraries(test_node_uniform_check mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_node_uniform_check ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # The current-state tracker and the status table, without a master.
  catkin_add_gtest(test_node_state_tracker test/ros/test_state_tracker.cpp src/node/state_tracker.cpp)
  target_include_directories(test_node_state_tracker PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
  target_compile_definitions(test_node_state_tracker PRIVATE MSCR_DEFAULT_DESIGN="${PROJECT_SOURCE_DIR}/config/default.yaml")
  target_link_libraries(test_node_state_tracker mscr_core)
  # The trajectory executor's checks and stream, without a master.
  catkin_add_gtest(test_node_execute test/ros/test_executor.cpp src/node/executor.cpp src/node/state_tracker.cpp)
  target_include_directories(test_node_execute PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
  target_compile_definitions(test_node_execute PRIVATE MSCR_DEFAULT_DESIGN="${PROJECT_SOURCE_DIR}/config/default.yaml")
  target_link_libraries(test_node_execute mscr_core)
  # The simulated catheter and its tracker, and the simulator's parameters, without a master.
  catkin_add_gtest(test_sim_catheter test/ros/test_sim_catheter.cpp src/sim/sim_catheter.cpp src/sim/measurement.cpp)
  target_include_directories(test_sim_catheter PRIVATE ${PROJECT_SOURCE_DIR}/src/sim ${PROJECT_SOURCE_DIR}/src/node)
  target_compile_definitions(test_sim_catheter PRIVATE MSCR_DEFAULT_DESIGN="${PROJECT_SOURCE_DIR}/config/default.yaml")
  target_link_libraries(test_sim_catheter mscr_core)
  # The estimator of the model's mismatch, without a master (its truth: the simulator's scaled rod).
  catkin_add_gtest(test_model_estimator test/ros/test_model_estimator.cpp src/node/model_estimator.cpp
                   src/sim/sim_catheter.cpp src/sim/measurement.cpp)
  target_include_directories(test_model_estimator PRIVATE ${PROJECT_SOURCE_DIR}/src/sim ${PROJECT_SOURCE_DIR}/src/node)
  target_compile_definitions(test_model_estimator PRIVATE MSCR_DEFAULT_DESIGN="${PROJECT_SOURCE_DIR}/config/default.yaml")
  target_link_libraries(test_model_estimator mscr_core)
  catkin_add_gtest(test_sim_parameters test/ros/test_sim_parameters.cpp src/sim/sim_parameters.cpp
                   src/node/parameters.cpp)
  target_include_directories(test_sim_parameters PRIVATE ${PROJECT_SOURCE_DIR}/src/node ${PROJECT_SOURCE_DIR}/src/sim)
  target_link_libraries(test_sim_parameters mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_sim_parameters ${${PROJECT_NAME}_EXPORTED_TARGETS})
  catkin_add_gtest(test_node_status_table test/ros/test_status_table.cpp src/node/status_table.cpp)
  target_include_directories(test_node_status_table PRIVATE ${PROJECT_SOURCE_DIR}/src/node)
  target_link_libraries(test_node_status_table mscr_core)
  add_dependencies(test_node_status_table ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # Services, topics and refusals through ROS, against the core called in the test itself.
  add_rostest_gtest(test_planner_services test/ros/services.test test/ros/test_services.cpp)
  target_link_libraries(test_planner_services mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_planner_services ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # The workspace map through ROS: served while it is computed, then the core's map, its markers and ~reach from it.
  add_rostest_gtest(test_planner_workspace test/ros/workspace.test test/ros/test_workspace.cpp)
  target_link_libraries(test_planner_workspace mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_planner_workspace ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # The node in space: targets in another tf frame, 3-D round trips with the advance, reach to press, clicked points,
  # bad requests of space and the workspace's solid.
  add_rostest_gtest(test_planner_space test/ros/space.test test/ros/test_space.cpp)
  target_link_libraries(test_planner_space GSL::gsl ${catkin_LIBRARIES})
  add_dependencies(test_planner_space ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # Field paths: the turn through the axis from the state ~field_state reports, safe on auto and snapping on direct,
  # a plan in another frame, the published trajectory, ~reach's direct move, bad input.
  add_rostest_gtest(test_planner_paths test/ros/paths.test test/ros/test_paths.cpp)
  target_link_libraries(test_planner_paths mscr_core ${catkin_LIBRARIES})
  add_dependencies(test_planner_paths ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # Several clients at once get the answers they get alone, and nothing hangs.
  add_rostest_gtest(test_planner_concurrency test/ros/concurrency.test test/ros/test_concurrency.cpp)
  target_link_libraries(test_planner_concurrency ${catkin_LIBRARIES})
  add_dependencies(test_planner_concurrency ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # What a hostile test found, each a regression: far stamps on clicks and services, NUL bytes in strings, a
  # subnormal advance, a flood of clicks.
  add_rostest_gtest(test_planner_hostile test/ros/hostile.test test/ros/test_hostile.cpp)
  target_link_libraries(test_planner_hostile ${catkin_LIBRARIES})
  add_dependencies(test_planner_hostile ${PROJECT_NAME}_node ${${PROJECT_NAME}_EXPORTED_TARGETS})

  # Random valid, invalid and boundary requests: the node's promises hold and its memory stays flat.
  add_rostest(test/ros/property.test DEPENDENCIES ${PROJECT_NAME}_node)

  # ~execute: a plan streamed end to end at the rate, a cancel and a new goal preempting, each refusal.
  add_rostest(test/ros/execute.test DEPENDENCIES ${PROJECT_NAME}_node)

  # A bad parameter file stops the node at startup with one line and a non-zero exit.
  add_rostest(test/ros/bad_parameters.test DEPENDENCIES ${PROJECT_NAME}_node)

  # A navigation system of coils: the currents beside every commanded field make it at the clamp placed by tf, the
  # refusals without a transform or beyond the coils, the ideal system's silence, bad calibration and limits files.
  add_rostest(test/ros/system.test DEPENDENCIES ${PROJECT_NAME}_node mscr)

  # The uniform-field model's error on /diagnostics with the 3-coil example: the tips' distance, OK within
  # ~uniform_tolerance and WARN beyond it or outside the workspace, the tool's answer for the same currents, nothing
  # from the ideal system.
  add_rostest(test/ros/uniform.test DEPENDENCIES ${PROJECT_NAME}_node mscr)

  # ~reach and ~contact in the 3-coil example's real field: the 3-D rod's answers against the tool's for known
  # currents, ~uniform_model, the press of the risen currents, refusals and the ideal system's uniform answers.
  add_rostest(test/ros/reach3.test DEPENDENCIES ${PROJECT_NAME}_node mscr)

  # ~plan in the coils' real field: an exactly uniform system's 3-D verdicts the uniform ones (the turn through the
  # axis safe, its direct route snapping where the field crosses the axis), the 8-coil example's turn where a route
  # safe in the uniform model snaps in 3-D and another is chosen (the tool's shape of its currents), ~uniform_model,
  # and the refusals of an advance change and bad requests.
  add_rostest(test/ros/plan3.test DEPENDENCIES ${PROJECT_NAME}_node mscr)

  # The simulator through ROS: its tip against the core's solve of the commanded field, the latency, the noise's
  # deviation, the snap of the direct turn through the axis, and a bad parameter stopping it with one line.
  add_rostest(test/ros/sim.test DEPENDENCIES mscr_sim_node ${PROJECT_NAME}_node mscr)

  # The closed loop on the simulator of a different catheter: ~reach_target converging, without measurements, and
  # its bad goals.
  add_rostest(test/ros/loop.test DEPENDENCIES mscr_sim_node ${PROJECT_NAME}_node)

  # The master killed and started again: the node is found again without a restart. The test starts its own master
  # (rostest's would be the one killed), so it runs as a plain script in the devel environment.
  add_test(NAME ros.master_restart
    COMMAND ${CATKIN_ENV} /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/ros/master_restart.py
            $<TARGET_FILE:${PROJECT_NAME}_node> ${PROJECT_SOURCE_DIR}/config/default.yaml)
  set_tests_properties(ros.master_restart PROPERTIES TIMEOUT 180)

  # Every launch file resolves (packages, nodes, args).
  roslaunch_add_file_check(launch DEPENDENCIES ${PROJECT_NAME}_node)
  roslaunch_add_file_check(test/ros/services.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/bad_parameters.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/workspace.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/concurrency.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/property.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/space.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/paths.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/hostile.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/system.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/uniform.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/reach3.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/plan3.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/sim.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/execute.test USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(test/ros/loop.test USE_TEST_DEPENDENCIES)

  # catkin_lint reports nothing on the package, notices included.
  find_program(CATKIN_LINT catkin_lint)
  if(CATKIN_LINT)
    add_test(NAME catkin_lint COMMAND ${CATKIN_LINT} --strict --quiet ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME catkin_lint COMMAND sh -c "echo 'catkin_lint not found: apt-get install catkin-lint' >&2; exit 1")
  endif()
endif()

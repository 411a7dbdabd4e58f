include(GoogleTest)

function(fitbench_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE fitbench::scenes fitbench::controllers fitbench::meshes
                        GTest::gtest GTest::gtest_main fitbench_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

fitbench_test(robot_model_test controllers/robot_model_test.cpp)
fitbench_test(arm_test scenes/arm_test.cpp)
fitbench_test(ft_sensor_test scenes/ft_sensor_test.cpp)
fitbench_test(loop_test scenes/loop_test.cpp)
fitbench_test(iso286_test meshes/iso286_test.cpp)
fitbench_test(filters_test controllers/filters_test.cpp)
fitbench_test(zero_wrench_test controllers/zero_wrench_test.cpp)
fitbench_test(controller_properties_test controllers/controller_properties_test.cpp)
fitbench_test(free_space_test scenes/free_space_test.cpp)

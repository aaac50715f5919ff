include(GoogleTest)

add_executable(core_tests
  analytic_plant_test.cc
  closed_loop_test.cc
  control_law_test.cc
  kanayama_test.cc
  registry_test.cc
  metrics_test.cc
  observer_test.cc
  reference_test.cc
  runner_test.cc
  scenario_yaml_test.cc
  terminal_test.cc
)
target_link_libraries(core_tests PRIVATE wmr_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_tests)

add_test(NAME cli_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_executable(mujoco_tests mujoco_plant_test.cc)
target_link_libraries(mujoco_tests PRIVATE wmr_mujoco GTest::gtest_main)
target_compile_definitions(mujoco_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mujoco_tests)

add_test(NAME mujoco_testxml COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/testxml.sh ${PROJECT_SOURCE_DIR})

add_executable(app_tests compare_test.cc model_check_test.cc)
target_link_libraries(app_tests PRIVATE wmr_app GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(app_tests)

add_test(NAME video COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_executable(alloc_tests alloc_test.cc)
target_link_libraries(alloc_tests PRIVATE wmr_app GTest::gtest_main)
target_compile_definitions(alloc_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(alloc_tests)

add_test(NAME bench_quick COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.sh $<TARGET_FILE:wmr>)

add_test(NAME bad_configs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_configs_test.sh $<TARGET_FILE:wmr> ${CMAKE_CURRENT_SOURCE_DIR}/bad_configs)

add_test(NAME interrupt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME determinism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME fuzz_regressions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions.sh $<TARGET_FILE:wmr> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)

add_test(NAME sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME output_safety COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_safety_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME memory_bounded COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
add_test(NAME full_disk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME report_scripts COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py)
add_test(NAME function_length COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length_test.py)

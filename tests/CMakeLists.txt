include(GoogleTest)

# wmr_gtest(NAME LINK library SOURCES file...): a GoogleTest binary NAME of SOURCES linked to
# the library and GoogleTest's main, with WMR_SOURCE_DIR (test_support.h), each test a ctest test.
function(wmr_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LINK" "SOURCES")
  if(NOT arg_LINK OR NOT arg_SOURCES OR arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "wmr_gtest(${name} LINK library SOURCES file...)")
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LINK} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name})
endfunction()

wmr_gtest(core_tests LINK wmr_core SOURCES
  analytic_plant_test.cc
  closed_loop_test.cc
  control_law_test.cc
  kanayama_test.cc
  lqr_test.cc
  pid_test.cc
  mpc_test.cc
  registry_test.cc
  metrics_test.cc
  motor_test.cc
  noise_delay_test.cc
  observer_test.cc
  progress_test.cc
  reference_test.cc
  runner_test.cc
  scenario_yaml_test.cc
  sensing_test.cc
  terminal_test.cc
)
target_link_libraries(core_tests PRIVATE Eigen3::Eigen)  # reference_test's dense check of the spline

add_test(NAME cli_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_conventions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_conventions_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
add_test(NAME progress_lines COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/progress_lines_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(progress_lines PROPERTIES SKIP_RETURN_CODE 77)  # no pseudo-terminal: the terminal checks skipped
# every example with every controller on both plants, full length, final error bounded
add_test(NAME examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
# renders every figure script on short real runs; the defect check catches planted defects
add_test(NAME figure_check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/figure_check_test.py $<TARGET_FILE:wmr>)
# the committed figures: each wider than one column has its <stem>-1col.pdf, text >= 7 pt
add_test(NAME one_column_figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/one_column_figures_test.py)

wmr_gtest(mujoco_tests LINK wmr_mujoco SOURCES mujoco_plant_test.cc floor_test.cc model_files_test.cc lqr_pid_mujoco_test.cc mpc_mujoco_test.cc motor_mujoco_test.cc)
wmr_gtest(encoder_tests LINK wmr_mujoco SOURCES encoder_test.cc)

add_test(NAME mujoco_testxml COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/testxml.sh ${PROJECT_SOURCE_DIR})

wmr_gtest(app_tests LINK wmr_app SOURCES compare_test.cc external_error_test.cc file_tree_test.cc index_registry_test.cc
          model_check_test.cc robot_model_test.cc wheel_contact_test.cc)

add_test(NAME video COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

wmr_gtest(alloc_tests LINK wmr_app SOURCES alloc_test.cc)

add_test(NAME bench_quick COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.sh $<TARGET_FILE:wmr>)

add_test(NAME bad_configs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_configs_test.sh $<TARGET_FILE:wmr> ${CMAKE_CURRENT_SOURCE_DIR}/bad_configs
         ${CMAKE_CURRENT_SOURCE_DIR}/bad_overlays ${PROJECT_SOURCE_DIR}/configs/paper/line.yaml)

add_test(NAME interrupt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME determinism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME fuzz_regressions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions.sh $<TARGET_FILE:wmr> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)

add_test(NAME sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
# a model file briefly away during a sweep or a compare is never a controller's failure
add_test(NAME model_away COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/model_away_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME output_safety COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_safety_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

# inputs once accepted silently or answered misleadingly: each a clear error before any run
add_test(NAME hostile_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cli_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME memory_bounded COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
add_test(NAME full_disk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})

add_test(NAME report_scripts COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py)
add_test(NAME report_robots COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_robots_test.py $<TARGET_FILE:wmr>)
add_test(NAME tune_scripts COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.py)
add_test(NAME report_protocol COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_protocol_test.py)
add_test(NAME leaderboard COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/leaderboard_test.py)
add_test(NAME evaluate COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_test.py)
set_tests_properties(evaluate PROPERTIES ENVIRONMENT "WMR_CLI=$<TARGET_FILE:wmr>")
set_tests_properties(leaderboard PROPERTIES ENVIRONMENT "WMR_CLI=$<TARGET_FILE:wmr>")
set_tests_properties(tune_scripts PROPERTIES ENVIRONMENT "WMR_CLI=$<TARGET_FILE:wmr>")
add_test(NAME function_length COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length_test.py)
# the module's parts written in Python (python/*.py): they compile, and pass pyflakes where it is installed
add_test(NAME python_lint COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_lint_test.py)
# MuJoCo stays in src/mujoco/: nothing else under src/, nor python/, includes it or calls it
add_test(NAME mujoco_room COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_room_test.py)
# the cluster recipes of docs/sweeps.md, run as written (tests/recipe_support.sh)
add_test(NAME parallel_recipe COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallel_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
add_test(NAME slurm_recipe COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR})
set_tests_properties(parallel_recipe slurm_recipe PROPERTIES TIMEOUT 1200)  # hang guards, not speed bounds
# a machine where slurmd cannot start (no cgroup support at all) skips the Slurm recipe, saying why
set_tests_properties(slurm_recipe PROPERTIES SKIP_RETURN_CODE 77)
# starts munged, slurmctld and slurmd as root: `ctest -LE slurm` (tools/test.sh --no-slurm) leaves it out
set_tests_properties(slurm_recipe PROPERTIES LABELS "slurm")
# tools/setup.sh's two layers: the main job's packages, and the tests' on top
add_test(NAME setup_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/setup_layers_test.sh ${PROJECT_SOURCE_DIR})
# every command block of README.md and docs/*.md, as written, from a fresh copy of the tree; where
# the Python module is built (not in sanitizer or fuzz builds), which the docs' Python blocks use
if(WMR_PYTHON)
  # the Python tools' outputs under the CLI's contract, reached through the module
  add_test(NAME tools_output COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools_output_test.py ${CMAKE_BINARY_DIR})
  add_test(NAME readme_commands COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py ${CMAKE_BINARY_DIR})
  set_tests_properties(readme_commands PROPERTIES TIMEOUT 3600)
  # the generated test suite: its settings give it byte for byte, held out, loadable
  add_test(NAME generated_suite COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/generate_suite_test.py ${CMAKE_BINARY_DIR})
endif()

add_test(NAME render_split COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_split_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR} $<BOOL:${WMR_SANITIZE}>)
add_test(NAME view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh $<TARGET_FILE:wmr> ${PROJECT_SOURCE_DIR} $<BOOL:${WMR_SANITIZE}>)

# Measurements that mean nothing under the sanitizers (a benchmark's timings, a run's peak memory:
# ASan's own) are left out of that pass too.
set_tests_properties(bench_quick memory_bounded PROPERTIES LABELS "not_sanitized")
# Checks of Python, packaging and plotting whose C++ side other tests run already: the sanitizer
# pass (tools/test.sh --sanitize) leaves them out with the Slurm recipe, which keeps CI short.
set_tests_properties(report_scripts report_protocol leaderboard evaluate tune_scripts function_length python_lint mujoco_room setup_layers figure_check
                     one_column_figures PROPERTIES LABELS "not_sanitized")

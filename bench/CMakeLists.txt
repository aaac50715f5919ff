# Google Benchmark is a test-only package (tools/setup.sh --tests); `wmr bench` needs none of it.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: no build/bench/wmr_microbench (tools/setup.sh --tests installs it)")
  return()
endif()
add_executable(wmr_microbench micro_bench.cc)
target_link_libraries(wmr_microbench PRIVATE wmr_app benchmark::benchmark)
target_compile_definitions(wmr_microbench PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

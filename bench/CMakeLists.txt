find_package(benchmark REQUIRED)
add_executable(wmr_microbench micro_bench.cc)
target_link_libraries(wmr_microbench PRIVATE wmr_app benchmark::benchmark)
target_compile_definitions(wmr_microbench PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

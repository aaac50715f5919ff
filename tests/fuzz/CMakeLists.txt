# Built only with clang and -DWMR_FUZZ=ON (tools/fuzz.sh does both in build-fuzz/).
add_executable(scenario_fuzz scenario_fuzz.cc)
target_link_libraries(scenario_fuzz PRIVATE wmr_core)
target_compile_options(scenario_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

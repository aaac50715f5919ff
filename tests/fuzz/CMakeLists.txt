# Built only with clang and -DWMR_FUZZ=ON (tools/fuzz.sh and tools/test.sh --sanitize: build-sanitize/).
add_executable(scenario_fuzz scenario_fuzz.cc)
target_link_libraries(scenario_fuzz PRIVATE wmr_core)
target_compile_options(scenario_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# sweep files: vary and sets, drawn and validated (links the application layer for the draws)
add_executable(sweep_fuzz sweep_fuzz.cc)
target_link_libraries(sweep_fuzz PRIVATE wmr_app)
target_compile_definitions(sweep_fuzz PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(sweep_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(sweep_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# libFuzzer harnesses, one per reader in readers.hpp (docs/testing.md). Built only with
# -DARMCAL_FUZZ=ON (clang), where the whole tree carries ASan + UBSan and the library carries
# libFuzzer's coverage instrumentation. fuzz_<name> starts from the committed seeds in
# corpus/<name>/ and regressions/<name>/; scripts/fuzz.sh runs them all for a time budget.
set(ARMCAL_FUZZERS marker_map dictionary robot_model urdf dataset joints_csv simulation_truth camera hand_eye
    image render_truth run_config joint_map detections calibration_report fk_check capture_poses stage_stamp ik ik_targets)
add_custom_target(fuzzers)
foreach(name ${ARMCAL_FUZZERS})
  add_executable(fuzz_${name} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE ARMCAL_FUZZ_READER="${name}")
  target_link_libraries(fuzz_${name} PRIVATE armcal::armcal)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(fuzzers fuzz_${name})
endforeach()

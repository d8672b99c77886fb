find_package(nlohmann_json 3 REQUIRED)
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE wheelset::kin wheelset_build_flags GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE
  WHEELSET_CLI="$<TARGET_FILE:wheelset-kin>"
  WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
  WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
add_dependencies(test_cli wheelset-kin)
gtest_discover_tests(test_cli PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The plotting module of --out (PLplot), in-process.
add_executable(test_plots test_plots.cpp)
target_link_libraries(test_plots PRIVATE wheelset_cli wheelset_plplot wheelset_build_flags
                      GTest::gtest_main)
gtest_discover_tests(test_plots PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The safety rules of --out (result_folder.hpp), in-process and through the executable.
add_executable(test_output_folder test_output_folder.cpp)
target_link_libraries(test_output_folder PRIVATE wheelset_cli wheelset_build_flags GTest::gtest_main)
target_compile_definitions(test_output_folder PRIVATE
  WHEELSET_CLI="$<TARGET_FILE:wheelset-kin>"
  WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}")
add_dependencies(test_output_folder wheelset-kin)
gtest_discover_tests(test_output_folder PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# --uncertainty (uncertainty.hpp): quantiles, defaults, reproducibility, calibration, in-process.
add_executable(test_uncertainty test_uncertainty.cpp)
target_link_libraries(test_uncertainty PRIVATE wheelset_cli wheelset_build_flags GTest::gtest_main)
target_compile_definitions(test_uncertainty PRIVATE
  WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
  WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
gtest_discover_tests(test_uncertainty PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The tsi and map subcommands (design_conicity.hpp, tsi.hpp, conicity_map.hpp), end to end.
add_executable(test_design_conicity test_design_conicity.cpp)
target_link_libraries(test_design_conicity PRIVATE wheelset::kin wheelset_build_flags
                      GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_design_conicity PRIVATE
  WHEELSET_CLI="$<TARGET_FILE:wheelset-kin>"
  WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
  WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
add_dependencies(test_design_conicity wheelset-kin)
gtest_discover_tests(test_design_conicity PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The batch and merge subcommands (batch.hpp, batch_manifest.hpp, batch_summary.hpp): the
# manifest, shards and line analysis in-process; the rest end to end through the executable.
add_executable(test_batch test_batch.cpp)
target_link_libraries(test_batch PRIVATE wheelset_cli wheelset_build_flags GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch PRIVATE
  WHEELSET_CLI="$<TARGET_FILE:wheelset-kin>"
  WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
  WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
add_dependencies(test_batch wheelset-kin)
gtest_discover_tests(test_batch PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

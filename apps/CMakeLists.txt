add_executable(wheelset-kin wheelset-kin/main.cpp)
target_link_libraries(wheelset-kin PRIVATE wheelset_cli wheelset_build_flags)
install(TARGETS wheelset-kin)

# Writes profiles/S1002.csv, profiles/UIC60.csv (and the other standard profiles) from their
# published definitions.
add_executable(wheelset-profiles generate-profiles/main.cpp)
target_link_libraries(wheelset-profiles PRIVATE wheelset::profiles wheelset_build_flags)
install(TARGETS wheelset-profiles)

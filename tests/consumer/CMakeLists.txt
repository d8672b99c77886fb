cmake_minimum_required(VERSION 3.25)
project(wheelset_consumer LANGUAGES CXX)
find_package(wheelset_kin CONFIG REQUIRED)
# The README's example, against everything.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wheelset::kin)
# The EN 15302 conicity of a Δr table needs only the smallest target (the standard library).
add_executable(consumer_conicity conicity.cpp)
target_link_libraries(consumer_conicity PRIVATE wheelset::core)

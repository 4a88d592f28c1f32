# A downstream project: finds an installed ravac and links libravac.
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<ravac prefix>
cmake_minimum_required(VERSION 3.16)
project(ravac_consumer LANGUAGES C)

find_package(ravac REQUIRED)

add_executable(ravac-consumer main.c)
target_link_libraries(ravac-consumer PRIVATE ravac::ravac_shared)
set_target_properties(ravac-consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

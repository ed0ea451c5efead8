# A project of its own, outside maintbot's build, that uses the installed package the way a
# user's would: find_package(maintbot CONFIG), the exported targets, and the installed data.
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<maintbot's prefix>
cmake_minimum_required(VERSION 3.22)
project(maintbot_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(maintbot 0.1 CONFIG REQUIRED)

add_executable(maintbot_consumer main.cpp)
target_link_libraries(maintbot_consumer PRIVATE maintbot::planning maintbot::execution
                                                maintbot::sim)
# The consumer's choice of where its data comes from: the package's installed scenarios/robots.
target_compile_definitions(maintbot_consumer PRIVATE CONSUMER_DATA_DIR="${maintbot_DATA_DIR}")

# A program outside the gnssguard tree, built against an installed gnssguard only (find_package).
cmake_minimum_required(VERSION 3.25)
project(gnssguard_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(gnssguard 0.1 REQUIRED)
add_executable(monitor_segment monitor_segment.cpp)
target_link_libraries(monitor_segment PRIVATE gnssguard::gnssguard)

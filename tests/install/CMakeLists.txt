# A tiny consumer of the installed package: what a robot stack's CMakeLists.txt looks like.
cmake_minimum_required(VERSION 3.25)
project(csg_consumer LANGUAGES CXX)
find_package(csg REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE csg::csg)

add_executable(app_localize localize.cpp)
target_link_libraries(app_localize PRIVATE csg::csg)

# A tiny project outside setik's build tree that consumes an installed setik the way users do:
# find_package(setik) + target_link_libraries(... setik::setik). Built by tests/script_find_package.sh.
cmake_minimum_required(VERSION 3.22)
project(setik_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(setik 0.1 REQUIRED)
message(STATUS "setik ${setik_VERSION} from ${setik_DIR}")

add_executable(setik_consumer main.cpp)
target_link_libraries(setik_consumer PRIVATE setik::setik)

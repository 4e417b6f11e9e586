# libFuzzer targets (clang only). Configure a separate build with
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DSETIK_BUILD_FUZZERS=ON
# Every fuzz/fuzz_*.cpp becomes one target; scripts/run-fuzzers.sh runs each for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SETIK_BUILD_FUZZERS needs clang (configure with CXX=clang++)")
endif()
file(GLOB SETIK_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${SETIK_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE setik ${OpenCV_LIBS} yaml-cpp)
  target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE SETIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # scenario inputs: ../robots
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

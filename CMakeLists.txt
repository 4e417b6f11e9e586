cmake_minimum_required(VERSION 3.22)
project(setik VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SETIK_BUILD_TESTS "Build the test suite" ON)
option(SETIK_BUILD_TOOLS "Build the setik command-line program" ON)
option(SETIK_BUILD_BENCHMARKS "Build the Google Benchmark targets (KDL peer included)" ON)
option(SETIK_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(SETIK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SETIK_TEST_SLURM "Test the Slurm sweep scripts on a one-node Slurm cluster started by the test (slurm-wlm, munge)" OFF)
option(SETIK_BUILD_ROS "Build the ROS 1 node, simulator and `setik replay` when ROS is found (ros/)" ON)
option(SETIK_BENCH_PCL "Benchmark and test the perception against PCL's nearest-point search (libpcl-dev; bench and tests only)" OFF)

if(SETIK_BUILD_FUZZERS)
  # Coverage instrumentation + ASan/UBSan for the library too, so the fuzzers see inside it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SETIK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(console_bridge REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(fcl 0.7 REQUIRED)  # exact distances for the simulation judge
find_package(embree 3 REQUIRED)   # BVH ray casting and closest-point queries on triangle meshes
find_package(assimp REQUIRED)     # mesh files (STL, COLLADA, ...) referenced by URDFs

# ---------------------------------------------------------------- field lists
# The members and field lists of the configuration and summary structs are written from
# schema/ (scripts/generate_fields.py) into the build tree when CMake configures; a change to a
# schema file or to the generator configures again, and only the changed files are rewritten.
# Debian's interpreter /usr/bin/python3 (with python3-yaml) runs it, as it runs the bindings:
# another python3 may come first on PATH.
set(SETIK_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the field generator, the bindings and their tests")
set(SETIK_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/generated/include)
file(GLOB_RECURSE SETIK_SCHEMAS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schema/*.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${SETIK_SCHEMAS} ${PROJECT_SOURCE_DIR}/scripts/generate_fields.py)
execute_process(
  COMMAND ${SETIK_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/generate_fields.py
          ${PROJECT_SOURCE_DIR}/schema ${SETIK_GENERATED_INCLUDE}
  RESULT_VARIABLE setik_fields_result ERROR_VARIABLE setik_fields_error)
if(NOT setik_fields_result EQUAL 0)
  message(FATAL_ERROR "the field lists could not be written from schema/: ${setik_fields_error}")
endif()

# ---------------------------------------------------------------- library
file(GLOB_RECURSE SETIK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(setik SHARED ${SETIK_SOURCES})
add_library(setik::setik ALIAS setik)
# The library compiles as a unity build by default: its files in batches of 8 share one
# compiler run each (each file's headers, Eigen above all, are parsed and instantiated once a
# batch instead of once a file), which takes the library's compile time from about 480 s to
# about 190 s of compile jobs. A file's own helpers live in an anonymous namespace; two files
# of a batch must not define the same name there (a shared helper belongs in a header).
# The SIMD kernels, built with their own flags, are compiled on their own.
option(SETIK_UNITY_BUILD "compile the library as a unity build (batches of 8 files)" ON)
set_target_properties(setik PROPERTIES UNITY_BUILD ${SETIK_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
target_include_directories(setik PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${SETIK_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(setik
  PUBLIC Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2 ${console_bridge_LIBRARIES} yaml-cpp
          ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads fcl embree assimp::assimp)
target_include_directories(setik SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${console_bridge_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_options(setik PRIVATE -Wall -Wextra)
# x86-64: the inner loops also come in AVX and AVX-512 builds, chosen at run time by what the
# CPU supports (include/setik/simd.hpp); without fused multiply-add, so that every build gives
# the same bits. Every AVX CPU has popcnt; GCC 12 warns (maybe-uninitialized) inside its own
# AVX-512 intrinsics (maybe-uninitialized, and uninitialized where _mm512_undefined_ps() feeds
# a masked builtin).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(setik PRIVATE SETIK_X86_DISPATCH)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/render/cast_kernel_avx.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx;-ffp-contract=off")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/perception/kernels_avx.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx;-mpopcnt;-ffp-contract=off")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/perception/kernels_avx512.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx512f;-mpopcnt;-ffp-contract=off;-Wno-maybe-uninitialized;-Wno-uninitialized")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/render/cast_kernel_avx512.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx512f;-ffp-contract=off;-Wno-maybe-uninitialized")
endif()
set_target_properties(setik PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_definitions(setik PRIVATE SETIK_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/setik"
  SETIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(cmake/ReplayAssets.cmake)  # three.js + page template embedded for the replay page

# ---------------------------------------------------------------- tools
if(SETIK_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  file(GLOB SETIK_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
  add_executable(setik_cli ${SETIK_TOOL_SOURCES})
  set_target_properties(setik_cli PROPERTIES OUTPUT_NAME setik)
  target_link_libraries(setik_cli PRIVATE setik CLI11::CLI11 nlohmann_json::nlohmann_json
                        ${OpenCV_LIBS} yaml-cpp Threads::Threads)
  target_include_directories(setik_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_options(setik_cli PRIVATE -Wall -Wextra)
  install(TARGETS setik_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------- install + package
include(CMakePackageConfigHelpers)
install(TARGETS setik EXPORT setikTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The SIMD wrappers (simd_*.hpp, not simd.hpp) serve the library's own kernels, built with their
# own instruction-set flags: not installed.
install(DIRECTORY include/setik ${SETIK_GENERATED_INCLUDE}/setik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "simd_*.hpp" EXCLUDE)
# Data shipped with setik (robots, scenarios, plotting scripts); a directory that is absent from
# the checkout (e.g. not written yet) is skipped rather than failing the install.
foreach(data_dir robots scenarios python)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${data_dir})
    install(DIRECTORY ${data_dir} DESTINATION ${CMAKE_INSTALL_DATADIR}/setik)
  endif()
endforeach()
install(EXPORT setikTargets NAMESPACE setik:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setik)
configure_package_config_file(cmake/setikConfig.cmake.in
  ${PROJECT_BINARY_DIR}/setikConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setik)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/setikConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/setikConfig.cmake ${PROJECT_BINARY_DIR}/setikConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setik)

# ---------------------------------------------------------------- Python bindings
# `import setik` (pybind11). On by default when pybind11 and the Python headers are found;
# SETIK_PYTHON_EXECUTABLE (above) is the interpreter built for and tested with. Sanitizer/fuzzer
# builds skip it: an instrumented extension cannot be loaded into an uninstrumented interpreter.
set(setik_python_default OFF)
set(setik_python_why "")
if(SETIK_SANITIZE OR SETIK_BUILD_FUZZERS)
  set(setik_python_why "sanitizer/fuzzer build")
else()
  set(Python_EXECUTABLE ${SETIK_PYTHON_EXECUTABLE})
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(setik_python_default ON)
  else()
    set(setik_python_why "pybind11 or the Python headers not found: install pybind11-dev python3-dev")
  endif()
endif()
option(SETIK_BUILD_PYTHON "Build the Python bindings (import setik)" ${setik_python_default})
if(SETIK_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "SETIK_BUILD_PYTHON=ON: ${setik_python_why}")
  endif()
  message(STATUS "setik: Python bindings for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
  add_subdirectory(bindings/python)
else()
  if(setik_python_why STREQUAL "")
    set(setik_python_why "SETIK_BUILD_PYTHON=OFF")
  endif()
  message(STATUS "setik: Python bindings skipped (${setik_python_why})")
endif()

# ---------------------------------------------------------------- PCL peer (bench + one test)
# PCL's nearest-point searches (organized, kd-tree, octree) on the self-filtered cloud, the peer
# of the depth-space distances in bench_perception and test_pcl_nearest. PCL never reaches the
# library: only the static setik_pcl_peers and its two users link it.
if(SETIK_BENCH_PCL)
  find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree octree search)
  message(STATUS "setik: PCL ${PCL_VERSION} peer for the perception benchmark and test")
  add_library(setik_pcl_peers STATIC ${PROJECT_SOURCE_DIR}/bench/pcl_peers.cpp)
  target_link_libraries(setik_pcl_peers PUBLIC setik ${PCL_LIBRARIES})
  target_include_directories(setik_pcl_peers SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
  target_compile_definitions(setik_pcl_peers PUBLIC ${PCL_DEFINITIONS} SETIK_HAVE_PCL=1)
  target_compile_options(setik_pcl_peers PRIVATE -Wall -Wextra)
endif()

# ---------------------------------------------------------------- tests, benchmarks, fuzzers
if(SETIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SETIK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SETIK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(SETIK_BUILD_ROS)
  add_subdirectory(ros)
else()
  message(STATUS "setik: SETIK_BUILD_ROS=OFF: the ROS node, simulator, `setik replay` and the ROS tests are skipped")
endif()

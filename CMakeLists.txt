cmake_minimum_required(VERSION 3.18)
# C is enabled because CMake's FindHDF5 needs it.
project(vanedem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(VANEDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VANEDEM_OPENMP "Build with OpenMP, for vanedem run --threads N (a run uses 1 thread unless asked)" ON)
if(VANEDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)

# The revision of the engine's sources, recorded in every output file; regenerated at every build
# (the header changes only when the revision does).
add_custom_target(vanedem_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/engine/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.hpp)

add_library(vanedem_core STATIC
  engine/params.cpp
  engine/config.cpp
  engine/packing.cpp
  engine/neighbour_list.cpp
  engine/simulation.cpp
  engine/recorder.cpp
  engine/h5_writer.cpp
  engine/run.cpp
  engine/h5_reader.cpp
  engine/xdmf_writer.cpp
  engine/show.cpp
  engine/lammps_export.cpp
  engine/lammps_import.cpp
)
target_include_directories(vanedem_core PUBLIC engine ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_link_libraries(vanedem_core PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES})
target_compile_options(vanedem_core PRIVATE -Wall -Wextra)
# `omp simd` loops (reductions whose order does not matter) vectorise with or without OpenMP.
target_compile_options(vanedem_core PUBLIC -fopenmp-simd)
if(VANEDEM_OPENMP)
  find_package(OpenMP REQUIRED)
  target_link_libraries(vanedem_core PUBLIC OpenMP::OpenMP_CXX)
else()
  target_compile_options(vanedem_core PUBLIC -Wno-unknown-pragmas)  # the force loop's, unused
endif()

add_dependencies(vanedem_core vanedem_version)

add_executable(vanedem engine/main.cpp)
target_link_libraries(vanedem PRIVATE vanedem_core)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests/cpp)
endif()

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

# The engine in three layers (engine/layers.cmake, checked at every build): the physics depends
# on Eigen only, the measurements on the physics, the I/O (experiment files, HDF5, XDMF, the
# commands) on both and on HDF5 and toml11.
add_custom_target(vanedem_layers
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/engine/layers.cmake
  COMMENT "engine/layers.cmake: the physics includes neither the measurements nor the I/O")

add_library(vanedem_physics STATIC
  engine/params.cpp
  engine/packing.cpp
  engine/neighbour_list.cpp
  engine/integrator.cpp
  engine/simulation.cpp
)
target_include_directories(vanedem_physics PUBLIC engine)
target_link_libraries(vanedem_physics PUBLIC Eigen3::Eigen)
# `omp simd` loops (reductions whose order does not matter) vectorise with or without OpenMP.
target_compile_options(vanedem_physics PUBLIC -fopenmp-simd)
if(VANEDEM_OPENMP)
  find_package(OpenMP REQUIRED)
  target_link_libraries(vanedem_physics PUBLIC OpenMP::OpenMP_CXX)
else()
  target_compile_options(vanedem_physics PUBLIC -Wno-unknown-pragmas)  # the force loop's, unused
endif()
add_dependencies(vanedem_physics vanedem_layers)

add_library(vanedem_measurement STATIC engine/recorder.cpp)
target_link_libraries(vanedem_measurement PUBLIC vanedem_physics)

add_library(vanedem_io STATIC
  engine/config.cpp
  engine/h5_writer.cpp
  engine/run.cpp
  engine/checkpoint.cpp
  engine/h5_reader.cpp
  engine/xdmf_writer.cpp
  engine/show.cpp
  engine/lammps_export.cpp
  engine/lammps_import.cpp
)
target_include_directories(vanedem_io PUBLIC ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_link_libraries(vanedem_io PUBLIC vanedem_measurement ${HDF5_C_LIBRARIES})
add_dependencies(vanedem_io vanedem_version)
foreach(lib vanedem_physics vanedem_measurement vanedem_io)
  target_compile_options(${lib} PRIVATE -Wall -Wextra)
endforeach()

# All of it, for the command and the tests.
add_library(vanedem_core INTERFACE)
target_link_libraries(vanedem_core INTERFACE vanedem_io)

add_executable(vanedem engine/main.cpp)
target_link_libraries(vanedem PRIVATE vanedem_core)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests/cpp)
endif()

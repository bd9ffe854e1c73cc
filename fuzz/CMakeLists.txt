# libFuzzer targets for the engine's input readers, built with clang (Debian: clang-14 and
# libclang-rt-14-dev) under AddressSanitizer and UndefinedBehaviorSanitizer. A project of its own,
# configured by mk/fuzz.mk (`make fuzz`) into build-fuzz/:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.18)
project(vanedem_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

get_filename_component(VANEDEM_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
# The engine sources fuzzed (another tree may be given, e.g. a patched copy).
set(VANEDEM_ENGINE_DIR "${VANEDEM_ROOT}/engine" CACHE PATH "engine sources to fuzz")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Every UB check aborts (so libFuzzer sees it as a crash), float-cast-overflow included.
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# Only the input readers and what they call: no HDF5, no simulation.
add_library(vanedem_readers STATIC
  ${VANEDEM_ENGINE_DIR}/params.cpp
  ${VANEDEM_ENGINE_DIR}/config.cpp
  ${VANEDEM_ENGINE_DIR}/packing.cpp)
target_include_directories(vanedem_readers PUBLIC ${VANEDEM_ENGINE_DIR})
target_link_libraries(vanedem_readers PUBLIC Eigen3::Eigen)
target_compile_options(vanedem_readers PUBLIC ${SAN} -fsanitize=fuzzer-no-link)
target_link_options(vanedem_readers PUBLIC -fsanitize=address,undefined)

foreach(t fuzz_toml fuzz_csv)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE vanedem_readers)
  target_compile_definitions(${t} PRIVATE VANEDEM_SOURCE_DIR="${VANEDEM_ROOT}")
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()

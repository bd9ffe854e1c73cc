# Writes version.hpp with the revision of the engine's sources (engine/, CMakeLists.txt), so that
# the binary, and the runs that depend on it, change only when the engine does.
# Called at every build: cmake -DSRC=... -DOUT=... -DVERSION=... -P version.cmake
set(REV "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" log -1 --format=%h -- engine CMakeLists.txt
                  WORKING_DIRECTORY "${SRC}" OUTPUT_VARIABLE REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain -- engine CMakeLists.txt
                  WORKING_DIRECTORY "${SRC}" OUTPUT_VARIABLE DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT REV)
    set(REV "unknown")
  elseif(DIRTY)
    set(REV "${REV}-dirty")
  endif()
endif()
set(VANEDEM_REVISION "${REV}")
set(PROJECT_VERSION "${VERSION}")
configure_file("${SRC}/engine/version.hpp.in" "${OUT}" @ONLY)

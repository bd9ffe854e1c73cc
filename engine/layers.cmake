# The layers of the engine, checked at every build (CMakeLists.txt, target vanedem_layers): each
# file of a layer may include only the engine's headers of its own layer and of the layers below
# it, the standard library and, in the physics, Eigen; HDF5, toml11 and CLI11 only in the I/O.
#
#   physics      beads, parameters and their derivation, the contact law, vane and disc, the
#                integrator, the neighbour list, the simulation, the packing (Eigen only)
#   measurement  the probe, the energies, the layers, the recorder (what the figures read)
#   io           the experiment files (toml11), the HDF5 and XDMF files, the commands
#
#   cmake -DSRC=<source dir> -P engine/layers.cmake
set(PHYSICS beads.hpp cell_key.hpp contact_law.hpp errors.hpp integrator.hpp integrator.cpp neighbour_list.hpp state_io.hpp
    neighbour_list.cpp packing.hpp packing.cpp params.hpp params.cpp partial_step.hpp
    simulation.hpp simulation.cpp threads.hpp vane.hpp vec3.hpp)
set(MEASUREMENT energy.hpp layer.hpp probe.hpp recorder.hpp recorder.cpp)
set(ALLOWED_SYSTEM_PHYSICS "Eigen/")

function(check_layer files allowed_engine layer)
  foreach(f ${files})
    file(STRINGS "${SRC}/engine/${f}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      if(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
        set(h "${CMAKE_MATCH_1}")
        list(FIND allowed_engine "${h}" at)
        if(at LESS 0)
          message(FATAL_ERROR "engine/${f} (${layer}) includes \"${h}\", which is not of its layer or below (engine/layers.cmake)")
        endif()
      elseif(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
        set(h "${CMAKE_MATCH_1}")
        if(h MATCHES "hdf5|H5|toml|CLI")
          message(FATAL_ERROR "engine/${f} (${layer}) includes <${h}>: only the I/O may (engine/layers.cmake)")
        endif()
        if(h MATCHES "/" AND NOT h MATCHES "^${ALLOWED_SYSTEM_PHYSICS}")
          message(FATAL_ERROR "engine/${f} (${layer}) includes <${h}>, not the standard library or Eigen (engine/layers.cmake)")
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()

check_layer("${PHYSICS}" "${PHYSICS}" physics)
check_layer("${MEASUREMENT}" "${PHYSICS};${MEASUREMENT}" measurement)

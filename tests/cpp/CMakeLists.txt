find_package(GTest REQUIRED)

set(VANEDEM_TESTS
  test_contact_law
  test_vane
  test_restitution
  test_rolling
  test_single_bead_vane
  test_vane_contacts
  test_probe
  test_energy_ledger
  test_neighbour_list
  test_packing
  test_determinism
  test_input_errors
  test_fuzz_regressions
  test_spreader
  test_lammps_files
  test_checkpoint
)
foreach(t ${VANEDEM_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE vanedem_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE
    VANEDEM_BINARY="$<TARGET_FILE:vanedem>"
    VANEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${t} vanedem)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
# The thread tests run 2 and 3 threads: ctest -jN counts them as 3 jobs, so that they do not
# share the cores with other tests (OpenMP threads that wait spin, and slow each other down).
set_tests_properties(test_determinism PROPERTIES PROCESSORS 3)
set_tests_properties(test_energy_ledger PROPERTIES PROCESSORS 2)
set_tests_properties(test_checkpoint PROPERTIES PROCESSORS 2)

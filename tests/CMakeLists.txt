# One test program per subsystem, mirroring src/. Labels: fast (no SUMO), sumo.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

set(NOISEVSL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# Shared fixtures (tests/testing/fixtures.h): temporary folders, file reads, DbNear.
add_library(noisevsl_testing STATIC testing/fixtures.cc)
target_include_directories(noisevsl_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(noisevsl_testing PUBLIC GTest::gtest GTest::gmock)

# tests/<layer>/ mirrors src/<layer>/. Labelled by cost: `*_sumo_test.cc` need SUMO
# (libsumo, netconvert) and form test_<layer>_sumo, label `sumo`; every other `*_test.cc`
# forms test_<layer>, label `fast` (no SUMO; runs under ASan+UBSan in CI).
function(noisevsl_test_program target label srcs)
  add_executable(${target} ${srcs})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN} noisevsl_testing GTest::gtest GTest::gtest_main GTest::gmock rapidcheck nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    NOISEVSL_TEST_DATA_DIR="${NOISEVSL_TEST_DATA_DIR}"
    NOISEVSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NOISEVSL_BINARY="$<TARGET_FILE:noisevsl>"
    NOISEVSL_TEST_WITH_SUMO=$<BOOL:${NOISEVSL_WITH_SUMO}>)
  add_dependencies(${target} noisevsl)
  gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# noisevsl_test_suite(<folder> <libraries>...): the fast program links <libraries> only
# (a layer's tests link that layer alone: a test of a layer cannot use a layer above it).
function(noisevsl_test_suite name)
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cc)
  set(fast ${all})
  list(FILTER fast EXCLUDE REGEX "_sumo_test\\.cc$")
  set(sumo ${all})
  list(FILTER sumo INCLUDE REGEX "_sumo_test\\.cc$")
  if(fast)
    noisevsl_test_program(test_${name} fast "${fast}" ${ARGN})
  endif()
  if(sumo AND NOISEVSL_WITH_SUMO)
    noisevsl_test_program(test_${name}_sumo sumo "${sumo}" ${ARGN} noisevsl_sumo)
  endif()
endfunction()

foreach(suite common network acoustics traffic control demand config live results sim run experiment campaign report)
  noisevsl_test_suite(${suite} noisevsl_${suite})
endforeach()
noisevsl_test_suite(cli noisevsl_core)
noisevsl_test_suite(fuzz noisevsl_core)  # replays the fuzz corpora through every parser
if(NOISEVSL_WITH_SUMO)
  # tests/sim reads SUMO's net.xml with pugixml; tests/run checks SUMO's state through
  # libsumo around the adapter (hgv_limit_sumo_test.cc).
  find_package(pugixml REQUIRED)
  find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake NO_DEFAULT_PATH)
  target_link_libraries(test_sim_sumo PRIVATE pugixml::pugixml)
  target_link_libraries(test_run_sumo PRIVATE SUMO::libsumocpp)
endif()

# Every public header compiles alone (libosmium rule): one translation unit per header,
# built as part of the tests.
file(GLOB_RECURSE NOISEVSL_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/noisevsl/*.h)
set(header_tus)
foreach(h ${NOISEVSL_PUBLIC_HEADERS})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${h})
  string(MAKE_C_IDENTIFIER ${rel} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${rel}\"  // must compile alone\n")
  list(APPEND header_tus ${tu})
endforeach()
add_library(noisevsl_header_check OBJECT ${header_tus})
target_link_libraries(noisevsl_header_check PRIVATE noisevsl_core)

# The layer rule on every include (docs/conventions.md §Layers).
add_test(NAME Layers.IncludesGoDownwardOnly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.IncludesGoDownwardOnly PROPERTIES LABELS fast)

# Scale-out end to end (docs/cluster.md): the emitted Slurm scripts on a real one-node Slurm
# started by the test (root; installs slurm-wlm and munge if missing) and the GNU parallel
# script, each against a local `noisevsl experiment`. Label `cluster` (not in
# scripts/run-tests.sh: they install packages and start daemons); CI runs them with
# `ctest -L cluster`. Exit 77 = skipped (the scheduler cannot start; the test says why).
if(NOISEVSL_WITH_SUMO)
  foreach(t slurm parallel)
    add_test(NAME Cluster.${t}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/${t}_test.sh $<TARGET_FILE:noisevsl> ${PROJECT_SOURCE_DIR})
    set_tests_properties(Cluster.${t} PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 1200
                         RUN_SERIAL TRUE ENVIRONMENT "SUMO_HOME=/usr/share/sumo")
  endforeach()
endif()

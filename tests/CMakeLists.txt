# One test program per subsystem, mirroring src/. Labels: fast (no SUMO), sumo.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

set(NOISEVSL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# Shared fixtures (tests/testing/fixtures.h): temporary folders, file reads, DbNear.
add_library(noisevsl_testing STATIC testing/fixtures.cc)
target_include_directories(noisevsl_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(noisevsl_testing PUBLIC GTest::gtest GTest::gmock)

function(noisevsl_test_suite name label)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs})
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE ${ARGN} noisevsl_testing GTest::gtest GTest::gtest_main GTest::gmock rapidcheck nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${name} PRIVATE
    NOISEVSL_TEST_DATA_DIR="${NOISEVSL_TEST_DATA_DIR}"
    NOISEVSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NOISEVSL_BINARY="$<TARGET_FILE:noisevsl>")
  add_dependencies(test_${name} noisevsl)
  gtest_discover_tests(test_${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# Each suite links its own layer only (src/CMakeLists.txt): a test of a layer cannot use
# a layer above it.
foreach(suite common acoustics traffic control config demand live results report)
  noisevsl_test_suite(${suite} fast noisevsl_${suite})
endforeach()
noisevsl_test_suite(cli fast noisevsl_core)
noisevsl_test_suite(fuzz fast noisevsl_core)  # replays the fuzz corpora through every parser
if(NOISEVSL_WITH_SUMO)
  foreach(suite sim experiment)
    noisevsl_test_suite(${suite} sumo noisevsl_experiment noisevsl_sumo)
  endforeach()
  # tests/sim reads SUMO's net.xml with pugixml and checks SUMO's state through libsumo.
  if(TARGET test_sim)
    find_package(pugixml REQUIRED)
    find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake NO_DEFAULT_PATH)
    target_link_libraries(test_sim PRIVATE pugixml::pugixml SUMO::libsumocpp)
  endif()
  # Fast tests of SUMO-independent parts of the sim/experiment layers (fakes).
  noisevsl_test_suite(sim_fast fast noisevsl_experiment)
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

# One test program per subsystem, mirroring src/. Labels: fast (no SUMO), sumo.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

set(NOISEVSL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(noisevsl_test_suite name label)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs})
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock rapidcheck nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${name} PRIVATE
    NOISEVSL_TEST_DATA_DIR="${NOISEVSL_TEST_DATA_DIR}"
    NOISEVSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NOISEVSL_BINARY="$<TARGET_FILE:noisevsl>")
  add_dependencies(test_${name} noisevsl)
  gtest_discover_tests(test_${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(suite common acoustics traffic control config demand live results report cli)
  noisevsl_test_suite(${suite} fast noisevsl_core)
endforeach()
if(NOISEVSL_WITH_SUMO)
  foreach(suite sim experiment)
    noisevsl_test_suite(${suite} sumo noisevsl_sumo)
  endforeach()
  # tests/sim reads SUMO's net.xml with pugixml.
  if(TARGET test_sim)
    find_package(pugixml REQUIRED)
    target_link_libraries(test_sim PRIVATE pugixml::pugixml)
  endif()
  # Fast tests of SUMO-independent parts of the sim/experiment layers (fakes).
  noisevsl_test_suite(sim_fast fast noisevsl_sumo)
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

# One static library per layer (docs/conventions.md §Layers), linked downward only: a
# layer's tests link that layer alone, so a call into a layer it does not depend on fails
# to link, and tests/layers_test.sh fails on an include that goes upward.
#
#   common ← network ← config;  common ← acoustics ← traffic ← control ← demand ← config ← {live, sim, results}
#   sim, results ← run ← experiment ← campaign;  results ← report;
#   sim ← sumo (libsumo, the only SUMO code)
#
# Everything but `sumo` builds and is tested without SUMO (-DNOISEVSL_WITH_SUMO=OFF).
function(noisevsl_layer name)
  cmake_parse_arguments(L "" "" "DEPS;PRIVATE_DEPS;SOURCES" ${ARGN})
  if(NOT L_SOURCES)
    file(GLOB L_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cc)
  endif()
  if(NOT L_SOURCES)  # a layer of headers only
    add_library(noisevsl_${name} INTERFACE)
    target_link_libraries(noisevsl_${name} INTERFACE noisevsl_options ${L_DEPS})
    return()
  endif()
  add_library(noisevsl_${name} STATIC ${L_SOURCES})
  target_include_directories(noisevsl_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(noisevsl_${name} PUBLIC noisevsl_options ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS})
endfunction()

noisevsl_layer(common DEPS fmt::fmt PRIVATE_DEPS Threads::Threads)
target_compile_definitions(noisevsl_common PUBLIC NOISEVSL_VERSION="${PROJECT_VERSION}")
# Data linked into the program byte for byte (common/embedded.h).
noisevsl_embed(noisevsl_common noisevsl_cnossos_json ${PROJECT_SOURCE_DIR}/data/cnossos/coefficients.json)
noisevsl_embed(noisevsl_common noisevsl_paper_toml ${PROJECT_SOURCE_DIR}/configs/paper.toml)
noisevsl_embed(noisevsl_common noisevsl_bast_csv ${PROJECT_SOURCE_DIR}/data/bast/zst5651_2021.csv)
noisevsl_embed(noisevsl_common noisevsl_jawe_a66_csv ${PROJECT_SOURCE_DIR}/data/bast/Jawe2023_A66.csv)
noisevsl_embed(noisevsl_common noisevsl_paper_results_json ${PROJECT_SOURCE_DIR}/data/paper/paper_results.json)

noisevsl_layer(network DEPS noisevsl_common)
noisevsl_layer(acoustics DEPS noisevsl_common PRIVATE_DEPS nlohmann_json::nlohmann_json)
noisevsl_layer(traffic DEPS noisevsl_acoustics)
noisevsl_layer(control DEPS noisevsl_traffic)
noisevsl_layer(demand DEPS noisevsl_control)
noisevsl_layer(config DEPS noisevsl_demand noisevsl_network PRIVATE_DEPS tomlplusplus::tomlplusplus)
noisevsl_layer(live DEPS noisevsl_config)
noisevsl_layer(results DEPS noisevsl_config PRIVATE_DEPS nlohmann_json::nlohmann_json)
noisevsl_layer(sim DEPS noisevsl_config
               SOURCES ${PROJECT_SOURCE_DIR}/src/sim/scripted_simulator.cc
                       ${PROJECT_SOURCE_DIR}/src/sim/sumo_files.cc
                       ${PROJECT_SOURCE_DIR}/src/sim/network_xml.cc)
noisevsl_layer(run DEPS noisevsl_sim noisevsl_results)
noisevsl_layer(experiment DEPS noisevsl_run PRIVATE_DEPS nlohmann_json::nlohmann_json)
noisevsl_layer(campaign DEPS noisevsl_experiment)
noisevsl_layer(report DEPS noisevsl_results PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Every SUMO-free layer, for programs that use several (fuzz targets, benchmarks).
add_library(noisevsl_core INTERFACE)
target_link_libraries(noisevsl_core INTERFACE noisevsl_live noisevsl_campaign noisevsl_report)

# The SUMO edge: the libsumo adapter (the only code that includes libsumo).
if(NOISEVSL_WITH_SUMO)
  find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake NO_DEFAULT_PATH)
  file(GLOB NOISEVSL_SUMO_SOURCES CONFIGURE_DEPENDS sim/sumo_*.cc)
  list(FILTER NOISEVSL_SUMO_SOURCES EXCLUDE REGEX "/sumo_files\\.cc$")
  noisevsl_layer(sumo DEPS noisevsl_sim SOURCES ${NOISEVSL_SUMO_SOURCES} PRIVATE_DEPS SUMO::libsumocpp)
  target_compile_definitions(noisevsl_sumo PUBLIC NOISEVSL_WITH_SUMO=1)
endif()

file(GLOB NOISEVSL_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cc)
add_executable(noisevsl ${NOISEVSL_CLI_SOURCES})
target_include_directories(noisevsl PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(noisevsl PRIVATE noisevsl_core CLI11::CLI11 nlohmann_json::nlohmann_json)
if(NOISEVSL_WITH_SUMO)
  target_link_libraries(noisevsl PRIVATE noisevsl_sumo)
endif()
install(TARGETS noisevsl RUNTIME DESTINATION bin)

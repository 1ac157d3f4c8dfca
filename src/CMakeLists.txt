# The core library: everything that does not need SUMO.
file(GLOB NOISEVSL_CORE_SOURCES CONFIGURE_DEPENDS
  common/*.cc acoustics/*.cc traffic/*.cc control/*.cc config/*.cc demand/*.cc live/*.cc results/*.cc report/*.cc)
add_library(noisevsl_core STATIC ${NOISEVSL_CORE_SOURCES})
target_include_directories(noisevsl_core PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(noisevsl_core
  PUBLIC noisevsl_options fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(noisevsl_core PUBLIC NOISEVSL_VERSION="${PROJECT_VERSION}")
noisevsl_embed(noisevsl_core noisevsl_cnossos_json ${PROJECT_SOURCE_DIR}/data/cnossos/coefficients.json)
noisevsl_embed(noisevsl_core noisevsl_paper_toml ${PROJECT_SOURCE_DIR}/configs/paper.toml)
noisevsl_embed(noisevsl_core noisevsl_bast_csv ${PROJECT_SOURCE_DIR}/data/bast/zst5651_2021.csv)
noisevsl_embed(noisevsl_core noisevsl_paper_results_json ${PROJECT_SOURCE_DIR}/data/paper/paper_results.json)

# The SUMO edge: libsumo adapter and the experiment runner.
if(NOISEVSL_WITH_SUMO)
  find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake NO_DEFAULT_PATH)
  file(GLOB NOISEVSL_SUMO_SOURCES CONFIGURE_DEPENDS sim/*.cc experiment/*.cc)
  add_library(noisevsl_sumo STATIC ${NOISEVSL_SUMO_SOURCES})
  target_include_directories(noisevsl_sumo PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(noisevsl_sumo PUBLIC noisevsl_core PRIVATE SUMO::libsumocpp nlohmann_json::nlohmann_json)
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

cmake_minimum_required(VERSION 3.25)
project(aerie VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE ccache)
if(CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings for Aerie's own code (not for third-party headers, which are SYSTEM includes).
add_library(aerie_warnings INTERFACE)
target_compile_options(aerie_warnings INTERFACE -Wall -Wextra)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
find_program(LCM_GEN lcm-gen REQUIRED)
find_program(LCM_LOGGER lcm-logger)
find_program(LCM_LOGPLAYER lcm-logplayer)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)

enable_testing()

add_subdirectory(protocol)
add_subdirectory(coverage)
add_subdirectory(semaphore)
add_subdirectory(agent)
add_subdirectory(groundstation)
add_subdirectory(web)
add_subdirectory(console)
add_subdirectory(sim)
add_subdirectory(sil)
add_subdirectory(cli)
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(fuzz)

# `cmake --install build` (default prefix /usr/local): the programs, the systemd units where
# systemd looks for a local administrator's units, and the example configuration the units and
# deploy/README.md refer to.
install(TARGETS aerie aerie-gs aerie-agent aerie-sim aerie-console RUNTIME DESTINATION bin)
install(FILES deploy/systemd/aerie-gs.service deploy/systemd/aerie-agent.service
        DESTINATION lib/systemd/system)
install(FILES deploy/README.md DESTINATION share/aerie)
install(DIRECTORY deploy/site deploy/agent deploy/arenas deploy/fleets deploy/scenarios
        DESTINATION share/aerie)

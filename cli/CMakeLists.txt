# Text made safe for the pages below.
add_library(aerie_cli_html html_escape.cpp)
target_include_directories(aerie_cli_html PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_cli_html PRIVATE aerie_warnings)

# A campaign's results: trial rows from demo summaries, aggregates, CSV, JSON and campaign.html.
add_library(aerie_cli_campaign campaign_results.cpp campaign_html.cpp)
target_include_directories(aerie_cli_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_cli_campaign PUBLIC aerie_protocol nlohmann_json::nlohmann_json
                      PRIVATE aerie_cli_html aerie_warnings)

# A run folder's report: the flight log read back, report.html and the end-of-run table.
add_library(aerie_cli_report run_report.cpp run_report_html.cpp)
target_include_directories(aerie_cli_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_cli_report PUBLIC aerie_groundstation aerie_sil
                      nlohmann_json::nlohmann_json PRIVATE aerie_cli_html aerie_warnings)

# The operator's command line: plans, launches and inspects; not a node on the bus.
add_executable(aerie main.cpp campaign.cpp demo.cpp demo_landing.cpp detect.cpp detect_ch1.cpp
                     loopback_multicast.cpp replay.cpp)
find_package(OpenCV REQUIRED imgcodecs)
target_link_libraries(aerie PRIVATE aerie_coverage aerie_protocol aerie_groundstation aerie_web
                      aerie_sil aerie_cli_campaign aerie_cli_report aerie_perception aerie_landing opencv_imgcodecs
                      nlohmann_json::nlohmann_json CLI11::CLI11 aerie_warnings)
target_include_directories(aerie PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(aerie PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                         AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
find_package(OpenCV REQUIRED imgcodecs)
target_link_libraries(aerie PRIVATE opencv_imgcodecs)  # aerie detect reads and draws images

# The dashboard server (Boost.Beast HTTP + WebSocket) and its page, whose files are compiled into
# the library (cmake/embed_files.cmake) so the ground station serves them without the disk.
set(AERIE_WEB_ASSETS
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/dashboard.css
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/dashboard.js)
string(REPLACE ";" "|" aerie_web_asset_args "${AERIE_WEB_ASSETS}")
set(aerie_web_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
add_custom_command(
  OUTPUT ${aerie_web_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${aerie_web_embedded} -DNAMESPACE=aerie::web
          -DHEADER=web/embedded_assets.hpp -DFILES=${aerie_web_asset_args}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${AERIE_WEB_ASSETS} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the dashboard's page"
  VERBATIM)

add_library(aerie_web
  access_token.cpp
  arena_setup.cpp
  background_planner.cpp
  dashboard.cpp
  dashboard_feed.cpp
  embedded_assets.cpp
  fleet_json.cpp
  http_answers.cpp
  http_server.cpp
  replay_dashboard.cpp
  ${aerie_web_embedded})
target_include_directories(aerie_web PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_web
  PUBLIC aerie_groundstation nlohmann_json::nlohmann_json Boost::headers OpenSSL::Crypto
  PRIVATE aerie_warnings)

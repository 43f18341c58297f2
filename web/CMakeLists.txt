# HTTP + WebSocket dashboard server (filled by the operator-interface issue).
add_library(aerie_web INTERFACE)
target_link_libraries(aerie_web INTERFACE aerie_groundstation)

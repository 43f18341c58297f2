# Drop-box lease server and client (filled by the ground-station services issue).
add_library(aerie_semaphore INTERFACE)
target_link_libraries(aerie_semaphore INTERFACE aerie_protocol)

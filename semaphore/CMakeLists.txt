# Drop-box lease server and client. The client (aerie_semaphore) is what agents link; the server
# (aerie_semaphore_server) adds SQLite (through aerie_sqlite) and runs in the ground station.

add_library(aerie_semaphore lease_client.cpp)
target_link_libraries(aerie_semaphore PUBLIC aerie_protocol PRIVATE aerie_warnings)

add_library(aerie_semaphore_server lease_server.cpp lease_store.cpp)
target_link_libraries(aerie_semaphore_server
  PUBLIC aerie_semaphore aerie_protocol aerie_sqlite
  PRIVATE aerie_warnings)

# Ground station services.
add_library(aerie_groundstation INTERFACE)
target_link_libraries(aerie_groundstation INTERFACE aerie_protocol aerie_coverage aerie_semaphore
                      aerie_semaphore_server)

add_executable(aerie-gs main.cpp)
target_link_libraries(aerie-gs PRIVATE aerie_groundstation CLI11::CLI11 aerie_warnings)

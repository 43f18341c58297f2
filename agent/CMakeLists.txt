# On-board autonomy stack. The agent never links ground-station libraries.
add_library(aerie_agent INTERFACE)
target_link_libraries(aerie_agent INTERFACE aerie_protocol aerie_semaphore)

add_executable(aerie-agent main.cpp)
target_link_libraries(aerie-agent PRIVATE aerie_agent CLI11::CLI11 aerie_warnings)

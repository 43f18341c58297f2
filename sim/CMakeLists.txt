# Software-in-the-loop world and the HAL's simulated backend.
add_library(aerie_sim INTERFACE)
target_link_libraries(aerie_sim INTERFACE aerie_protocol aerie_agent)

add_executable(aerie-sim main.cpp)
target_link_libraries(aerie-sim PRIVATE aerie_sim CLI11::CLI11 aerie_warnings)

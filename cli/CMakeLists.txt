# The operator's command line: plans, launches and inspects; not a node on the bus.
add_executable(aerie main.cpp)
target_link_libraries(aerie PRIVATE aerie_coverage aerie_protocol aerie_groundstation CLI11::CLI11 aerie_warnings)

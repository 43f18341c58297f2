find_package(benchmark REQUIRED)
add_executable(protocol_bench protocol_bench.cpp)
target_link_libraries(protocol_bench PRIVATE aerie_protocol benchmark::benchmark aerie_warnings)
target_include_directories(protocol_bench PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(semaphore_bench semaphore_bench.cpp)
target_link_libraries(semaphore_bench PRIVATE aerie_semaphore_server benchmark::benchmark
                      aerie_warnings)
target_include_directories(semaphore_bench PRIVATE ${PROJECT_SOURCE_DIR})

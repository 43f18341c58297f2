aerie_test(semaphore_test
  SOURCES
    lease_store_test.cpp
    lease_server_test.cpp
    lease_client_test.cpp
    semaphore_hammer_test.cpp
  LIBS aerie_semaphore_server aerie_semaphore)

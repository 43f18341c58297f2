# Multi-target tracking: the assignment and the tracker (Eigen only).
aerie_test(tracking_test
  SOURCES
    hungarian_test.cpp
    object_tracker_test.cpp
  LIBS aerie_tracking)

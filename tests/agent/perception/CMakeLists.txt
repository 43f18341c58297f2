# The detector and its inverse projection; the rendered test frames come from the simulator's
# camera (tests may use sim/).
aerie_test(perception_test
  SOURCES
    colour_table_test.cpp
    detector_test.cpp
    inverse_projection_test.cpp
    object_observer_test.cpp
    perception_params_test.cpp
    shape_test.cpp
  LIBS aerie_perception aerie_hal_sim_camera
  PROPERTIES TIMEOUT 600)

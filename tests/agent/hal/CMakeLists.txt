# The HAL's backends. The simulator backend: its wire form alone, RemoteHal against a SimHal and
# HalServer of a twin world in the same process, the camera's settings from a scenario file
# against the simulator's loader, the renderer against OpenCV's projections, the frame renderer
# in the caller and on its own thread, and RemoteCamera against SimHal's frames (this test links
# the simulator; the agent never does).
aerie_test(hal_sim_test
  SOURCES
    sim/camera_params_test.cpp
    sim/camera_renderer_test.cpp
    sim/frame_renderer_test.cpp
    sim/remote_camera_test.cpp
    sim/remote_hal_test.cpp
    sim/sim_link_test.cpp
  LIBS aerie_hal_sim aerie_hal_sim_camera aerie_sim)
find_package(OpenCV REQUIRED calib3d imgcodecs)
target_link_libraries(hal_sim_test PRIVATE opencv_calib3d opencv_imgcodecs)  # camera_renderer_test

# Cameras without GL: the simulated ceiling camera (CPU-filled canvases, AprilTag codes, lens,
# noise) and its rig, the thread that draws its frames for robot-sim, MJPEG over HTTP (server
# and client), a device read on its own thread, video files and devices through OpenCV. A build
# without the GL renderer still runs the camera in the loop (tests/camera links nothing else).
pushbench_module(camera FOLDER camera
  SOURCES sim_camera.cpp camera_thread.cpp mjpeg_wire.cpp mjpeg_server.cpp mjpeg_source.cpp
    live_source.cpp video_source.cpp
  USES control draw media
  EXTERNAL Threads::Threads
  PRIVATE_EXTERNAL pushbench_opencv)

# Images and video as files and bytes: PNG and JPEG encoding and decoding, image comparison,
# PNG-frame and video sinks. OpenCV's codecs stay in these .cpp files.
pushbench_module(media FOLDER media SOURCES image_io.cpp sink.cpp
  USES draw tracking
  PRIVATE_EXTERNAL pushbench_opencv)

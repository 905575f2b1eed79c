viewseq_add_engine_module(NAME world DEPS core geometry io
  LIBS nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)

viewseq_add_engine_module(NAME io DEPS core geometry LIBS nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio TIFF::TIFF)

viewseq_add_engine_module(NAME synthesis DEPS core geometry io mapping route
  LIBS opencv_core opencv_imgproc opencv_imgcodecs)

viewseq_add_engine_module(NAME mapping DEPS core geometry io
  LIBS opengv opencv_video opencv_features2d opencv_flann opencv_calib3d opencv_imgcodecs)

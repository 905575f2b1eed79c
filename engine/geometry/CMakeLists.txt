viewseq_add_engine_module(NAME geometry DEPS core LIBS Eigen3::Eigen opencv_core opencv_imgproc)

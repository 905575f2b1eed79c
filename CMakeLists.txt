cmake_minimum_required(VERSION 3.25)
# VTK's MPI target needs MPI_C, so C is enabled beside C++.
project(viewseq VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIEWSEQ_BUILD_TESTS "Build the test suite" ON)
option(VIEWSEQ_BUILD_GUI "Build the Qt/VTK studio and widgets" ON)
option(VIEWSEQ_BUILD_BENCHMARKS "Build Google Benchmark programs in tests/bench" ON)
option(VIEWSEQ_GL_TESTS "Register tests that need an X display with OpenGL (run under xvfb-run)" ON)
option(VIEWSEQ_WERROR "Treat warnings as errors" OFF)
option(VIEWSEQ_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ViewseqHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc video features2d calib3d imgcodecs videoio)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(opengv REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(TIFF REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h REQUIRED)
add_library(viewseq_libsvm INTERFACE)
target_link_libraries(viewseq_libsvm INTERFACE ${LIBSVM_LIBRARY})
target_include_directories(viewseq_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})

if(VIEWSEQ_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent Svg
                                             LinguistTools Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonColor
               RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
               RenderingContext2D RenderingContextOpenGL2 ChartsCore ViewsContext2D
               InteractionStyle InteractionWidgets FiltersSources FiltersCore FiltersGeneral
               IOImage)
endif()

if(VIEWSEQ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(engine)
if(VIEWSEQ_BUILD_GUI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/widgets/CMakeLists.txt")
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(VIEWSEQ_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VIEWSEQ_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

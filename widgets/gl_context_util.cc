// Helpers that need QOpenGLContext, kept out of files that include VTK's GLEW header (Qt's
// context header warns when it follows GLEW).
#include <QOpenGLContext>
#include <QOpenGLWidget>

namespace viewseq::widgets {

bool IsWidgetContextCurrent(const QOpenGLWidget* widget) {
  return QOpenGLContext::currentContext() != nullptr &&
         QOpenGLContext::currentContext() == widget->context();
}

}  // namespace viewseq::widgets

// VTK's GL loader must come before any Qt GL header.
#include <vtk_glew.h>
// clang-format off
#include "app/studio/studio_app.h"
// clang-format on

#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QLibraryInfo>
#include <QLocale>
#include <QPainter>
#include <QSurfaceFormat>
#include <QTimer>
#include <QTranslator>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "widgets/map_view.h"

namespace viewseq::studio {
namespace {

// Qt's lupdate does not understand nested namespace definitions (`namespace a::b {`), so the
// .ts contexts are bare class names while tr() at run time asks with the qualified class name
// ("viewseq::widgets::MainWindow"). This translator tries the qualified context first, then
// the bare class name.
class ClassNameTranslator : public QTranslator {
 public:
  using QTranslator::QTranslator;
  QString translate(const char* context, const char* source, const char* disambiguation,
                    int n) const override {
    QString text = QTranslator::translate(context, source, disambiguation, n);
    if (!text.isNull() || context == nullptr) return text;
    const char* bare = std::strrchr(context, ':');
    if (bare == nullptr) return text;
    return QTranslator::translate(bare + 1, source, disambiguation, n);
  }
};

}  // namespace

QString StudioUsage() {
  return QStringLiteral(
      "Usage: viewseq-studio [PATH] [options]\n"
      "  PATH                 a project (.vsproj), a dataset folder or a Strecha scene;\n"
      "                       without it the built-in campus demo opens\n"
      "  --screenshot FILE    render the window after loading (and its jobs), write FILE, exit\n"
      "  --size WxH           window size (default 1280x800)\n"
      "  --lang ja|en         user interface language (default: the system locale)\n"
      "  --no-build           campus demo: do not simulate or map what is missing\n"
      "  --campus-frames N    campus demo: frames to simulate (0 = the whole route)\n"
      "  --campus-width W     campus demo: equirectangular image width (default 512)\n"
      "  --no-restore         ignore saved window state and recovery files\n"
      "  --coverage           show the predicted coverage (View > Coverage) from the start\n"
      "  --help, --version\n");
}

StudioArgs ParseStudioArgs(const QStringList& args) {
  StudioArgs out;
  for (int i = 0; i < args.size(); ++i) {
    const QString& a = args[i];
    auto value = [&]() -> QString {
      if (i + 1 >= args.size()) throw std::invalid_argument(a.toStdString() + " needs a value");
      return args[++i];
    };
    auto integer = [&](int min) {
      bool ok = false;
      const QString v = value();
      const int n = v.toInt(&ok);
      if (!ok || n < min) {
        throw std::invalid_argument(a.toStdString() + ": '" + v.toStdString() +
                                    "' is not an integer >= " + std::to_string(min));
      }
      return n;
    };
    if (a == "--help" || a == "-h") {
      out.help = true;
    } else if (a == "--version") {
      out.version = true;
    } else if (a == "--screenshot") {
      out.screenshot = value();
      out.window.restore_state = false;
    } else if (a == "--lang") {
      out.lang = value();
      if (out.lang != "ja" && out.lang != "en") {
        throw std::invalid_argument("--lang must be ja or en, not '" + out.lang.toStdString() +
                                    "'");
      }
    } else if (a == "--size") {
      const QStringList wh = value().split('x');
      bool ok_w = false, ok_h = false;
      if (wh.size() == 2) {
        out.width = wh[0].toInt(&ok_w);
        out.height = wh[1].toInt(&ok_h);
      }
      if (!ok_w || !ok_h || out.width < 320 || out.height < 240) {
        throw std::invalid_argument("--size must be WxH with W >= 320 and H >= 240");
      }
    } else if (a == "--no-build") {
      out.window.build_campus = false;
    } else if (a == "--campus-frames") {
      out.window.campus_frames = integer(0);
    } else if (a == "--campus-width") {
      out.window.campus_width = integer(64);
    } else if (a == "--no-restore") {
      out.window.restore_state = false;
    } else if (a == "--coverage") {
      out.window.show_coverage = true;
    } else if (a.startsWith("--")) {
      throw std::invalid_argument("unknown option " + a.toStdString());
    } else if (out.window.open_path.isEmpty()) {
      out.window.open_path = a;
    } else {
      throw std::invalid_argument("more than one PATH given");
    }
  }
  return out;
}

void SetDefaultSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setAlphaBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

QString InstallTranslations(const QString& lang) {
  const QLocale locale = lang.isEmpty() ? QLocale::system() : QLocale(lang);
  const QString language = locale.name().section('_', 0, 0);
  QLocale::setDefault(locale);
  if (language != "ja") return QStringLiteral("en");
  auto* qt = new QTranslator(qApp);
  if (qt->load(locale, "qtbase", "_", QLibraryInfo::path(QLibraryInfo::TranslationsPath))) {
    QCoreApplication::installTranslator(qt);
  }
  auto* studio = new ClassNameTranslator(qApp);
  if (studio->load(QStringLiteral(":/viewseq/i18n/viewseq_ja.qm"))) {
    QCoreApplication::installTranslator(studio);
  }
  return language;
}

int RunStudio(const StudioArgs& args) {
  widgets::MainWindow window(args.window);
  if (!args.window.restore_state) window.resize(args.width, args.height);
  window.show();
  if (args.screenshot.isEmpty()) return QApplication::exec();

  // Screenshot: wait for the window to be exposed and for the jobs it needs, then grab it.
  window.WaitForJobs();
  if (!window.last_error().isEmpty()) throw std::runtime_error(window.last_error().toStdString());
  for (int i = 0; i < 10; ++i) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  window.map_view()->update();
  // The GL view is composed from its own framebuffer: QWidget::grab does not always include
  // a QOpenGLWidget's content.
  QImage image = window.grab().toImage();
  {
    widgets::MapView* view = window.map_view();
    const QImage map = view->Snapshot();
    QPainter painter(&image);
    painter.drawImage(QRect(view->mapTo(&window, QPoint(0, 0)), view->size()), map);
  }
  const std::filesystem::path path = QFileInfo(args.screenshot).absoluteFilePath().toStdString();
  WriteAtomicallyWith(path, [&](const std::filesystem::path& temporary) {
    if (image.isNull() || !image.save(QString::fromStdString(temporary.string()), "PNG")) {
      throw IoError("cannot write screenshot " + args.screenshot.toStdString());
    }
  });
  return 0;
}

}  // namespace viewseq::studio

// Project files round-trip exactly; routes import/export as JSON and CSV; malformed files are
// refused with the file and field named.
#include "widgets/studio_project.h"

#include <QTemporaryDir>
#include <QtTest>
#include <fstream>

#include "engine/core/error.h"
#include "tests/widgets/widget_test_support.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

namespace {

StudioProject SampleProject(const fs::path& dir) {
  StudioProject p;
  p.io.name = "sample";
  p.io.dataset_dir = dir / "data" / "dataset";
  p.io.map_dir = dir / "data" / "map";
  p.io.views_dirs["test"] = dir / "views" / "test";
  p.io.world = "campus";
  StudioRoute a;
  a.id = 3;
  a.name = "test route";
  a.vertices = {{0.5, -1.25}, {30.125, 0}, {30.125, 20.0625}};
  a.spacing_m = 7.5;
  StudioRoute b;
  b.id = 7;
  b.name = "acquisition";
  b.vertices = {{-40, -40}, {40, -40}};
  b.visible = false;
  b.editable = false;
  p.routes = {a, b};
  p.io.settings = {{"grid_spacing_m", 2.5}, {"snap_to_grid", true}};
  return p;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

template <typename F>
QString InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return QString::fromStdString(e.what());
  } catch (const std::exception& e) {
    return QStringLiteral("other error: ") + e.what();
  }
  return {};
}

}  // namespace

class StudioProjectTest : public QObject {
  Q_OBJECT

 private slots:
  void RoundTripIsIdentical() {
    QTemporaryDir tmp;
    const fs::path dir = tmp.path().toStdString();
    const StudioProject p = SampleProject(dir);
    const fs::path file = dir / "sample.vsproj";
    WriteStudioProject(p, file);
    const StudioProject back = ReadStudioProject(file);
    QVERIFY(back == p);
    QCOMPARE(back.io.file, fs::absolute(file));
    // The routes are the studio's, parsed; engine/io's route objects are not kept beside them.
    QVERIFY(back.io.routes.empty());
    QCOMPARE(static_cast<int>(back.routes.size()), 2);
    // Paths are stored relative to the project, so the folder can move.
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    QVERIFY(text.find(dir.string()) == std::string::npos);
    const fs::path moved = dir / "moved";
    fs::create_directories(moved);
    fs::copy_file(file, moved / "sample.vsproj");
    const StudioProject relocated = ReadStudioProject(moved / "sample.vsproj");
    QCOMPARE(relocated.io.dataset_dir, moved / "data" / "dataset");
    // Writing what was read gives the same bytes.
    WriteStudioProject(back, dir / "again.vsproj");
    std::ifstream again(dir / "again.vsproj");
    const std::string text2((std::istreambuf_iterator<char>(again)), {});
    QCOMPARE(text2, text);
  }

  void SaveIsAtomic() {
    QTemporaryDir tmp;
    const fs::path dir = tmp.path().toStdString();
    const fs::path file = dir / "p.vsproj";
    WriteStudioProject(SampleProject(dir), file);
    // Saving into a folder that does not exist fails and leaves no partial file behind.
    QVERIFY_THROWS_EXCEPTION(viewseq::Error,
                             WriteStudioProject(SampleProject(dir), "/proc/no/such/p.vsproj"));
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    QCOMPARE(entries, 1);
  }

  void RefusesMalformedProjects() {
    QTemporaryDir tmp;
    const fs::path dir = tmp.path().toStdString();
    const fs::path file = dir / "bad.vsproj";
    WriteText(file, "{\"format\": \"viewseq-project\", \"version\": 99}");
    QString msg = InputErrorOf([&] { ReadStudioProject(file); });
    QVERIFY2(msg.contains("bad.vsproj") && msg.contains("version"), qPrintable(msg));
    WriteText(file, "{\"format\": \"something-else\", \"version\": 1}");
    msg = InputErrorOf([&] { ReadStudioProject(file); });
    QVERIFY2(msg.contains("format"), qPrintable(msg));
    WriteText(file,
              "{\"format\": \"viewseq-project\", \"version\": 1, \"routes\": [{\"name\": \"r\", "
              "\"vertices\": [[0, 0], [1, \"x\"]]}]}");
    msg = InputErrorOf([&] { ReadStudioProject(file); });
    QVERIFY2(msg.contains("routes[0]") && msg.contains("vertices[1]"), qPrintable(msg));
    WriteText(file,
              "{\"format\": \"viewseq-project\", \"version\": 1, \"routes\": [{\"name\": \"r\", "
              "\"spacing_m\": -1, \"vertices\": [[0, 0], [1, 1]]}]}");
    msg = InputErrorOf([&] { ReadStudioProject(file); });
    QVERIFY2(msg.contains("spacing_m"), qPrintable(msg));
    WriteText(file, "{ not json");
    msg = InputErrorOf([&] { ReadStudioProject(file); });
    QVERIFY2(msg.contains("bad.vsproj"), qPrintable(msg));
  }

  void RoutesJsonAndCsvRoundTrip() {
    QTemporaryDir tmp;
    const fs::path dir = tmp.path().toStdString();
    const std::vector<StudioRoute> routes = SampleProject(dir).routes;
    WriteRoutesJson((dir / "r.json").string(), routes);
    QVERIFY(ReadRoutesJson((dir / "r.json").string()) == routes);
    WriteRoutesCsv((dir / "r.csv").string(), routes);
    const auto csv = ReadRoutesCsv((dir / "r.csv").string());
    QCOMPARE(static_cast<int>(csv.size()), 2);
    QCOMPARE(csv[0].name, routes[0].name);
    QCOMPARE(csv[0].vertices, routes[0].vertices);
    QCOMPARE(csv[1].vertices, routes[1].vertices);
    // A single route in the engine's route format imports too.
    WriteText(dir / "one.json",
              "{\"name\": \"solo\", \"vertices\": [[1, 2], {\"x\": 3, \"y\": 4}]}");
    const auto one = ReadRoutesJson((dir / "one.json").string());
    QCOMPARE(static_cast<int>(one.size()), 1);
    QCOMPARE(one[0].name, QString("solo"));
    QCOMPARE(one[0].vertices[1], Eigen::Vector2d(3, 4));
  }

  void RefusesMalformedCsv() {
    QTemporaryDir tmp;
    const fs::path dir = tmp.path().toStdString();
    WriteText(dir / "bad.csv", "route,x,y\na,1,2\na,1\n");
    QString msg = InputErrorOf([&] { ReadRoutesCsv((dir / "bad.csv").string()); });
    QVERIFY2(msg.contains("bad.csv") && msg.contains("3"), qPrintable(msg));
    WriteText(dir / "bad.csv", "route,x,y\na,1,abc\n");
    msg = InputErrorOf([&] { ReadRoutesCsv((dir / "bad.csv").string()); });
    QVERIFY2(msg.contains("y") && msg.contains("abc"), qPrintable(msg));
    WriteText(dir / "bad.csv", "route,x,y\n");
    msg = InputErrorOf([&] { ReadRoutesCsv((dir / "bad.csv").string()); });
    QVERIFY2(!msg.isEmpty(), "an empty CSV must be refused");
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::StudioProjectTest)

#include "studio_project_test.moc"

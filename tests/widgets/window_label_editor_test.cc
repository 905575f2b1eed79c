// Tests of the window-labelling tool: clicking and painting with the palette, undo, the saved
// window-label file (read back through engine/recognition) and the training job run from the
// editor.
#include "widgets/window_label_editor.h"

#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/recognition/training_set.h"
#include "tests/labelled_photographs.h"
#include "tests/widgets/inspection_test_util.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace {

using testing::TestImage;

std::filesystem::path TempFolder(const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("viewseq_label_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

void MoveWithButton(QWidget* widget, const QPoint& pos) {
  QMouseEvent move(QEvent::MouseMove, QPointF(pos), widget->mapToGlobal(QPointF(pos)), Qt::NoButton,
                   Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(widget, &move);
}

}  // namespace

class WindowLabelEditorTest : public QObject {
  Q_OBJECT

 private slots:
  void ClickingAWindowAndSavingWritesTheExpectedFile() {
    const auto folder = TempFolder("save");
    QVERIFY(cv::imwrite((folder / "photo.png").string(), TestImage(100, 60, 0)));
    WindowLabelEditor editor;
    editor.SetDefaultWindowPx(20);
    editor.OpenImage(folder / "photo.png");
    QVERIFY(editor.grid() == WindowGrid(100, 60, 20));
    QCOMPARE(static_cast<int>(editor.labels().size()), 15);
    editor.resize(600, 420);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));

    editor.SetPaletteClass(ObjectClass::kTree);
    ViewCanvas* canvas = editor.canvas();
    QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->WindowCentreInWidget(7));
    editor.SetPaletteClass(ObjectClass::kBuilding);
    QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->WindowCentreInWidget(0));
    QVERIFY(editor.labels()[7] == ObjectClass::kTree);
    QVERIFY(editor.labels()[0] == ObjectClass::kBuilding);
    QCOMPARE(editor.LabelledCount(), 2);

    const auto label_file = folder / "window_labels.json";
    editor.Save(label_file);
    const WindowLabelFile file = WindowLabelFile::Read(label_file);
    QVERIFY(file.grid == WindowGrid(100, 60, 20));
    QCOMPARE(static_cast<int>(file.images.size()), 1);
    QVERIFY(file.images.count("photo.png") == 1);
    std::vector<ObjectClass> expected(15, ObjectClass::kVoid);
    expected[7] = ObjectClass::kTree;
    expected[0] = ObjectClass::kBuilding;
    QVERIFY(file.images.at("photo.png") == expected);
    std::filesystem::remove_all(folder);
  }

  void PaintingIsOneUndoStepAndUndoRestores() {
    WindowLabelEditor editor;
    editor.SetImage(TestImage(100, 60, 1), WindowGrid(100, 60, 20), "/tmp/none.png");
    editor.resize(600, 420);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    editor.SetPaletteClass(ObjectClass::kUniform);
    ViewCanvas* canvas = editor.canvas();
    // Drag along the bottom row: windows 10..14.
    QTest::mousePress(canvas, Qt::LeftButton, {}, canvas->WindowCentreInWidget(10));
    for (int w = 11; w <= 14; ++w) MoveWithButton(canvas, canvas->WindowCentreInWidget(w));
    QTest::mouseRelease(canvas, Qt::LeftButton, {}, canvas->WindowCentreInWidget(14));
    for (int w = 10; w <= 14; ++w) QVERIFY(editor.labels()[w] == ObjectClass::kUniform);
    QCOMPARE(editor.LabelledCount(), 5);
    QCOMPARE(editor.undoStack()->count(), 1);
    editor.AssignWindow(0, ObjectClass::kSky);
    QCOMPARE(editor.undoStack()->count(), 2);
    editor.undoStack()->undo();
    QVERIFY(editor.labels()[0] == ObjectClass::kVoid);
    editor.undoStack()->undo();
    QCOMPARE(editor.LabelledCount(), 0);
    editor.undoStack()->redo();
    QCOMPARE(editor.LabelledCount(), 5);
  }

  void SaveKeepsOtherImagesAndRefusesAnotherGrid() {
    const auto folder = TempFolder("merge");
    QVERIFY(cv::imwrite((folder / "a.png").string(), TestImage(100, 60, 0)));
    QVERIFY(cv::imwrite((folder / "b.png").string(), TestImage(100, 60, 1)));
    const auto label_file = folder / "labels.json";
    WindowLabelEditor editor;
    editor.SetDefaultWindowPx(20);
    editor.OpenImage(folder / "a.png");
    editor.AssignWindow(3, ObjectClass::kSky);
    editor.Save(label_file);
    editor.OpenImage(folder / "b.png");
    editor.AssignWindow(4, ObjectClass::kOther);
    editor.Save(label_file);
    const WindowLabelFile file = WindowLabelFile::Read(label_file);
    QCOMPARE(static_cast<int>(file.images.size()), 2);
    QVERIFY(file.images.at("a.png")[3] == ObjectClass::kSky);
    QVERIFY(file.images.at("b.png")[4] == ObjectClass::kOther);
    // Loading a's labels back shows them.
    editor.OpenImage(folder / "a.png");
    editor.Load(label_file);
    QVERIFY(editor.labels()[3] == ObjectClass::kSky);
    QCOMPARE(editor.LabelledCount(), 1);
    // Another grid is refused and the file is left as it was.
    editor.SetDefaultWindowPx(10);
    editor.OpenImage(folder / "a.png");
    editor.AssignWindow(0, ObjectClass::kTree);
    QVERIFY_THROWS_EXCEPTION(InputError, editor.Save(label_file));
    QVERIFY(WindowLabelFile::Read(label_file).images.at("a.png") == file.images.at("a.png"));
    std::filesystem::remove_all(folder);
  }

  void TrainingRunsAsAJobAndReports() {
    const auto folder = TempFolder("train");
    const auto label_file = test::WriteLabelledPhotographs(folder);
    // The editor runs the engine's training job (engine/pipeline/train_recogniser.h, tested
    // there) through its JobRunner: the report arrives on the GUI thread, the model is saved.
    WindowLabelEditor editor;
    RecogniserTrainingOptions options;
    options.recognizer.svm.cross_validate = false;
    editor.SetTrainingOptions(options);
    QSignalSpy finished(&editor, &WindowLabelEditor::TrainingFinished);
    const QString model = QString::fromStdString((folder / "object_model.svm").string());
    editor.StartTraining({QString::fromStdString(label_file.string())}, model);
    QVERIFY(finished.wait(20000));
    QVERIFY(finished.at(0).at(0).toBool());
    const QString report = finished.at(0).at(1).toString();
    QVERIFY2(report.contains("overall accuracy on held-out windows: 100.0 %"), qPrintable(report));
    QVERIFY2(report.contains("tree: 6, 6, 100.0 %"), qPrintable(report));
    QVERIFY(std::filesystem::exists(folder / "object_model.svm"));
    // A file of one class only fails with the engine's message; nothing is written.
    WindowLabelFile one = WindowLabelFile::Read(label_file);
    for (auto& [name, labels] : one.images) labels.assign(labels.size(), ObjectClass::kTree);
    one.Write(folder / "one.json");
    editor.StartTraining({QString::fromStdString((folder / "one.json").string())},
                         QString::fromStdString((folder / "one.svm").string()));
    QVERIFY(finished.wait(20000));
    QVERIFY(!finished.at(1).at(0).toBool());
    QVERIFY2(finished.at(1).at(1).toString().startsWith("training failed: "),
             qPrintable(finished.at(1).at(1).toString()));
    QVERIFY(!std::filesystem::exists(folder / "one.svm"));
    std::filesystem::remove_all(folder);
  }
};

}  // namespace viewseq::widgets

QTEST_MAIN(viewseq::widgets::WindowLabelEditorTest)
#include "window_label_editor_test.moc"

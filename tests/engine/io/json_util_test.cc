#include "engine/io/json_util.h"

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

TEST(JsonUtil, SyntaxErrorNamesFileAndLine) {
  TestFolder folder;
  const auto file = folder / "bad.json";
  WriteFileAtomically(file, std::string("{\n  \"a\": 1,\n  \"b\": ,\n}\n"));
  const InputError error = CatchInputError([&] { ReadJsonFile(file); });
  EXPECT_EQ(error.file(), file.string());
  EXPECT_EQ(error.line(), 3);
  EXPECT_NE(std::string(error.what()).find("not valid JSON"), std::string::npos);
}

TEST(JsonUtil, ANumberTooLargeNamesFileAndLine) {
  // Issue 18, defect 4: a route vertex of 1e400 ended in nlohmann's raw
  // "json.exception.out_of_range.406" without the file.
  TestFolder folder;
  const auto file = folder / "route.json";
  WriteFileAtomically(
      file, std::string("{\n  \"name\": \"r\",\n  \"vertices\": [[0, 0], [1e400, 0]]\n}\n"));
  const InputError error = CatchInputError([&] { ReadJsonFile(file); });
  EXPECT_EQ(error.file(), file.string());
  EXPECT_EQ(error.line(), 3);
  EXPECT_NE(std::string(error.what()).find("number overflow parsing '1e400'"), std::string::npos)
      << error.what();
  EXPECT_EQ(std::string(error.what()).find("json.exception"), std::string::npos) << error.what();
}

TEST(JsonUtil, WriteReadRoundTrip) {
  TestFolder folder;
  const nlohmann::json value = {{"name", "x"}, {"list", {1, 2, 3}}, {"pi", 3.25}};
  WriteJsonFileAtomically(folder / "v.json", value);
  EXPECT_EQ(ReadJsonFile(folder / "v.json"), value);
}

TEST(JsonUtil, GettersNameFileAndField) {
  const nlohmann::json root = nlohmann::json::parse(
      R"({"name":"n","count":3,"ratio":0.5,"flag":true,"nested":{"list":[1,"two",2.5]},
          "fraction":2.5})");
  const JsonView view(root, "f.json");
  EXPECT_EQ(view.String("name"), "n");
  EXPECT_EQ(view.Int("count"), 3);
  EXPECT_DOUBLE_EQ(view.Double("count"), 3.0);
  EXPECT_TRUE(view.Bool("flag"));
  EXPECT_EQ(view.IntOr("absent", 7), 7);
  EXPECT_EQ(view.Object("nested").Array("list").IntAt(0), 1);

  auto expect_field = [](auto body, const std::string& field, const std::string& words) {
    const InputError error = CatchInputError(body);
    EXPECT_EQ(error.file(), "f.json");
    EXPECT_EQ(error.field(), field);
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  };
  expect_field([&] { view.String("missing"); }, "missing", "is missing");
  expect_field([&] { view.Int("name"); }, "name", "must be an integer");
  expect_field([&] { view.Int("fraction"); }, "fraction", "must be an integer");
  expect_field([&] { view.String("count"); }, "count", "must be a string");
  expect_field([&] { view.Object("nested").Array("list").IntAt(1); }, "nested.list[1]",
               "must be an integer");
  expect_field([&] { view.Object("nested").Array("list").At(5); }, "nested.list",
               "has no element 5");
  expect_field([&] { view.BoolOr("ratio", false); }, "ratio", "true or false");
}

}  // namespace
}  // namespace viewseq

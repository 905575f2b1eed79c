#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace viewseq {

// Parses a JSON file. Throws IoError when it cannot be read and InputError naming the file
// and the line of the syntax error when it is not valid JSON.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

// Writes `value` as indented JSON (trailing newline) atomically. Throws IoError.
void WriteJsonFileAtomically(const std::filesystem::path& path, const nlohmann::json& value,
                             int indent = 2);

// A read-only view of a JSON value inside a file that knows where it is, so that every getter
// can throw an InputError naming the file and the full field path (`routes[2].spacing_m`).
// The viewed value must outlive the view.
//
//   const nlohmann::json root = ReadJsonFile(path);
//   JsonView view(root, path.string());
//   const int version = view.Int("version");
//   for (std::size_t i = 0; i < view.Array("frames").size(); ++i) ...
class JsonView {
 public:
  JsonView(const nlohmann::json& value, std::string file, std::string field_path = "");

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return file_; }
  // The path of this value in the file ("" for the root).
  const std::string& field_path() const { return field_path_; }
  // The path of a member of this object / an element of this array.
  std::string FieldName(const std::string& key) const;
  std::string FieldName(std::size_t index) const;

  bool IsObject() const { return value_->is_object(); }
  bool IsArray() const { return value_->is_array(); }
  // True when this is an object with member `key` that is not null.
  bool Has(const std::string& key) const;
  // Number of elements of an array (throws InputError when this is not an array).
  std::size_t size() const;

  // Members; each throws InputError naming file and field when the member is missing or has
  // the wrong type. Numbers must be finite; Int accepts only integral values.
  JsonView Member(const std::string& key) const;
  JsonView Object(const std::string& key) const;
  JsonView Array(const std::string& key) const;
  std::string String(const std::string& key) const;
  double Double(const std::string& key) const;
  int Int(const std::string& key) const;
  bool Bool(const std::string& key) const;
  // The same with a fallback used when the member is absent or null (a present member of the
  // wrong type still throws).
  std::string StringOr(const std::string& key, const std::string& fallback) const;
  double DoubleOr(const std::string& key, double fallback) const;
  int IntOr(const std::string& key, int fallback) const;
  bool BoolOr(const std::string& key, bool fallback) const;

  // Elements of an array.
  JsonView At(std::size_t index) const;
  std::string StringAt(std::size_t index) const;
  double DoubleAt(std::size_t index) const;
  int IntAt(std::size_t index) const;

  // Conversions of this value itself.
  std::string AsString() const;
  double AsDouble() const;
  int AsInt() const;
  bool AsBool() const;

  // Throws InputError naming the file and this value's field (or `key` below it).
  [[noreturn]] void Fail(const std::string& problem) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

 private:
  const nlohmann::json* value_;
  std::string file_;
  std::string field_path_;
};

}  // namespace viewseq

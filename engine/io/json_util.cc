#include "engine/io/json_util.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  try {
    return NameInputOnBadAlloc(path.string(), [&] { return nlohmann::json::parse(text); });
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t end = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
    std::string problem = e.what();
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at ...".
    if (auto pos = problem.find("] "); pos != std::string::npos) problem = problem.substr(pos + 2);
    throw InputError(path.string(), line, "", "not valid JSON: " + problem);
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double (1e400): out_of_range.406 "number overflow parsing
    // '1e400'", without a position; the line is the first one with the number.
    std::string problem = e.what();
    if (auto pos = problem.find("] "); pos != std::string::npos) problem = problem.substr(pos + 2);
    int line = 0;
    const auto open = problem.find('\''), close = problem.rfind('\'');
    if (open != std::string::npos && close > open) {
      const auto at = text.find(problem.substr(open + 1, close - open - 1));
      if (at != std::string::npos) {
        line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
      }
    }
    throw InputError(path.string(), line, "", "not valid JSON: " + problem);
  }
}

void WriteJsonFileAtomically(const std::filesystem::path& path, const nlohmann::json& value,
                             int indent) {
  WriteFileAtomically(path, value.dump(indent) + "\n");
}

JsonView::JsonView(const nlohmann::json& value, std::string file, std::string field_path)
    : value_(&value), file_(std::move(file)), field_path_(std::move(field_path)) {}

std::string JsonView::FieldName(const std::string& key) const {
  return field_path_.empty() ? key : field_path_ + "." + key;
}

std::string JsonView::FieldName(std::size_t index) const {
  return field_path_ + "[" + std::to_string(index) + "]";
}

void JsonView::Fail(const std::string& problem) const {
  throw InputError(file_, 0, field_path_.empty() ? "(root)" : field_path_, problem);
}

void JsonView::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_, 0, FieldName(key), problem);
}

bool JsonView::Has(const std::string& key) const {
  if (!value_->is_object()) return false;
  auto it = value_->find(key);
  return it != value_->end() && !it->is_null();
}

std::size_t JsonView::size() const {
  if (!value_->is_array()) Fail("must be an array");
  return value_->size();
}

JsonView JsonView::Member(const std::string& key) const {
  if (!value_->is_object()) Fail("must be an object");
  auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) Fail(key, "is missing");
  return JsonView(*it, file_, FieldName(key));
}

JsonView JsonView::Object(const std::string& key) const {
  JsonView member = Member(key);
  if (!member.IsObject()) member.Fail("must be an object");
  return member;
}

JsonView JsonView::Array(const std::string& key) const {
  JsonView member = Member(key);
  if (!member.IsArray()) member.Fail("must be an array");
  return member;
}

std::string JsonView::AsString() const {
  if (!value_->is_string()) Fail("must be a string");
  return value_->get<std::string>();
}

double JsonView::AsDouble() const {
  if (!value_->is_number()) Fail("must be a number");
  const double number = value_->get<double>();
  if (!std::isfinite(number)) Fail("must be a finite number");
  return number;
}

int JsonView::AsInt() const {
  if (value_->is_number_integer()) {
    const auto number = value_->get<long long>();
    if (number < -2147483647LL || number > 2147483647LL) Fail("is out of range");
    return static_cast<int>(number);
  }
  if (value_->is_number_float()) {
    const double number = value_->get<double>();
    if (std::isfinite(number) && number == std::floor(number) && std::abs(number) < 2147483647.0) {
      return static_cast<int>(number);
    }
  }
  Fail("must be an integer");
}

bool JsonView::AsBool() const {
  if (!value_->is_boolean()) Fail("must be true or false");
  return value_->get<bool>();
}

std::string JsonView::String(const std::string& key) const { return Member(key).AsString(); }
double JsonView::Double(const std::string& key) const { return Member(key).AsDouble(); }
int JsonView::Int(const std::string& key) const { return Member(key).AsInt(); }
bool JsonView::Bool(const std::string& key) const { return Member(key).AsBool(); }

std::string JsonView::StringOr(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}
double JsonView::DoubleOr(const std::string& key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}
int JsonView::IntOr(const std::string& key, int fallback) const {
  return Has(key) ? Int(key) : fallback;
}
bool JsonView::BoolOr(const std::string& key, bool fallback) const {
  return Has(key) ? Bool(key) : fallback;
}

JsonView JsonView::At(std::size_t index) const {
  if (index >= size()) Fail("has no element " + std::to_string(index));
  return JsonView((*value_)[index], file_, FieldName(index));
}
std::string JsonView::StringAt(std::size_t index) const { return At(index).AsString(); }
double JsonView::DoubleAt(std::size_t index) const { return At(index).AsDouble(); }
int JsonView::IntAt(std::size_t index) const { return At(index).AsInt(); }

}  // namespace viewseq

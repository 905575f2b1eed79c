#include "engine/core/error.h"

namespace viewseq {
namespace {

std::string FormatInputError(const std::string& file, int line, const std::string& field,
                             const std::string& problem) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  if (!field.empty())
    message += (message.empty() ? "" : ": ") + std::string("field '") + field + "'";
  if (!message.empty()) message += ": ";
  return message + problem;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& problem)
    : Error(FormatInputError(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

InputError::InputError(const std::string& problem) : Error(problem) {}

}  // namespace viewseq

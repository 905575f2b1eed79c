#include "engine/recognition/libsvm_model_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <sstream>

#include "engine/core/error.h"

namespace viewseq {
namespace {

// libsvm's reader takes the header with fscanf, a value at a time, and the support vectors
// with strtok on spaces and tabs, and believes every count it reads; what it cannot take it
// answers with a crash, a leak or an array read past its end. So the text is held here to the
// shape libsvm writes: printable ASCII, spaces and tabs, each header field once with exactly
// the values it needs, nr_class before the fields it counts, no blank line among the vectors.
const std::set<std::string> kSvmTypes = {"c_svc", "nu_svc", "one_class", "epsilon_svr", "nu_svr"};
const std::set<std::string> kKernelTypes = {"linear", "polynomial", "rbf", "sigmoid"};
const std::set<std::string> kHeaderFields = {"svm_type", "kernel_type", "nr_class", "total_sv",
                                             "label",    "degree",      "gamma",    "coef0",
                                             "rho",      "probA",       "probB",    "nr_sv"};
// The fields whose values libsvm counts by nr_class.
const std::set<std::string> kCountedFields = {"label", "rho", "probA", "probB", "nr_sv"};
constexpr int kMaxClasses = 46340;  // nr_class * (nr_class - 1) / 2 fits libsvm's int

bool ParseInt(const std::string& word, int* value) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, *value);
  return ec == std::errc() && ptr == end && !word.empty();
}

bool ParseFinite(const std::string& word, double* value) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, *value);
  return ec == std::errc() && ptr == end && !word.empty() && std::isfinite(*value);
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  std::string word;
  while (in >> word) words.push_back(word);
  return words;
}

// Reads a model's text line by line as libsvm would, refusing what libsvm would misread.
class ModelTextChecker {
 public:
  explicit ModelTextChecker(const std::string& source) : source_(source) {}

  LibsvmModelInfo Check(std::string_view text) {
    CheckBytes(text);
    std::istringstream in{std::string(text)};
    std::string line;
    line_number_ = 0;
    while (std::getline(in, line)) {
      ++line_number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::vector<std::string> words = Words(line);
      if (in_vectors_) {
        ReadSupportVector(words);
      } else if (!words.empty()) {
        ReadHeaderField(words);
      }
    }
    CheckComplete();
    return info_;
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw InputError(source_, line_number_, field, problem);
  }

  void CheckBytes(std::string_view text) {
    line_number_ = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      const bool line_end =
          c == '\n' || (c == '\r' && (i + 1 == text.size() || text[i + 1] == '\n'));
      if (c == '\n') ++line_number_;
      if (!line_end && c != '\t' && (c < 0x20 || c > 0x7e)) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", c);
        Fail("", std::string("byte ") + hex +
                     " is not libsvm model text (printable ASCII, spaces, tabs and line ends)");
      }
    }
  }

  // The values of a field that libsvm reads `count` of, each parsed by `parse`.
  template <typename Parse>
  void Values(const std::string& key, const std::vector<std::string>& words, std::int64_t count,
              const char* what, Parse parse) const {
    if (static_cast<std::int64_t>(words.size()) - 1 != count) {
      Fail(key, "must hold " + std::to_string(count) + " " + what + ", not " +
                    std::to_string(words.size() - 1) +
                    (key == "gamma" || key == "coef0"
                         ? std::string()
                         : " (nr_class is " + std::to_string(info_.nr_class) + ")"));
    }
    for (std::size_t w = 1; w < words.size(); ++w) {
      if (!parse(words[w])) Fail(key, "'" + words[w] + "' is not " + what);
    }
  }

  void FiniteNumbers(const std::string& key, const std::vector<std::string>& words,
                     std::int64_t count) const {
    Values(key, words, count, count == 1 ? "a finite number" : "finite numbers",
           [](const std::string& w) {
             double value = 0;
             return ParseFinite(w, &value);
           });
  }

  void ReadHeaderField(const std::vector<std::string>& words) {
    const std::string& key = words[0];
    if (key == "SV") {
      in_vectors_ = true;
      return;
    }
    if (!kHeaderFields.count(key)) Fail(key, "unknown libsvm model header field");
    if (!seen_.insert(key).second) Fail(key, "appears twice in the header");
    if (kCountedFields.count(key) && info_.nr_class == 0) {
      Fail(key, "comes before nr_class, which counts it");
    }
    if (key == "svm_type" || key == "kernel_type") {
      if (words.size() != 2) Fail(key, "must hold one name");
      const auto& names = key == "svm_type" ? kSvmTypes : kKernelTypes;
      if (!names.count(words[1])) Fail(key, "'" + words[1] + "' is not supported");
      (key == "svm_type" ? info_.svm_type : info_.kernel_type) = words[1];
    } else if (key == "nr_class") {
      if (words.size() != 2 || !ParseInt(words[1], &info_.nr_class) || info_.nr_class < 1 ||
          info_.nr_class > kMaxClasses) {
        Fail(key, "must be a count from 1 to " + std::to_string(kMaxClasses));
      }
    } else if (key == "total_sv") {
      if (words.size() != 2 || !ParseInt(words[1], &info_.total_sv) || info_.total_sv < 0) {
        Fail(key, "must be a count");
      }
    } else if (key == "degree") {
      int value = 0;
      if (words.size() != 2 || !ParseInt(words[1], &value)) Fail(key, "must be an integer");
    } else if (key == "gamma" || key == "coef0") {
      FiniteNumbers(key, words, 1);
    } else if (key == "rho" || key == "probA" || key == "probB") {
      const std::int64_t pairs =
          static_cast<std::int64_t>(info_.nr_class) * (info_.nr_class - 1) / 2;
      FiniteNumbers(key, words, pairs);
    } else {  // label, nr_sv
      Values(key, words, info_.nr_class, "integers", [&](const std::string& w) {
        int value = 0;
        if (!ParseInt(w, &value)) return false;
        (key == "label" ? info_.labels : nr_sv_).push_back(value);
        return key == "label" || value >= 0;
      });
    }
  }

  void ReadSupportVector(const std::vector<std::string>& words) {
    if (words.empty()) {
      blank_seen_ = true;
      return;
    }
    ++vectors_;
    // libsvm reads total_sv lines after "SV", one vector each: a blank line among them is a
    // vector without coefficients to it.
    if (blank_seen_) {
      Fail("SV", "a blank line comes before support vector " + std::to_string(vectors_));
    }
    const int coefficients = std::max(1, info_.nr_class - 1);
    if (static_cast<int>(words.size()) < coefficients) {
      Fail("SV", "support vector " + std::to_string(vectors_) + " lacks its coefficients");
    }
    for (int c = 0; c < coefficients; ++c) {
      double coefficient = 0;
      if (!ParseFinite(words[c], &coefficient)) {
        Fail("SV", "support vector " + std::to_string(vectors_) + ": coefficient '" + words[c] +
                       "' is not a finite number");
      }
    }
    int previous = 0;
    for (std::size_t w = coefficients; w < words.size(); ++w) {
      const std::string& pair = words[w];
      const auto colon = pair.find(':');
      if (colon == std::string::npos) Fail("SV", "'" + pair + "' is not index:value");
      int index = 0;
      double value = 0;
      if (!ParseInt(pair.substr(0, colon), &index) || index <= previous) {
        Fail("SV", "feature indices must be positive and increasing ('" + pair + "')");
      }
      if (!ParseFinite(pair.substr(colon + 1), &value)) {
        Fail("SV", "'" + pair + "' has no finite value");
      }
      previous = index;
      info_.max_feature_index = std::max(info_.max_feature_index, previous);
    }
  }

  // What libsvm's predictor reads without asking whether its reader found it.
  void CheckComplete() const {
    if (info_.svm_type.empty()) Fail("svm_type", "is missing (not a libsvm model)");
    const std::string& kernel = info_.kernel_type;
    if (kernel.empty()) Fail("kernel_type", "is missing");
    if (!in_vectors_) Fail("SV", "the support vector section is missing");
    if (info_.nr_class == 0) Fail("nr_class", "is missing");
    if (!seen_.count("total_sv")) Fail("total_sv", "is missing");
    if (!seen_.count("rho")) Fail("rho", "is missing");
    if (kernel != "linear" && !seen_.count("gamma")) {
      Fail("gamma", "is missing (the " + kernel + " kernel needs it)");
    }
    if (kernel == "polynomial" && !seen_.count("degree")) {
      Fail("degree", "is missing (the kernel needs it)");
    }
    if ((kernel == "polynomial" || kernel == "sigmoid") && !seen_.count("coef0")) {
      Fail("coef0", "is missing (the " + kernel + " kernel needs it)");
    }
    const bool classifier = info_.svm_type == "c_svc" || info_.svm_type == "nu_svc";
    if (classifier && static_cast<int>(info_.labels.size()) != info_.nr_class) {
      Fail("label", "must list nr_class labels");
    }
    if (classifier && static_cast<int>(nr_sv_.size()) != info_.nr_class) {
      Fail("nr_sv", "must list the support vectors of each of the nr_class classes");
    }
    std::int64_t per_class = 0;
    for (int n : nr_sv_) per_class += n;
    if (!nr_sv_.empty() && per_class != info_.total_sv) {
      Fail("nr_sv", "adds up to " + std::to_string(per_class) +
                        " support vectors but total_sv is " + std::to_string(info_.total_sv));
    }
    if (vectors_ != info_.total_sv) {
      Fail("total_sv", "says " + std::to_string(info_.total_sv) + " support vectors but " +
                           std::to_string(vectors_) + " are present (truncated model?)");
    }
  }

  const std::string& source_;
  int line_number_ = 0;
  LibsvmModelInfo info_;
  bool in_vectors_ = false;
  bool blank_seen_ = false;
  int vectors_ = 0;
  std::set<std::string> seen_;
  std::vector<int> nr_sv_;
};

}  // namespace

LibsvmModelInfo InspectLibsvmModel(std::string_view text, const std::string& source) {
  return ModelTextChecker(source).Check(text);
}

}  // namespace viewseq

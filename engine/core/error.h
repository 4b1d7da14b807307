// User-input errors: what, where and why, never an abort.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushbench {

/// One problem found in an input file: the file, the field (JSON path) and the reason.
struct Problem {
  std::string file;
  std::string field;  // e.g. "outline[3]" or "" for the whole file
  std::string reason;

  std::string to_string() const {
    return field.empty() ? file + ": " + reason : file + ": " + field + ": " + reason;
  }
};

/// Thrown for bad user input (files, flags). Carries every problem found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Problem> problems)
      : std::runtime_error(join(problems)), problems_(std::move(problems)) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  static std::string join(const std::vector<Problem>& ps) {
    std::string s;
    for (const auto& p : ps) {
      if (!s.empty()) s += '\n';
      s += p.to_string();
    }
    return s;
  }
  std::vector<Problem> problems_;
};

/// Runs `f`; what escaped it, in words, if anything did (for a thread's or a handler's last
/// line of defence, which must say what it caught and go on).
template <class F>
std::optional<std::string> escaped(F&& f) {
  try {
    f();
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string(e.what());
  } catch (...) {
    return std::string("an exception that is not a std::exception");
  }
}

}  // namespace pushbench

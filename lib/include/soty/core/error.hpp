#pragma once
// The one error policy of soty (docs/errors.md):
//  - a public function's preconditions are checked by SOTY_CHECK (soty/core/check.hpp), on in
//    every build type; a failed check throws CheckError (a bug in the caller: exit 1);
//  - bad input data or a failed read/write throws DataError, whose message names the file
//    and the field ("FILE: FIELD: MESSAGE");
//  - a bad option value or combination throws UsageError, whose message names the option;
//  - something the command needs that the machine does not give now (a display, a lock held
//    by another process) throws UnavailableError;
//  - a computation that failed on valid input (training that diverged) throws
//    ComputationError, saying what happened and what to try;
//  - HDF5 and OpenCV failures are caught at the library boundary and rethrown as DataError
//    (Box2D asserts inside itself; nothing is caught there).
// Apps map every soty::Error to exit code 2 and CheckError or any other exception to exit 1
// (apps/common/app_main.hpp).
#include <stdexcept>
#include <string>

namespace soty {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input data or a failed read/write. what() reads "FILE: FIELD: MESSAGE".
class DataError : public Error {
 public:
  DataError(std::string file, std::string field, const std::string& message)
      : Error(Compose(file, field, message)),
        file_(std::move(file)),
        field_(std::move(field)),
        message_(message) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  ///< without file and field

 private:
  static std::string Compose(const std::string& file, const std::string& field,
                             const std::string& message) {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!field.empty()) s += field + ": ";
    return s + message;
  }
  std::string file_;
  std::string field_;
  std::string message_;
};

// A bad option value or combination. what() names the option as the user wrote it (--lr).
class UsageError : public Error {
 public:
  using Error::Error;
};

// Something the command needs is not available now: no display, a labels file another
// process is editing. what() says what and how to get round it.
class UnavailableError : public Error {
 public:
  using Error::Error;
};

// A computation failed on valid input (training diverged). what() says what happened and
// what to try.
class ComputationError : public Error {
 public:
  using Error::Error;
};

// A failed SOTY_CHECK: a caller broke a documented precondition of a public function (a bug,
// not bad input). what() reads "FILE:LINE: check failed: CONDITION: MESSAGE".
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace soty

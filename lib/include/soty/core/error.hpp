#pragma once
// The one error policy of soty (see docs/errors.md):
//  - programmer errors (broken invariants, out-of-range indices) assert;
//  - bad data or I/O throws DataError, whose message names the file and the field;
//  - bad options throw UsageError, whose message names the option;
//  - HDF5, OpenCV and Box2D failures are caught at the library boundary and rethrown as these.
// Apps map UsageError and DataError to exit code 2 (apps/common/app_main.hpp).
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
      : Error(Compose(file, field, message)), file_(std::move(file)), field_(std::move(field)) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  static std::string Compose(const std::string& file, const std::string& field,
                             const std::string& message) {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!field.empty()) s += field + ": ";
    return s + message;
  }
  std::string file_;
  std::string field_;
};

// A bad option value or combination. what() names the option.
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace soty

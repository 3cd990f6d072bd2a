#pragma once

#include <string>
#include <utility>
#include <variant>

namespace ridgeline {

//! What kind of expected failure happened; the CLI maps these to exit codes.
enum class ErrorCode {
  kIo,               //!< the file could not be opened, read or written
  kParse,            //!< the content does not follow its format
  kInvalidArgument,  //!< a parameter or option is out of its range
  kLimitExceeded,    //!< the input would exceed a configured size or memory limit
  kUnsupported,      //!< a valid input that this build cannot handle (e.g. LAZ)
  kCancelled,        //!< stopped on request (signal, callback)
};

//! An expected failure: a code and a message that names the input and what is wrong with it.
struct Error {
  Error() = default;
  Error(ErrorCode code_in, std::string message_in, std::string limit_in = {})
      : code(code_in), message(std::move(message_in)), limit(std::move(limit_in)) {}
  ErrorCode code{ErrorCode::kIo};
  std::string message;
  //! For kLimitExceeded: the parameter that sets the exceeded limit (e.g. "max_points"), so that
  //! the CLI can name the option that raises it; empty otherwise.
  std::string limit;
};

//! Either a value or an Error (a small stand-in for C++23 std::expected). [[nodiscard]], as is
//! Status: dropping one unread is a compiler warning; `(void)` says it is meant.
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool has_value() const { return data_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & { return std::get<0>(data_); }
  const T& value() const& { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<1>(data_); }

 private:
  std::variant<T, Error> data_;
};

//! Success or an Error, for operations with no value to return.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_{true};
};

}  // namespace ridgeline

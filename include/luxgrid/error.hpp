#pragma once
/// \file error.hpp
/// The exception hierarchy of luxgrid. Every message is a complete, user-facing sentence
/// fragment such as "office.json: /luminaires/2/position: outside the room (z = 3.4 > height 3.0)"
/// or "lamp.ies:14: expected 37 vertical angles, found 12"; the CLI prints it after
/// "luxgrid: error: ".

#include <stdexcept>
#include <string>

namespace luxgrid {

/// Base of every error luxgrid throws.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  /// The exit status the CLI uses for this error (2 bad input, 1 runtime failure).
  virtual int exit_code() const noexcept { return 1; }
};

/// Bad usage or bad input: a malformed scene, photometric file or argument. Exit status 2.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message) {}
  int exit_code() const noexcept override { return 2; }
};

/// A failure of the environment: no OpenCL device, a device error, an unwritable folder.
/// Exit status 1.
class RuntimeError : public Error {
 public:
  explicit RuntimeError(const std::string& message) : Error(message) {}
};

/// An OpenCL failure (build error, out of device memory, ...). The message names the device.
class DeviceError : public RuntimeError {
 public:
  explicit DeviceError(const std::string& message) : RuntimeError(message) {}
};

/// Where in an input file something is: the file name and a 1-based line (0 = unknown).
struct FileLocation {
  std::string file;
  int line = 0;
  /// "file:line" or just "file" when the line is unknown.
  std::string str() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

/// Throws InputError("file:line: message").
[[noreturn]] inline void throw_input_error(const FileLocation& where, const std::string& message) {
  throw InputError(where.str() + ": " + message);
}

}  // namespace luxgrid

// Errors that reach the user. Bad input (a scene, model or option the user
// gave) is an InputError whose message names the file and the place in it;
// anything else that fails is an internal or I/O failure.
#pragma once

#include <stdexcept>
#include <string>

namespace illum {

// Exit statuses of the command line (documented in README.md).
enum ExitStatus : int {
  kExitOk = 0,
  kExitBadInput = 1,  // malformed or invalid scene, model or image
  kExitUsage = 2,     // wrong command-line arguments
  kExitOutput = 3,    // the output could not be written (OutputError)
  kExitInternal = 4,  // out of memory, or a bug: anything else
};

// Writing a result failed (the folder, the disk, the rename); the message
// names the file and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public std::runtime_error {
 public:
  // `where` is a JSON path ("objects[2].material"), "line 12", or empty.
  InputError(const std::string& file, const std::string& where, const std::string& message)
      : std::runtime_error(format(file, where, message)) {}

 private:
  // "file: where: message", made one short printable line: values longer
  // than 100 characters cut, control and non-UTF-8 bytes as \xNN.
  static std::string format(const std::string& file, const std::string& where,
                            const std::string& message);
};

}  // namespace illum

// Errors: InputError is what a user did wrong (bad file, bad option): the CLI prints
// "fabsynth: error: FILE: what" and exits 2. Anything else is an internal failure (exit 1).
#pragma once
#include <stdexcept>
#include <string>

namespace fab {

class InputError : public std::runtime_error {
public:
    // file may be empty when the error is about an option rather than a file.
    InputError(std::string file, const std::string& what)
        : std::runtime_error(what), file_(std::move(file)) {}
    const std::string& file() const { return file_; }
    // The single line the CLI prints (without the "fabsynth: error: " prefix).
    std::string line() const { return file_.empty() ? what() : file_ + ": " + what(); }

private:
    std::string file_;
};

// Thrown when the user asked for something this build does not do (exit 1).
class NotAvailable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace fab

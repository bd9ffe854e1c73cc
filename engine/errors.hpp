#pragma once
#include <stdexcept>

namespace vanedem {

// Bad input (experiment file, --set, bead file, output path): the message names the file, the key
// or line, and what is wrong. The command line turns it into one line on stderr and exit status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vanedem

// Bad input to the job room (a bake or farm request that cannot be done as asked): the CLI
// prints its one line and exits 2, like its own usage errors.
#pragma once

#include <stdexcept>

namespace vdbake::job {

struct RequestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace vdbake::job

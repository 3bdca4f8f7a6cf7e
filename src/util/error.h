// The one exception type of the project's user-facing failures.
#pragma once

#include <stdexcept>

namespace otm {

// Every user-facing failure is an otm::Error whose what() is one line that names the file or
// parameter (and the valid range where there is one).
struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace otm

#pragma once
// aspace::model — the error of a model file that cannot be written or read.
#include <string>

#include "aspace/base/FileError.h"

namespace aspace::model {

/// what() is "FILE: reason", reason saying what was expected and what was found.
class ModelFileError : public base::FileError {
 public:
  using base::FileError::FileError;
};

}  // namespace aspace::model

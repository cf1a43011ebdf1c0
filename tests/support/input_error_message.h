#pragma once
// The refusal a call makes: the message of the InputError it throws, or `accepted` when it
// throws none. The one helper behind the tests' "what does the parser say" checks.

#include <string>
#include <utility>

#include "common/input_error.h"

namespace uvms {

template <typename Call>
std::string InputErrorMessage(Call&& call, std::string accepted = "accepted") {
  try {
    std::forward<Call>(call)();
  } catch (const InputError& e) {
    return e.what();
  }
  return accepted;
}

}  // namespace uvms

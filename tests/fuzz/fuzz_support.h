#pragma once
// What the three libFuzzer targets (study, tune and model files) share: the contract they check
// and the source tree their inputs resolve paths against.
//
// The contract (issue 11, "no input may crash the program"): a parser either accepts its input
// or refuses it with uvms::InputError, which the command line turns into exit code 2 and one
// line naming file, JSON path, value and expectation. Any other exception escaping is a bug
// (the user would get exit 1 and a raw library message), so the target aborts and libFuzzer
// records the input; so does a crash, a sanitizer report, a leak or a hang (-timeout).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace uvms::fuzz {

/// The source tree compiled in (plant's UVMS_SOURCE_DIR), where the inputs' relative model and
/// study paths resolve: a study as if it sat in studies/, a model as if in plant/models/.
std::string SourceRoot();

/// Runs `body`; returns normally when it completes or throws uvms::InputError. Any other
/// exception is reported on stderr with its type and message, then the process aborts.
void ExpectOnlyInputError(std::string_view target, const std::function<void()>& body);

/// The string at document[key], if any, must name a file under SourceRoot() that is a regular
/// file, or nothing at all (a refusal the parser must give). Anything else, such as /dev/zero
/// or /dev/stdin, is dropped from the document, so that a fuzz input cannot make the parser
/// read a device forever; `source` is the file the path is relative to.
void ConfineFilePath(nlohmann::json* document, std::string_view key, const std::string& source);

}  // namespace uvms::fuzz

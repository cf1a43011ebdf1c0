#include "tests/fuzz/fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <system_error>
#include <typeinfo>

#include "common/input_error.h"

namespace uvms::fuzz {

std::string SourceRoot() { return UVMS_SOURCE_DIR; }

void ExpectOnlyInputError(std::string_view target, const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError&) {
    // The refusal the contract asks for.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_%.*s: %s escaped instead of uvms::InputError: %s\n",
                 static_cast<int>(target.size()), target.data(), typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz_%.*s: a non-std exception escaped instead of uvms::InputError\n",
                 static_cast<int>(target.size()), target.data());
    std::abort();
  }
}

void ConfineFilePath(nlohmann::json* document, std::string_view key, const std::string& source) {
  namespace fs = std::filesystem;
  if (!document->is_object()) return;
  const auto it = document->find(std::string(key));
  if (it == document->end() || !it->is_string()) return;
  const fs::path written(it->get<std::string>());
  const fs::path resolved =
      (written.is_absolute() ? written : fs::path(source).parent_path() / written)
          .lexically_normal();
  const std::string root = SourceRoot() + "/";
  std::error_code error;
  const fs::file_status status = fs::status(resolved, error);
  const bool inside = resolved.string().rfind(root, 0) == 0;
  const bool readable_kind =
      !fs::exists(status) || fs::is_regular_file(status) || fs::is_directory(status);
  if (!inside || !readable_kind) document->erase(it);
}

}  // namespace uvms::fuzz

#include "studies/scaleout/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "studies/scaleout/parallel.h"

namespace uvms {
namespace {

using nlohmann::json;

constexpr std::string_view kFormat = "uvmsbench.checkpoint/1";
constexpr std::string_view kAlphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

struct Fnv1a {
  std::uint64_t state = 14695981039346656037ULL;
  void Add(std::string_view bytes) {
    for (const char c : bytes) {
      state ^= static_cast<unsigned char>(c);
      state *= 1099511628211ULL;
    }
  }
  std::string Hex() const {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 0; i < 16; ++i) out[15 - i] = kDigits[(state >> (4 * i)) & 0xF];
    return out;
  }
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

json Header(const CheckpointIdentity& id) {
  return {{"checkpoint", kFormat},
          {"command", id.command},
          {"name", id.name},
          {"input", id.input},
          {"code", id.code}};
}

// Refused unless `header` (the checkpoint's first line) is this run's: the message names the
// first field that differs, and what it would take to start again.
void CheckHeader(const std::string& path, const json& header, const CheckpointIdentity& id) {
  const auto shown = [&](const char* key) {
    return header.is_object() && header.contains(key) ? ShowJson(header[key]) : "missing";
  };
  if (!header.is_object() || header.value("checkpoint", json()) != kFormat) {
    throw InputError(FormatInputError(
        path, "/checkpoint", header.is_object() ? shown("checkpoint") : ShowJson(header),
        "\"uvmsbench.checkpoint/1\" on the first line (a uvmsbench checkpoint)"));
  }
  const auto differs = [&](const char* key, const std::string& expected, const std::string& why) {
    if (header.value(key, json()) != expected) {
      throw InputError(FormatInputError(
          path, std::string("/") + key, shown(key),
          "\"" + expected + "\", this run's (" + why +
              "; remove the file, or name another with --checkpoint, to start again)"));
    }
  };
  differs("command", id.command, "the checkpoint of another command");
  differs("input", id.input, "the checkpoint of another study, model, seed or --set value");
  differs("code", id.code, "written by another build of uvmsbench or with other plugins");
}

// The items after the header, up to the first line that is torn (no newline: killed during its
// write) or unreadable; `*good_length` is where that line starts. A line nested deeper than
// kMaxJsonDepth is no torn write but a damaged file: refused, naming `path` and the line.
template <typename Visit>
void ForEachItem(const std::string& text, const std::string& path, std::size_t* good_length,
                 const Visit& visit) {
  std::size_t start = text.find('\n');
  if (start == std::string::npos) {
    *good_length = 0;
    return;
  }
  ++start;
  std::int64_t line = 2;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    const json item = ParseJsonTextOrDiscarded(std::string_view(text).substr(start, end - start),
                                               path + ": line " + std::to_string(line));
    if (!item.is_object() || !item.contains("map") || !item["map"].is_number_integer() ||
        !item.contains("item") || !item["item"].is_number_integer() || !item.contains("tag") ||
        !item["tag"].is_string() || !item.contains("result") || !item["result"].is_string()) {
      break;
    }
    visit(item, line);
    start = end + 1;
    ++line;
  }
  *good_length = start;
}

// Refused now, before any work, rather than when the first item finishes.
void CheckWritableFolder(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const std::string dir = folder.empty() ? "." : folder.string();
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(FormatInputError(path, "/",
                                      "not writable (" + std::string(std::strerror(errno)) + ")",
                                      "a path in an existing, writable directory"));
  }
}

void WriteAll(int descriptor, std::string_view bytes, const std::string& path) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(descriptor, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot append to checkpoint " + path + ": " + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
}

}  // namespace

std::string HashText(std::string_view text) {
  Fnv1a hash;
  hash.Add(text);
  return hash.Hex();
}

std::string CodeHash(const std::vector<std::string>& plugins) {
  Fnv1a hash;
  hash.Add(ReadWholeFile("/proc/self/exe"));
  for (const std::string& plugin : plugins) {
    hash.Add(plugin);
    hash.Add(ReadWholeFile(plugin));
  }
  return hash.Hex();
}

std::string EncodeBase64(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t chunk = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      chunk = (chunk << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? kAlphabet[(chunk >> (18 - 6 * k)) & 0x3F] : '=';
    }
  }
  return out;
}

std::string DecodeBase64(std::string_view text) {
  if (text.size() % 4 != 0) throw std::invalid_argument("base64 length not a multiple of 4");
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    std::uint32_t chunk = 0;
    int padding = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      std::uint32_t value = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++padding;
      } else {
        const std::size_t at = kAlphabet.find(c);
        if (at == std::string_view::npos || padding > 0) {
          throw std::invalid_argument("not base64");
        }
        value = static_cast<std::uint32_t>(at);
      }
      chunk = (chunk << 6) | value;
    }
    for (int k = 0; k < 3 - padding; ++k) out += static_cast<char>((chunk >> (16 - 8 * k)) & 0xFF);
  }
  return out;
}

std::unique_ptr<Checkpoint> Checkpoint::Open(const std::string& path,
                                             const CheckpointIdentity& identity, bool resume) {
  CheckWritableFolder(path);
  const bool exists = std::filesystem::exists(path);
  if (exists && !resume) {
    throw InputError(FormatInputError(path, "/", "the checkpoint of an unfinished run",
                                      "--resume to continue it, or the file removed to start "
                                      "again"));
  }
  // Every rank reads and checks the file alike, so that a refusal ends every rank the same way
  // before any of them waits for another.
  std::map<std::pair<std::int64_t, std::int64_t>, Item> items;
  std::size_t good_length = 0;
  if (exists) {
    const std::string text = ReadWholeFile(path);
    const std::size_t first_end = text.find('\n');
    const json header =
        ParseJsonTextOrDiscarded(std::string_view(text).substr(0, first_end), path + ": line 1");
    CheckHeader(path, header, identity);
    ForEachItem(text, path, &good_length, [&](const json& item, std::int64_t) {
      items[{item["map"].get<std::int64_t>(), item["item"].get<std::int64_t>()}] =
          Item{item["tag"].get<std::string>(), DecodeBase64(item["result"].get<std::string>())};
    });
  }
  parallel::Barrier();
  if (parallel::Rank() == 0) {
    if (exists) {
      // Drops a torn last line, so that the next item starts on a line of its own.
      std::filesystem::resize_file(path, good_length);
    } else {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0) {
        throw std::runtime_error("cannot create checkpoint " + path + ": " + std::strerror(errno));
      }
      WriteAll(fd, Header(identity).dump() + "\n", path);
      ::close(fd);
    }
  }
  parallel::Barrier();
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (descriptor < 0) {
    throw std::runtime_error("cannot open checkpoint " + path + ": " + std::strerror(errno));
  }
  return std::unique_ptr<Checkpoint>(new Checkpoint(path, descriptor, std::move(items)));
}

Checkpoint::Checkpoint(std::string path, int descriptor,
                       std::map<std::pair<std::int64_t, std::int64_t>, Item> items)
    : path_(std::move(path)), descriptor_(descriptor), items_(std::move(items)) {}

Checkpoint::~Checkpoint() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

std::int64_t Checkpoint::BeginMap(std::string_view tag) {
  tags_.emplace_back(tag);
  return static_cast<std::int64_t>(tags_.size()) - 1;
}

const std::string* Checkpoint::Find(std::int64_t map, std::int64_t item) const {
  const auto it = items_.find({map, item});
  if (it == items_.end()) return nullptr;
  const std::string& expected = tags_.at(static_cast<std::size_t>(map));
  if (it->second.tag != expected) {
    throw InputError(FormatInputError(
        path_, "/tag", "\"" + it->second.tag + "\"",
        "\"" + expected + "\" for item " + std::to_string(item) + " of map " + std::to_string(map) +
            " (the checkpoint records other work than this run does; remove it to start "
            "again)"));
  }
  return &it->second.result;
}

void Checkpoint::Record(std::int64_t map, std::int64_t item, std::string_view result) {
  const std::string line = json{{"map", map},
                                {"item", item},
                                {"tag", tags_.at(static_cast<std::size_t>(map))},
                                {"result", EncodeBase64(result)}}
                               .dump() +
                           "\n";
  const std::lock_guard<std::mutex> lock(write_mutex_);
  WriteAll(descriptor_, line, path_);
}

std::map<std::int64_t, std::string> Checkpoint::ReadMap(std::int64_t map) const {
  std::map<std::int64_t, std::string> out;
  std::size_t good_length = 0;
  ForEachItem(ReadWholeFile(path_), path_, &good_length, [&](const json& item, std::int64_t) {
    if (item["map"].get<std::int64_t>() == map) {
      out[item["item"].get<std::int64_t>()] = DecodeBase64(item["result"].get<std::string>());
    }
  });
  return out;
}

void Checkpoint::Remove() { std::filesystem::remove(path_); }

}  // namespace uvms

// A structure-aware mutator for the JSON fuzz targets (libFuzzer's LLVMFuzzerCustomMutator).
//
// Byte-level mutation of a study file almost always breaks its JSON, so the fuzzer would spend
// its time in the lexer and rarely reach the study parser's checks. Three mutations in four
// therefore parse the input, change the document as a person editing it might (a value of the
// wrong type, an edge number, a missing, extra or misspelt key, an array of the wrong length, a
// subtree moved elsewhere) and write it back; the fourth is libFuzzer's own byte mutation with
// the -dict tokens, which reaches truncated and malformed JSON and numbers out of double range
// that a written-back document never holds.
//
// Documents are kept clear of the depth at which copying, walking or dumping a json (all
// recursive) would overflow this mutator's own stack: an input nested deeper than
// kMutableDepth only gets byte mutations. One edit in nine wraps a value in about
// uvms::kMaxJsonDepth arrays or objects, so that both sides of the readers' depth limit are
// tried (issue 28: 100,000 nested arrays crashed the program).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "common/json_reader.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

using nlohmann::json;
using Random = std::minstd_rand;

constexpr int kMutableDepth = 4 * uvms::kMaxJsonDepth;

// Keys and strings seen in any input so far: the vocabulary of the format (the seeds hold every
// key of it). Bounded, so that a long run's memory stays flat.
constexpr std::size_t kMaxVocabulary = 4096;
std::vector<std::string> g_keys;
std::vector<std::string> g_strings;
std::set<std::string> g_seen;

void Remember(const std::string& word, std::vector<std::string>* into) {
  if (word.size() > 64 || g_seen.size() >= kMaxVocabulary) return;
  if (g_seen.insert(word).second) into->push_back(word);
}

void Harvest(const json& node) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      Remember(it.key(), &g_keys);
      Harvest(it.value());
    }
  } else if (node.is_array()) {
    for (const json& element : node) Harvest(element);
  } else if (node.is_string()) {
    Remember(node.get<std::string>(), &g_strings);
  }
}

std::size_t Below(Random& rng, std::size_t n) { return n == 0 ? 0 : rng() % n; }

std::string AnyWord(Random& rng) {
  const std::size_t total = g_keys.size() + g_strings.size();
  if (total == 0) return "x";
  const std::size_t i = Below(rng, total);
  return i < g_keys.size() ? g_keys[i] : g_strings[i - g_keys.size()];
}

// A key one edit away from `key`: the "did you mean" paths of the readers.
std::string NearMiss(const std::string& key, Random& rng) {
  std::string out = key;
  if (out.empty()) return "x";
  const std::size_t i = Below(rng, out.size());
  switch (Below(rng, 4)) {
    case 0:
      out.erase(i, 1);
      break;
    case 1:
      out.insert(i, 1, out[i]);
      break;
    case 2:
      out[i] = static_cast<char>('a' + Below(rng, 26));
      break;
    default:
      if (i + 1 < out.size()) std::swap(out[i], out[i + 1]);
      break;
  }
  return out;
}

json EdgeNumber(Random& rng) {
  constexpr double kDoubles[] = {0.0,  -0.0, 0.5,   -1.0, 1e-300, 4.9e-324, 1e-9,
                                 1e-3, 0.1,  2.5,   99.9, 1e3,    1e5,      1e6,
                                 1e9,  1e12, 1e300, -1e9, 1e308,  -1e308};
  // Small counts around the sizes the formats use: 3, 6, 6 + n, kMaxJoints = 8, kMaxDof = 14.
  constexpr std::int64_t kIntegers[] = {0, 1, -1, 2, 3, 5, 6, 7, 8, 9, 13, 14, 15, 16, 1000000};
  switch (Below(rng, 6)) {
    case 0:
    case 1:
      return kDoubles[Below(rng, std::size(kDoubles))];
    case 2:
    case 3:
      return kIntegers[Below(rng, std::size(kIntegers))];
    case 4:
      return Below(rng, 2) == 0 ? std::numeric_limits<std::int64_t>::max()
                                : std::numeric_limits<std::int64_t>::min();
    default:
      return Below(rng, 2) == 0 ? json(std::numeric_limits<std::uint64_t>::max())
                                : json(std::int64_t{1} << 40);
  }
}

json RandomValue(Random& rng) {
  switch (Below(rng, 10)) {
    case 0:
      return nullptr;
    case 1:
      return Below(rng, 2) == 0;
    case 2:
    case 3:
      return EdgeNumber(rng);
    case 4:
      return AnyWord(rng);
    case 5:
      return Below(rng, 2) == 0 ? json("") : json(std::string(300, 'a'));
    case 6:
      return json::array();
    case 7:
      return json::object();
    case 8:
      return json::array({EdgeNumber(rng), EdgeNumber(rng), EdgeNumber(rng)});
    default:
      return json::object({{AnyWord(rng), RandomValue(rng)}});
  }
}

json TweakNumber(const json& value, Random& rng) {
  if (value.is_number_integer() || value.is_number_unsigned()) {
    // In unsigned arithmetic, which wraps where the signed one would overflow.
    const std::uint64_t u = value.get<std::uint64_t>();
    const auto wrapped = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
    switch (Below(rng, 6)) {
      case 0:
        return wrapped(u + 1);
      case 1:
        return wrapped(u - 1);
      case 2:
        return wrapped(0 - u);
      case 3:
        return value.get<double>();  // the same value as a float: 1.0 for 1
      case 4:
        return wrapped(u * 1000);
      default:
        return EdgeNumber(rng);
    }
  }
  const double x = value.get<double>();
  switch (Below(rng, 7)) {
    case 0:
      return -x;
    case 1:
      return x * 10.0;
    case 2:
      return x / 10.0;
    case 3:
      return x * 1e6;
    case 4:
      return std::nextafter(x, std::numeric_limits<double>::infinity());
    case 5:
      return static_cast<std::int64_t>(std::clamp(x, -1e15, 1e15));
    default:
      return EdgeNumber(rng);
  }
}

void Collect(json* node, std::vector<json*>* out) {
  out->push_back(node);
  if (node->is_object() || node->is_array()) {
    for (auto it = node->begin(); it != node->end(); ++it) Collect(&*it, out);
  }
}

// One edit at a node picked uniformly over the document.
void MutateOnce(json* document, Random& rng) {
  std::vector<json*> nodes;
  Collect(document, &nodes);
  json& node = *nodes[Below(rng, nodes.size())];
  // A copy of any node, taken before `node` changes (it may be an ancestor of it).
  const json other = *nodes[Below(rng, nodes.size())];
  switch (Below(rng, 9)) {
    case 0:
      node = RandomValue(rng);
      break;
    case 8: {  // nested about as deep as the readers allow, on either side of the limit
      const std::size_t levels = uvms::kMaxJsonDepth - 8 + Below(rng, 17);
      const bool objects = Below(rng, 2) == 0;
      for (std::size_t i = 0; i < levels; ++i) {
        node = objects ? json::object({{AnyWord(rng), std::move(node)}})
                       : json::array({std::move(node)});
      }
      break;
    }
    case 1:
      node = node.is_number() ? TweakNumber(node, rng) : RandomValue(rng);
      break;
    case 2:  // drop a key or an element
      if (node.is_object() && !node.empty()) {
        auto it = node.begin();
        std::advance(it, Below(rng, node.size()));
        node.erase(it);
      } else if (node.is_array() && !node.empty()) {
        node.erase(Below(rng, node.size()));
      }
      break;
    case 3:  // add a key or an element
      if (node.is_object()) {
        const std::size_t n = g_keys.size();
        const std::string key = n == 0 ? "x" : g_keys[Below(rng, n)];
        node[key] = Below(rng, 2) == 0 ? other : RandomValue(rng);
      } else if (node.is_array()) {
        node.push_back(node.empty() || Below(rng, 2) == 0 ? RandomValue(rng)
                                                          : node[Below(rng, node.size())]);
      }
      break;
    case 4:  // an array of another length, or a misspelt key
      if (node.is_array()) {
        const std::size_t n = node.size();
        const std::size_t lengths[] = {0, 1, n > 0 ? n - 1 : 0, n + 1, 2 * n, 9, 15, 64};
        const std::size_t length = lengths[Below(rng, std::size(lengths))];
        const json filler = n > 0 ? node[n - 1] : EdgeNumber(rng);
        while (node.size() > length) node.erase(node.size() - 1);
        while (node.size() < length) node.push_back(filler);
      } else if (node.is_object() && !node.empty()) {
        auto it = node.begin();
        std::advance(it, Below(rng, node.size()));
        const std::string key = it.key();
        json value = it.value();
        node.erase(key);
        node[NearMiss(key, rng)] = std::move(value);
      }
      break;
    case 5:
      node = other;
      break;
    case 6:  // wrap in an array, or unwrap
      if ((node.is_array() || node.is_object()) && node.size() == 1) {
        const json inner = node.is_array() ? node[0] : node.begin().value();
        node = inner;
      } else {
        node = json::array({node});
      }
      break;
    default:  // another word of the format where a string is
      node = node.is_string() && Below(rng, 2) == 0 ? json(NearMiss(node.get<std::string>(), rng))
                                                    : json(AnyWord(rng));
      break;
  }
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
  Random rng(seed);
  if (Below(rng, 4) == 0) return LLVMFuzzerMutate(data, size, max_size);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (uvms::JsonNestingDepth(bytes) > kMutableDepth) return LLVMFuzzerMutate(data, size, max_size);
  json document = json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return LLVMFuzzerMutate(data, size, max_size);
  Harvest(document);
  const std::size_t edits = 1 + Below(rng, 3);
  for (std::size_t i = 0; i < edits; ++i) MutateOnce(&document, rng);
  // Indented half the time, so that line and column positions of later byte edits vary.
  // A misspelt key may have cut a UTF-8 sequence: written with U+FFFD rather than thrown.
  const std::string text =
      document.dump(Below(rng, 2) == 0 ? -1 : 2, ' ', false, json::error_handler_t::replace);
  if (text.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, text.data(), text.size());
  return text.size();
}

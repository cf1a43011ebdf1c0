#pragma once
// An append-only record of finished work items, so that an interrupted or killed campaign
// resumes where it stopped and ends with the table an uninterrupted run writes.
//
// The file is JSON Lines. Its first line names the run it belongs to,
//
//   {"checkpoint":"uvmsbench.checkpoint/1","command":"run","name":"compare_current",
//    "input":"<hash>","code":"<hash>"}
//
// and every further line is one finished work item, written with one write(2) and so flushed
// as it finishes, by whichever thread or rank computed it:
//
//   {"map":M,"item":I,"tag":"<hash>","result":"<base64>"}
//
// M counts the parallel::DistributedMap calls of the process (a run makes one, a tuning one per
// evaluation), I is the item's index and `result` its bytes, exactly as DistributedMap returns
// them. The work is a deterministic function of the input, so a resumed process makes the same
// calls in the same order, takes the items it finds from the file and computes the rest: the
// final table is byte for byte the uninterrupted one outside timing and provenance. `tag` is a
// hash of what the call computes (a tuning's parameters and trial range), checked on every
// item taken back.
//
// Identity: `input` hashes the filled-in input (the study echoed with every default, the model
// file, the tune file), `code` the program and its plugins (their bytes). A checkpoint whose
// identity differs from the run's is refused, as is an existing one without --resume (it is the
// record of an unfinished run). A torn last line, left by SIGKILL during its write, is dropped.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace uvms {

/// FNV-1a, 64 bits, as 16 hex digits: an identity, not a defence against forgery.
std::string HashText(std::string_view text);
/// HashText of the program's own bytes (/proc/self/exe) and of each file in `plugins`.
std::string CodeHash(const std::vector<std::string>& plugins);

std::string EncodeBase64(std::string_view bytes);
/// Throws std::invalid_argument unless `text` is base64 as EncodeBase64 writes it.
std::string DecodeBase64(std::string_view text);

/// What a checkpoint belongs to.
struct CheckpointIdentity {
  std::string command;  ///< "run", "tune"
  std::string name;     ///< the study's or tune file's name, for the reader
  std::string input;    ///< HashText of the filled-in input
  std::string code;     ///< CodeHash
};

class Checkpoint {
 public:
  /// Opens the checkpoint of a run on every rank (collective under MPI). Without `resume`, an
  /// existing file is refused (InputError: the record of an unfinished run); with `resume`, a
  /// missing file starts a new checkpoint, and an existing one must carry `identity` (else
  /// InputError naming the field that differs) and its items are read back.
  static std::unique_ptr<Checkpoint> Open(const std::string& path,
                                          const CheckpointIdentity& identity, bool resume);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  const std::string& path() const { return path_; }
  /// Items read back when the checkpoint was opened.
  std::int64_t resumed_items() const { return static_cast<std::int64_t>(items_.size()); }

  /// Starts the next DistributedMap call and returns its index; `tag` names what it computes.
  std::int64_t BeginMap(std::string_view tag);
  /// The recorded result of item `item` of map `map`, or nullptr. Throws InputError when the
  /// recorded item was computed for another tag.
  const std::string* Find(std::int64_t map, std::int64_t item) const;
  /// Appends a finished item (thread-safe; one write(2) per line).
  void Record(std::int64_t map, std::int64_t item, std::string_view result);
  /// Every item of map `map` the file holds now, from every rank, by item index.
  std::map<std::int64_t, std::string> ReadMap(std::int64_t map) const;
  /// Deletes the file: the run it records is complete (call on one rank).
  void Remove();

 private:
  struct Item {
    std::string tag;
    std::string result;
  };
  Checkpoint(std::string path, int descriptor,
             std::map<std::pair<std::int64_t, std::int64_t>, Item> items);

  std::string path_;
  int descriptor_ = -1;
  std::map<std::pair<std::int64_t, std::int64_t>, Item> items_;  // read back, by (map, item)
  std::vector<std::string> tags_;                                // of this process's maps
  std::mutex write_mutex_;
};

}  // namespace uvms

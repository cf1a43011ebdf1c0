// The checkpoint of a campaign (studies/scaleout/checkpoint.h): its encoding, its identity, a
// torn last line, and DistributedMap and DistributedStream taking back what it holds.

#include "studies/scaleout/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/input_error.h"
#include "studies/scaleout/parallel.h"

namespace uvms {
namespace checkpoint_test {
namespace {

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("uvms_checkpoint_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    path_ = (folder_ / "c.jsonl").string();
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  static CheckpointIdentity Identity(const std::string& input = "input") {
    return {.command = "run", .name = "test", .input = HashText(input), .code = "code"};
  }
  std::string Text() const {
    std::ifstream in(path_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  static std::string Message(const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no InputError";
  }

  std::filesystem::path folder_;
  std::string path_;
};

TEST(Base64Test, RoundTripsEveryLengthAndByte) {
  std::mt19937 random(7);
  for (int length = 0; length < 64; ++length) {
    std::string bytes(static_cast<std::size_t>(length), '\0');
    for (char& c : bytes) c = static_cast<char>(random() & 0xFF);
    const std::string text = EncodeBase64(bytes);
    EXPECT_EQ(text.size(), static_cast<std::size_t>((length + 2) / 3 * 4));
    EXPECT_EQ(DecodeBase64(text), bytes) << "length " << length;
  }
  // RFC 4648 section 10 test vectors.
  EXPECT_EQ(EncodeBase64("foob"), "Zm9vYg==");
  EXPECT_EQ(EncodeBase64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(EncodeBase64("foobar"), "Zm9vYmFy");
  EXPECT_THROW(DecodeBase64("Zm9"), std::invalid_argument);
  EXPECT_THROW(DecodeBase64("Zm=v"), std::invalid_argument);
  EXPECT_THROW(DecodeBase64("Zm9*"), std::invalid_argument);
}

TEST(HashTextTest, IsFnv1a64) {
  // The published FNV-1a 64 test values (Fowler, Noll, Vo; draft-eastlake-fnv).
  EXPECT_EQ(HashText(""), "cbf29ce484222325");
  EXPECT_EQ(HashText("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(HashText("foobar"), "85944171f73967e8");
}

TEST_F(CheckpointTest, RecordsAndTakesBackItemsOfTheSameTag) {
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), /*resume=*/false);
    EXPECT_EQ(checkpoint->resumed_items(), 0);
    const std::int64_t map = checkpoint->BeginMap("tag0");
    checkpoint->Record(map, 3, std::string("\0\1\2 bytes", 9));
    checkpoint->Record(map, 1, "one");
  }
  auto resumed = Checkpoint::Open(path_, Identity(), /*resume=*/true);
  EXPECT_EQ(resumed->resumed_items(), 2);
  const std::int64_t map = resumed->BeginMap("tag0");
  ASSERT_NE(resumed->Find(map, 3), nullptr);
  EXPECT_EQ(*resumed->Find(map, 3), std::string("\0\1\2 bytes", 9));
  EXPECT_EQ(*resumed->Find(map, 1), "one");
  EXPECT_EQ(resumed->Find(map, 2), nullptr);
  EXPECT_EQ(resumed->ReadMap(0).size(), 2u);
}

TEST_F(CheckpointTest, RefusesAnotherTagAnotherIdentityAndAFreshStartOverIt) {
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), false);
    checkpoint->Record(checkpoint->BeginMap("tag0"), 0, "x");
  }
  EXPECT_EQ(Message([&] { Checkpoint::Open(path_, Identity(), false); }),
            path_ +
                ": /: the checkpoint of an unfinished run: expected --resume to continue it, "
                "or the file removed to start again");
  const std::string message = Message([&] { Checkpoint::Open(path_, Identity("other"), true); });
  EXPECT_EQ(message.rfind(path_ + ": /input: \"" + HashText("input") + "\": expected \"" +
                              HashText("other") + "\", this run's",
                          0),
            0u)
      << message;
  auto resumed = Checkpoint::Open(path_, Identity(), true);
  const std::int64_t map = resumed->BeginMap("another tag");
  EXPECT_NE(Message([&] { resumed->Find(map, 0); }).find(": /tag: "), std::string::npos);
}

TEST_F(CheckpointTest, DropsATornLastLineAndAppendsAfterTheGoodOnes) {
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), false);
    const std::int64_t map = checkpoint->BeginMap("t");
    checkpoint->Record(map, 0, "zero");
    checkpoint->Record(map, 1, "one");
  }
  // SIGKILL in the middle of a write: half a line, no newline.
  const std::string whole = Text();
  {
    std::ofstream out(path_, std::ios::binary | std::ios::app);
    out << "{\"map\":0,\"item\":2,\"tag\":\"t\",\"res";
  }
  {
    auto resumed = Checkpoint::Open(path_, Identity(), true);
    EXPECT_EQ(resumed->resumed_items(), 2);
    EXPECT_EQ(Text(), whole) << "the torn line is cut off";
    resumed->Record(resumed->BeginMap("t"), 2, "two");
  }
  auto again = Checkpoint::Open(path_, Identity(), true);
  EXPECT_EQ(again->resumed_items(), 3);
}

// Issue 28: every JSON input is read with the depth limit, the checkpoint's lines too. A line
// nested too deep is no torn write (which is dropped) but a damaged file: refused, with its line.
TEST_F(CheckpointTest, RefusesALineNestedTooDeep) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::ofstream(path_, std::ios::binary) << deep << "\n";
  const std::string refusal =
      ": /: 100000 levels of nested arrays/objects (level 65 at column "
      "65): expected at most 64 levels of nested arrays/objects";
  EXPECT_EQ(Message([&] { Checkpoint::Open(path_, Identity(), true); }),
            path_ + ": line 1" + refusal);
  std::filesystem::remove(path_);
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), false);
    checkpoint->Record(checkpoint->BeginMap("t"), 0, "zero");
  }
  const std::string good = Text();
  std::ofstream(path_, std::ios::binary | std::ios::app) << deep << "\n";
  EXPECT_EQ(Message([&] { Checkpoint::Open(path_, Identity(), true); }),
            path_ + ": line 3" + refusal);
  EXPECT_EQ(Text().substr(0, good.size()), good) << "nothing was cut";
}

TEST_F(CheckpointTest, DistributedMapComputesOnlyWhatTheCheckpointLacks) {
  std::atomic<int> computed{0};
  const auto work = [&](std::int64_t i) {
    ++computed;
    return "item " + std::to_string(i);
  };
  std::vector<std::string> first;
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), false);
    first = parallel::DistributedMap(10, 2, work, {}, checkpoint.get(), "tag");
  }
  EXPECT_EQ(computed.load(), 10);
  // Keep the header and 4 items, as if the run had been killed there.
  std::string text = Text();
  std::size_t cut = 0;
  for (int line = 0; line < 5; ++line) cut = text.find('\n', cut) + 1;
  std::filesystem::resize_file(path_, cut);
  computed = 0;
  auto resumed = Checkpoint::Open(path_, Identity(), true);
  EXPECT_EQ(resumed->resumed_items(), 4);
  EXPECT_EQ(parallel::DistributedMap(10, 2, work, {}, resumed.get(), "tag"), first);
  EXPECT_EQ(computed.load(), 6);
}

TEST_F(CheckpointTest, RefusesAFolderItCannotWrite) {
  const std::string missing = (folder_ / "no" / "c.jsonl").string();
  EXPECT_EQ(Message([&] { Checkpoint::Open(missing, Identity(), false); }),
            missing +
                ": /: not writable (No such file or directory): expected a path in an existing, "
                "writable directory");
}

TEST(DistributedStreamTest, HandsEveryResultOverInOrderWhateverTheRounds) {
  const auto work = [](std::int64_t i) { return "item " + std::to_string(i * i); };
  const std::vector<std::string> mapped = parallel::DistributedMap(11, 2, work);
  for (const std::int64_t round : {1, 3, 4, 11, 1024}) {
    std::vector<std::int64_t> order;
    std::vector<std::string> streamed;
    parallel::DistributedStream(
        11, 2, work,
        [&](std::int64_t i, std::string&& bytes) {
          order.push_back(i);
          streamed.push_back(std::move(bytes));
        },
        {}, nullptr, "", round);
    std::vector<std::int64_t> expected(11);
    for (std::int64_t i = 0; i < 11; ++i) expected[i] = i;
    EXPECT_EQ(order, expected) << "rounds of " << round;
    EXPECT_EQ(streamed, mapped) << "rounds of " << round;
  }
  EXPECT_THROW(parallel::DistributedStream(
                   3, 1, work, [](std::int64_t, std::string&&) {}, {}, nullptr, "", 0),
               std::invalid_argument);
}

TEST(DistributedStreamTest, CountsProgressAcrossRounds) {
  std::vector<std::int64_t> seen;
  parallel::DistributedStream(
      7, 1, [](std::int64_t i) { return std::to_string(i); }, [](std::int64_t, std::string&&) {},
      [&](std::int64_t done, std::int64_t n) {
        EXPECT_EQ(n, 7);
        seen.push_back(done);
      },
      nullptr, "", 3);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7}));
}

TEST_F(CheckpointTest, DistributedStreamComputesOnlyWhatTheCheckpointLacks) {
  std::atomic<int> computed{0};
  const auto work = [&](std::int64_t i) {
    ++computed;
    return "item " + std::to_string(i);
  };
  std::vector<std::string> first;
  const auto collect = [](std::vector<std::string>* out) {
    return [out](std::int64_t, std::string&& bytes) { out->push_back(std::move(bytes)); };
  };
  {
    auto checkpoint = Checkpoint::Open(path_, Identity(), false);
    parallel::DistributedStream(10, 2, work, collect(&first), {}, checkpoint.get(), "tag", 3);
  }
  EXPECT_EQ(computed.load(), 10);
  // Keep the header and 5 items, as if the run had been killed in its second round.
  std::string text = Text();
  std::size_t cut = 0;
  for (int line = 0; line < 6; ++line) cut = text.find('\n', cut) + 1;
  std::filesystem::resize_file(path_, cut);
  computed = 0;
  auto resumed = Checkpoint::Open(path_, Identity(), true);
  EXPECT_EQ(resumed->resumed_items(), 5);
  std::vector<std::string> second;
  parallel::DistributedStream(10, 2, work, collect(&second), {}, resumed.get(), "tag", 3);
  EXPECT_EQ(second, first);
  EXPECT_EQ(computed.load(), 5);
}

}  // namespace
}  // namespace checkpoint_test
}  // namespace uvms

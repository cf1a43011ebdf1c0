// Counter-based random streams (plant/random.h): the generator against its published answers,
// reproducibility and addressing, independence of streams, and the moments of the uniform and
// normal draws. Statistical checks allow k = 4 standard errors; with fixed seeds they are
// deterministic, and a correct generator fails one with probability ~6e-5 per seed.

#include "plant/random.h"

#include <Random123/philox.h>  // the reference implementation, as the oracle (docs/libraries.md)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace uvms {
namespace random_test {
namespace {

constexpr double kSigmas = 4.0;

TEST(PhiloxTest, MatchesRandom123KnownAnswers) {
  // Random123 tests/kat_vectors, the three "philox4x32 10" lines: counter, key, result.
  struct Vector {
    PhiloxBlock counter;
    std::uint32_t key0, key1;
    PhiloxBlock expected;
  };
  const Vector vectors[] = {
      {{{0, 0, 0, 0}}, 0, 0, {{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}}},
      {{{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}},
       0xffffffff,
       0xffffffff,
       {{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}}},
      {{{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}},
       0xa4093822,
       0x299f31d0,
       {{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}}},
  };
  for (const Vector& v : vectors) {
    const PhiloxBlock out = Philox4x32_10(v.counter, v.key0, v.key1);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out.word[i], v.expected.word[i]) << "word " << i;
  }
}

// Random123's philox4x32 with its default 10 rounds, the reference implementation.
PhiloxBlock Random123Philox(const PhiloxBlock& counter, std::uint32_t key0, std::uint32_t key1) {
  const r123::Philox4x32::ctr_type c = {
      {counter.word[0], counter.word[1], counter.word[2], counter.word[3]}};
  const r123::Philox4x32::key_type k = {{key0, key1}};
  const r123::Philox4x32::ctr_type out = r123::Philox4x32()(c, k);
  return PhiloxBlock{{out[0], out[1], out[2], out[3]}};
}

TEST(PhiloxTest, ReferenceImplementationGivesTheKnownAnswers) {
  // The published vectors above are what the reference computes (the Debian package ships no
  // kat_vectors file): the oracle is Random123 itself, not a transcription.
  static_assert(r123::Philox4x32::rounds == 10);
  const PhiloxBlock zero = Random123Philox({{0, 0, 0, 0}}, 0, 0);
  const PhiloxBlock pi =
      Random123Philox({{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}}, 0xa4093822, 0x299f31d0);
  EXPECT_EQ(zero.word[0], 0x6627e8d5u);
  EXPECT_EQ(zero.word[3], 0x9b00dbd8u);
  EXPECT_EQ(pi.word[0], 0xd16cfe09u);
  EXPECT_EQ(pi.word[3], 0x24126ea1u);
}

TEST(PhiloxTest, MatchesRandom123OnRandomCountersAndKeys) {
  // 4096 counters and keys from a fixed seed, plus the edges of every word's range.
  std::mt19937_64 rng(123);
  std::vector<std::uint32_t> words;
  for (int i = 0; i < 4096 * 6; ++i) words.push_back(static_cast<std::uint32_t>(rng()));
  for (std::uint32_t edge : {0u, 1u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu}) {
    for (int i = 0; i < 6; ++i) words.push_back(edge);
  }
  int mismatches = 0;
  for (std::size_t i = 0; i + 6 <= words.size(); i += 6) {
    const PhiloxBlock counter{{words[i], words[i + 1], words[i + 2], words[i + 3]}};
    const PhiloxBlock ours = Philox4x32_10(counter, words[i + 4], words[i + 5]);
    const PhiloxBlock reference = Random123Philox(counter, words[i + 4], words[i + 5]);
    for (int w = 0; w < 4; ++w) mismatches += ours.word[w] != reference.word[w];
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(PhiloxTest, StreamWordsAreRandom123BlocksInTheDocumentedLayout) {
  // random.h: key = master seed, counter = [block, purpose, trial low, trial high]; word k is
  // word k mod 2 of block k / 2, its low 32 bits first.
  for (const RandomKey key :
       {RandomKey{20240601, 3, RandomPurpose::kMeasurementNoise},
        RandomKey{0xfedcba9876543210u, 0x0123456789abcdefu, RandomPurpose::kWaves}}) {
    RandomStream stream(key);
    for (std::uint32_t block = 0; block < 64; ++block) {
      const PhiloxBlock reference =
          Random123Philox({{block, static_cast<std::uint32_t>(key.purpose),
                            static_cast<std::uint32_t>(key.trial_index),
                            static_cast<std::uint32_t>(key.trial_index >> 32)}},
                          static_cast<std::uint32_t>(key.master_seed),
                          static_cast<std::uint32_t>(key.master_seed >> 32));
      for (int half = 0; half < 2; ++half) {
        const std::uint64_t expected = std::uint64_t{reference.word[2 * half]} |
                                       (std::uint64_t{reference.word[2 * half + 1]} << 32);
        ASSERT_EQ(stream.NextBits(), expected) << "block " << block << " half " << half;
      }
    }
  }
}

TEST(RandomStreamTest, SameKeyGivesTheSameSequence) {
  RandomStream a(42, 7, RandomPurpose::kOceanCurrent);
  RandomStream b(RandomKey{42, 7, RandomPurpose::kOceanCurrent});
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.NextBits(), b.NextBits());
    ASSERT_EQ(a.NextNormal(), b.NextNormal());
    ASSERT_EQ(a.NextUniform(), b.NextUniform());
  }
}

// Pinned values: a change of the algorithm, the key layout or the arithmetic of Box-Muller (or a
// platform whose arithmetic differs) breaks replay of published trials, and shows here first.
TEST(RandomStreamTest, FirstDrawsArePinned) {
  RandomStream stream(20240601, 3, RandomPurpose::kMeasurementNoise);
  const std::uint64_t bits = stream.NextBits();
  const double uniform = stream.NextUniform();
  const double normal = stream.NextNormal();
  // The bits and the uniform were checked against an independent Python implementation of
  // Philox4x32-10 with this key layout; the normal differs from Python's libm-based Box-Muller
  // in the last bits only (0x1.117c681cbfe1bp-3 there).
  EXPECT_EQ(bits, UINT64_C(0x246d3a6c624923fb)) << std::hex << bits;
  EXPECT_EQ(uniform, 0x1.b75acdcd753eep-2) << std::hexfloat << uniform;
  EXPECT_EQ(normal, 0x1.117c681cbfe18p-3) << std::hexfloat << normal;
}

TEST(RandomStreamTest, SeekJumpsToAWord) {
  RandomStream reference(1, 2, RandomPurpose::kModelMismatch);
  std::vector<std::uint64_t> words(101);
  for (auto& w : words) w = reference.NextBits();
  for (std::uint64_t k : {0, 1, 2, 3, 50, 99, 100}) {
    RandomStream jumped(1, 2, RandomPurpose::kModelMismatch);
    jumped.Seek(k);
    EXPECT_EQ(jumped.position(), k);
    EXPECT_EQ(jumped.NextBits(), words[k]) << "k = " << k;
  }
  // Back and forth: a stream has no hidden state beyond its position.
  RandomStream s(1, 2, RandomPurpose::kModelMismatch);
  s.Seek(77);
  s.NextNormal();
  s.Seek(10);
  EXPECT_EQ(s.NextBits(), words[10]);
}

TEST(RandomStreamTest, DrawsUseAFixedNumberOfWords) {
  RandomStream s(9, 9, RandomPurpose::kInitialState);
  s.NextUniform();
  EXPECT_EQ(s.position(), 1u);
  s.NextNormal();
  EXPECT_EQ(s.position(), 3u);
  // Normal k of a stream of normals is at word 2k.
  RandomStream a(9, 9, RandomPurpose::kInitialState);
  for (int i = 0; i < 5; ++i) a.NextNormal();
  const double sixth = a.NextNormal();
  RandomStream b(9, 9, RandomPurpose::kInitialState);
  b.Seek(10);
  EXPECT_EQ(b.NextNormal(), sixth);
}

TEST(RandomStreamTest, ExhaustionThrows) {
  RandomStream s(1, 1, RandomPurpose::kTuning);
  s.Seek(RandomStream::kCapacity - 1);
  EXPECT_NO_THROW(s.NextBits());
  EXPECT_THROW(s.NextBits(), std::out_of_range);
  EXPECT_THROW(s.Seek(RandomStream::kCapacity + 1), std::out_of_range);
}

double Correlation(RandomStream a, RandomStream b, int n) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.NextUniform(), y = b.NextUniform();
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
  }
  const double cov = sab / n - (sa / n) * (sb / n);
  return cov / std::sqrt((saa / n - (sa / n) * (sa / n)) * (sbb / n - (sb / n) * (sb / n)));
}

TEST(RandomStreamTest, NeighbouringStreamsAreUncorrelated) {
  // Streams differing in one key field only, including the nearest neighbours, which share all
  // but one counter bit. Under independence the sample correlation has SE 1/sqrt(n).
  constexpr int kN = 200000;
  const double bound = kSigmas / std::sqrt(static_cast<double>(kN));
  const RandomStream base(5, 10, RandomPurpose::kOceanCurrent);
  const RandomStream others[] = {
      RandomStream(5, 11, RandomPurpose::kOceanCurrent),
      RandomStream(5, 10 + (std::uint64_t{1} << 32), RandomPurpose::kOceanCurrent),
      RandomStream(5, 10, RandomPurpose::kMeasurementNoise),
      RandomStream(6, 10, RandomPurpose::kOceanCurrent),
      RandomStream(5 + (std::uint64_t{1} << 32), 10, RandomPurpose::kOceanCurrent),
  };
  for (const RandomStream& other : others) {
    EXPECT_LT(std::abs(Correlation(base, other, kN)), bound)
        << "seed " << other.key().master_seed << " trial " << other.key().trial_index << " purpose "
        << RandomPurposeName(other.key().purpose);
  }
  // Within one stream: lag-one correlation.
  RandomStream lagged(5, 10, RandomPurpose::kOceanCurrent);
  lagged.NextUniform();
  EXPECT_LT(std::abs(Correlation(base, lagged, kN)), bound);
}

TEST(RandomStreamTest, UniformMomentsMatch) {
  constexpr int kN = 1000000;
  RandomStream s(123, 0, RandomPurpose::kTuning);
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = s.NextUniform();
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / kN, variance = sum2 / kN - mean * mean;
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  // U(0,1): mean 1/2, variance 1/12, fourth central moment 1/80.
  EXPECT_NEAR(mean, 0.5, kSigmas * std::sqrt(1.0 / 12.0 / kN));
  EXPECT_NEAR(variance, 1.0 / 12.0, kSigmas * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / kN));
}

TEST(RandomStreamTest, NormalMomentsMatch) {
  constexpr int kN = 1000000;
  RandomStream s(321, 4, RandomPurpose::kMeasurementNoise);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  int beyond_two = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = s.NextNormal();
    m1 += z;
    m2 += z * z;
    m3 += z * z * z;
    m4 += z * z * z * z;
    beyond_two += std::abs(z) > 2.0;
  }
  m1 /= kN;
  m2 /= kN;
  m3 /= kN;
  m4 /= kN;
  // Standard errors of the raw moments of N(0,1): sqrt(Var(z^k)/n) with Var(z) = 1,
  // Var(z^2) = 2, Var(z^3) = 15, Var(z^4) = 96.
  EXPECT_NEAR(m1, 0.0, kSigmas * std::sqrt(1.0 / kN));
  EXPECT_NEAR(m2, 1.0, kSigmas * std::sqrt(2.0 / kN));
  EXPECT_NEAR(m3, 0.0, kSigmas * std::sqrt(15.0 / kN));
  EXPECT_NEAR(m4, 3.0, kSigmas * std::sqrt(96.0 / kN));
  const double p = std::erfc(2.0 / std::numbers::sqrt2);  // P(|z| > 2) = 0.0455
  EXPECT_NEAR(static_cast<double>(beyond_two) / kN, p, kSigmas * std::sqrt(p * (1 - p) / kN));
}

TEST(PortableMathTest, LogMatchesTheLibrary) {
  RandomStream s(7, 7, RandomPurpose::kTuning);
  for (int i = 0; i < 100000; ++i) {
    // Spread over many binades, including the smallest uniform.
    const double x = std::ldexp(s.NextUniform(), -static_cast<int>(s.NextBits() % 60));
    const double expected = std::log(x);
    ASSERT_NEAR(random_detail::PortableLog(x), expected, 4e-16 * std::abs(expected)) << x;
  }
  EXPECT_EQ(random_detail::PortableLog(1.0), 0.0);
  EXPECT_NEAR(random_detail::PortableLog(0x1p-53), -53 * std::numbers::ln2, 1e-14);
  EXPECT_THROW(random_detail::PortableLog(0.0), std::domain_error);
}

// The reference is the long-double library cosine of the long-double 2 pi u: the double
// std::cos(2 pi u) carries the rounding of its argument 2 pi u (up to 9e-16 at u near 1), which
// is larger than the error under test.
long double ReferenceCosTwoPi(double u) {
  return std::cos(2.0L * std::numbers::pi_v<long double> * static_cast<long double>(u));
}

TEST(PortableMathTest, CosineMatchesTheLibrary) {
  RandomStream s(8, 8, RandomPurpose::kTuning);
  for (int i = 0; i < 100000; ++i) {
    const double u = s.NextUniform();
    ASSERT_NEAR(random_detail::PortableCosTwoPi(u), ReferenceCosTwoPi(u), 3e-16) << u;
  }
  for (double u : {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875}) {
    EXPECT_NEAR(random_detail::PortableCosTwoPi(u), ReferenceCosTwoPi(u), 3e-16) << u;
  }
  EXPECT_EQ(random_detail::PortableCosTwoPi(0.0), 1.0);
  EXPECT_EQ(random_detail::PortableCosTwoPi(0.5), -1.0);
  EXPECT_THROW(random_detail::PortableCosTwoPi(1.0), std::domain_error);
}

}  // namespace
}  // namespace random_test
}  // namespace uvms

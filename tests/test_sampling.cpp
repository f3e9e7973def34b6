// The samplers of conventions.md §2: exact radical inverses, the prime table, Halton and Hammersley
// coordinates, the stratification that scrambling must keep, and the statistics of the PCG32
// baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <thread>
#include <vector>

#include "sampling/point_set.h"

namespace irad {
namespace {

uint64_t power(uint64_t base, int exponent) {
    uint64_t p = 1;
    for (int k = 0; k < exponent; ++k) p *= base;
    return p;
}

// Index of the interval [m/cells, (m+1)/cells) that holds x. Plain Halton points in base 3 lie
// on the boundaries m/3^k and may round to either side, but scrambled points do not: their
// zero digits are permuted too, which moves each one away from the boundaries.
uint64_t cellOf(double x, uint64_t cells) { return uint64_t(std::floor(x * double(cells))); }

// True when the first n points of (dimX, dimY) put exactly one point into each of the
// cellsX x cellsY boxes (n = cellsX * cellsY). cellsY = 1 checks one dimension.
bool oneInEachBox(const PointSet& points, uint32_t dimX, uint64_t cellsX, uint32_t dimY,
                  uint64_t cellsY) {
    std::set<uint64_t> boxes;
    for (uint64_t i = 0; i < cellsX * cellsY; ++i) {
        const uint64_t x = cellOf(points.sample(i, dimX), cellsX);
        const uint64_t y = cellOf(points.sample(i, dimY), cellsY);
        if (x >= cellsX || y >= cellsY || !boxes.insert(y * cellsX + x).second) return false;
    }
    return true;
}

double mean(const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / double(v.size());
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const double ma = mean(a), mb = mean(b);
    double sab = 0, saa = 0, sbb = 0;
    for (size_t k = 0; k < a.size(); ++k) {
        sab += (a[k] - ma) * (b[k] - mb);
        saa += (a[k] - ma) * (a[k] - ma);
        sbb += (b[k] - mb) * (b[k] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

std::vector<double> coordinates(const PointSet& points, uint32_t dim, uint64_t n,
                                uint64_t first = 0) {
    std::vector<double> v(n);
    for (uint64_t i = 0; i < n; ++i) v[i] = points.sample(first + i, dim);
    return v;
}

TEST(RadicalInverse, Base2ExactValues) {
    EXPECT_EQ(RadicalInverse(0, 0), 0.0);
    EXPECT_EQ(RadicalInverse(0, 1), 0.5);
    EXPECT_EQ(RadicalInverse(0, 2), 0.25);
    EXPECT_EQ(RadicalInverse(0, 3), 0.75);
    EXPECT_EQ(RadicalInverse(0, 6), 0.375);
    EXPECT_EQ(RadicalInverse(0, 11), 0.8125);  // 1011 -> 0.1101
}

TEST(RadicalInverse, Base3ExactValues) {
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 1), 1.0 / 3);
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 2), 2.0 / 3);
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 3), 1.0 / 9);
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 4), 4.0 / 9);
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 5), 7.0 / 9);     // 12 -> 0.21
    EXPECT_DOUBLE_EQ(RadicalInverse(1, 9), 1.0 / 27);
}

TEST(RadicalInverse, Base5And7ExactValues) {
    EXPECT_DOUBLE_EQ(RadicalInverse(2, 1), 0.2);
    EXPECT_DOUBLE_EQ(RadicalInverse(2, 5), 0.04);
    EXPECT_DOUBLE_EQ(RadicalInverse(2, 7), 0.44);        // 12 -> 0.21
    EXPECT_DOUBLE_EQ(RadicalInverse(2, 124), 124.0 / 125);  // 444 -> 0.444
    EXPECT_DOUBLE_EQ(RadicalInverse(3, 8), 8.0 / 49);    // 11 -> 0.11
    EXPECT_DOUBLE_EQ(RadicalInverse(1023, 8160), 8160.0 / 8161);
}

// Base 2 is exact; in other bases 1/b^k is a product of k rounded factors, so a k-digit index
// is allowed k units of relative rounding error.
TEST(RadicalInverse, LargeIndices) {
    EXPECT_EQ(RadicalInverse(0, (uint64_t(1) << 40) + 1), 0.5 + 0x1p-41);
    EXPECT_EQ(RadicalInverse(0, uint64_t(1) << 52), 0x1p-53);
    const double eps = std::numeric_limits<double>::epsilon();
    const double third31 = 1.0 / double(power(3, 31));
    EXPECT_NEAR(RadicalInverse(1, power(3, 30)), third31, 31 * eps * third31);
    const double fifthPlus = 0.2 + 1.0 / double(power(5, 21));
    EXPECT_NEAR(RadicalInverse(2, power(5, 20) + 1), fifthPlus, 21 * eps * fifthPlus);
}

// a = b^k - 1 has every digit b - 1, so Phi_b(a) = 1 - b^-k, which rounds to 1 for large k.
TEST(RadicalInverse, AlwaysBelowOne) {
    const uint64_t max = std::numeric_limits<uint64_t>::max();
    for (uint32_t baseIndex = 0; baseIndex < kPrimeTableSize; ++baseIndex) {
        const uint64_t base = Prime(baseIndex);
        uint64_t allTopDigits = base - 1;
        while (allTopDigits <= (max - base + 1) / base)
            allTopDigits = allTopDigits * base + base - 1;
        for (uint64_t a : {allTopDigits, max, max - 1, uint64_t(base - 1)}) {
            const double x = RadicalInverse(baseIndex, a);
            EXPECT_GE(x, 0.0) << "base " << base << " a " << a;
            EXPECT_LT(x, 1.0) << "base " << base << " a " << a;
        }
    }
}

// The incremental range is RadicalInverse bit for bit: runs that start at 0, across every
// carry into a new digit (b^k - 1 -> b^k), from large indices, and into the early-stop region
// of the reversal (b^(k-1) > limit), in small, fixed and table bases.
TEST(RadicalInverse, RangeEqualsSingleCallsBitForBit) {
    const uint64_t max = std::numeric_limits<uint64_t>::max();
    for (uint32_t baseIndex : {0u, 1u, 2u, 5u, 63u, 64u, 200u, 1023u}) {
        const uint64_t base = Prime(baseIndex);
        std::vector<uint64_t> starts = {0, 1, base - 2, base * base - 3, 123456789, (uint64_t(1) << 53) - 7,
                                        max - 300};
        for (uint64_t p = base; p <= max / base; p *= base) starts.push_back(p - 2);  // b^k - 2
        for (uint64_t start : starts) {
            const uint64_t count = std::min<uint64_t>(257, max - start);
            std::vector<double> range(count);
            RadicalInverseRange(baseIndex, start, count, range.data());
            for (uint64_t n = 0; n < count; ++n)
                ASSERT_EQ(range[n], RadicalInverse(baseIndex, start + n))
                    << "base " << base << ", index " << start + n << " (run from " << start << ")";
        }
    }
}

TEST(Samplers, SampleRangeEqualsSample) {
    for (SamplerKind kind : {SamplerKind::Halton, SamplerKind::Hammersley, SamplerKind::Scrambled, SamplerKind::Random}) {
        std::unique_ptr<PointSet> points = makePointSet(kind, 1000, 7);
        for (uint32_t dim : {0u, 1u, 7u, kPrimeTableSize + 3}) {
            std::vector<double> range(300);
            points->sampleRange(700, range.size(), dim, range.data());
            for (uint64_t n = 0; n < range.size(); ++n) ASSERT_EQ(range[n], points->sample(700 + n, dim));
        }
    }
}

TEST(Prime, TableStartAndEnd) {
    const uint32_t first[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29};
    for (uint32_t i = 0; i < 10; ++i) EXPECT_EQ(Prime(i), first[i]);
    EXPECT_EQ(Prime(kPrimeTableSize - 1), 8161u);
}

TEST(Halton, FirstDimensionsAreRadicalInversesInBases2And3) {
    const auto halton = makePointSet(SamplerKind::Halton, 1000, 0);
    for (uint64_t i = 0; i < 1000; ++i) {
        EXPECT_EQ(halton->sample(i, 0), RadicalInverse(0, i));
        EXPECT_EQ(halton->sample(i, 1), RadicalInverse(1, i));
        EXPECT_EQ(halton->sample(i, 7), RadicalInverse(7, i));
    }
    const auto light = halton->directLightSample(5);
    EXPECT_EQ(light[0], RadicalInverse(0, 5));
    EXPECT_EQ(light[1], RadicalInverse(1, 5));
}

TEST(Hammersley, DirectLightSampleIsIOverNAndPhi2) {
    const uint64_t n = 300;
    const auto hammersley = makePointSet(SamplerKind::Hammersley, n, 0);
    for (uint64_t i = 0; i < n; ++i) {
        const auto light = hammersley->directLightSample(i);
        EXPECT_EQ(light[0], double(i) / double(n));
        EXPECT_EQ(light[1], RadicalInverse(0, i));
    }
}

TEST(Hammersley, ContinuedPathsUseHaltonPoints) {
    const auto hammersley = makePointSet(SamplerKind::Hammersley, 64, 0);
    const auto halton = makePointSet(SamplerKind::Halton, 64, 0);
    for (uint64_t i = 0; i < 64; ++i)
        for (uint32_t dim : {0u, 1u, 2u, 9u, 1023u, 1024u, 5000u})
            EXPECT_EQ(hammersley->sample(i, dim), halton->sample(i, dim));
}

TEST(Scrambled, KeepsBase2StratificationOfPrefixes) {
    const auto scrambled = makePointSet(SamplerKind::Scrambled, 0, 11);
    for (int k = 4; k <= 10; ++k)
        EXPECT_TRUE(oneInEachBox(*scrambled, 0, power(2, k), 0, 1)) << "N = 2^" << k;
}

TEST(Scrambled, KeepsBase3StratificationOfPrefixes) {
    const auto scrambled = makePointSet(SamplerKind::Scrambled, 0, 11);
    for (int k = 1; k <= 7; ++k)
        EXPECT_TRUE(oneInEachBox(*scrambled, 1, power(3, k), 1, 1)) << "N = 3^" << k;
}

TEST(Scrambled, KeepsTwoDimensionalHaltonBoxes) {
    const auto scrambled = makePointSet(SamplerKind::Scrambled, 0, 11);
    for (int a = 1; a <= 6; ++a)
        for (int b = 1; b <= 4; ++b)
            EXPECT_TRUE(oneInEachBox(*scrambled, 0, power(2, a), 1, power(3, b)))
                << "N = 2^" << a << " 3^" << b;
}

TEST(Scrambled, DiffersFromHalton) {
    const auto scrambled = makePointSet(SamplerKind::Scrambled, 0, 0);
    const auto halton = makePointSet(SamplerKind::Halton, 0, 0);
    for (uint32_t dim : {0u, 1u, 2u, 17u, 1023u}) {
        int differing = 0;
        for (uint64_t i = 0; i < 256; ++i)
            differing += scrambled->sample(i, dim) != halton->sample(i, dim);
        EXPECT_GE(differing, 250) << "dim " << dim;
    }
}

TEST(Scrambled, SeedChoosesTheScramble) {
    const auto a = makePointSet(SamplerKind::Scrambled, 0, 1);
    const auto sameSeed = makePointSet(SamplerKind::Scrambled, 0, 1);
    const auto otherSeed = makePointSet(SamplerKind::Scrambled, 0, 2);
    int differing = 0;
    for (uint64_t i = 0; i < 256; ++i)
        for (uint32_t dim : {0u, 1u, 6u, 2000u}) {
            EXPECT_EQ(a->sample(i, dim), sameSeed->sample(i, dim));
            differing += a->sample(i, dim) != otherSeed->sample(i, dim);
        }
    EXPECT_GE(differing, 1000);
}

// Many threads reaching untouched dimensions at once: each table is built once and every
// thread reads the same points as a serial evaluation.
TEST(Scrambled, ConcurrentFirstUseGivesSerialResults) {
    const auto serial = makePointSet(SamplerKind::Scrambled, 0, 5);
    const auto shared = makePointSet(SamplerKind::Scrambled, 0, 5);
    constexpr uint32_t kDims = 64;
    constexpr uint64_t kPoints = 200;
    std::vector<std::vector<double>> seen(8, std::vector<double>(kDims * kPoints));
    std::vector<std::thread> threads;
    for (size_t t = 0; t < seen.size(); ++t)
        threads.emplace_back([&, t] {
            for (uint32_t dim = 0; dim < kDims; ++dim)
                for (uint64_t i = 0; i < kPoints; ++i)
                    seen[t][dim * kPoints + i] = shared->sample(i, dim);
        });
    for (auto& thread : threads) thread.join();
    for (const auto& values : seen)
        for (uint32_t dim = 0; dim < kDims; ++dim)
            for (uint64_t i = 0; i < kPoints; ++i)
                ASSERT_EQ(values[dim * kPoints + i], serial->sample(i, dim));
}

TEST(Random, DeterministicPerSeed) {
    const auto a = makePointSet(SamplerKind::Random, 0, 3);
    const auto sameSeed = makePointSet(SamplerKind::Random, 0, 3);
    const auto otherSeed = makePointSet(SamplerKind::Random, 0, 4);
    int differing = 0;
    for (uint64_t i = 0; i < 100; ++i)
        for (uint32_t dim = 0; dim < 10; ++dim) {
            EXPECT_EQ(a->sample(i, dim), sameSeed->sample(i, dim));
            differing += a->sample(i, dim) != otherSeed->sample(i, dim);
        }
    EXPECT_EQ(differing, 1000);
    // Order of evaluation does not matter: the same value after other points were drawn.
    EXPECT_EQ(a->sample(42, 3), makePointSet(SamplerKind::Random, 0, 3)->sample(42, 3));
}

TEST(Random, MeanIsOneHalf) {
    const uint64_t n = 100000;
    const auto random = makePointSet(SamplerKind::Random, 0, 9);
    const double sigma = std::sqrt(1.0 / 12.0 / double(n));
    EXPECT_NEAR(mean(coordinates(*random, 7, n)), 0.5, 4 * sigma);
}

TEST(Random, DimensionsAndPathsAreUncorrelated) {
    const uint64_t n = 100000;
    const auto random = makePointSet(SamplerKind::Random, 0, 9);
    const double bound = 4 / std::sqrt(double(n));
    const auto dim7 = coordinates(*random, 7, n);
    EXPECT_LT(std::abs(correlation(dim7, coordinates(*random, 8, n))), bound);
    EXPECT_LT(std::abs(correlation(coordinates(*random, 0, n), coordinates(*random, 1, n))),
              bound);
    // Path i against path i + 1 in the same dimension: neighbouring streams are unrelated.
    EXPECT_LT(std::abs(correlation(dim7, coordinates(*random, 7, n, 1))), bound);
}

TEST(Samplers, AllCoordinatesInUnitInterval) {
    for (SamplerKind kind : {SamplerKind::Halton, SamplerKind::Hammersley,
                             SamplerKind::Scrambled, SamplerKind::Random}) {
        const auto points = makePointSet(kind, 1000, 1);
        for (uint64_t i : {uint64_t(0), uint64_t(1), uint64_t(999), uint64_t(1) << 40,
                           std::numeric_limits<uint64_t>::max()})
            for (uint32_t dim : {0u, 1u, 2u, 100u, 1023u, 1024u, 100000u}) {
                const double x = points->sample(i, dim);
                EXPECT_GE(x, 0.0) << samplerName(kind) << " i " << i << " dim " << dim;
                EXPECT_LT(x, 1.0) << samplerName(kind) << " i " << i << " dim " << dim;
            }
    }
}

// O'Neill's reference pcg32-demo output for pcg32_srandom(42, 54).
TEST(Pcg32, MatchesReferenceOutput) {
    Pcg32 rng(42, 54);
    for (uint32_t expected : {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu,
                              0xcbed606eu})
        EXPECT_EQ(rng.nextUint(), expected);
}

TEST(Pcg32, AdvanceJumpsForwardAndBack) {
    Pcg32 stepped(7, 3), jumped(7, 3);
    for (int k = 0; k < 1000; ++k) stepped.nextUint();
    jumped.advance(1000);
    EXPECT_EQ(jumped.nextUint(), stepped.nextUint());
    Pcg32 start(7, 3);
    const uint32_t first = start.nextUint();
    jumped.advance(-1001);  // back over the 1000 skipped and the one drawn
    EXPECT_EQ(jumped.nextUint(), first);
}

TEST(Pcg32, NextDoubleInUnitInterval) {
    Pcg32 rng(1, 2);
    double sum = 0;
    for (int k = 0; k < 10000; ++k) {
        const double x = rng.nextDouble();
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        sum += x;
    }
    EXPECT_NEAR(sum / 10000, 0.5, 4 * std::sqrt(1.0 / 12.0 / 10000));
}

TEST(SamplerNames, ParseRoundTrip) {
    for (SamplerKind kind : {SamplerKind::Halton, SamplerKind::Hammersley,
                             SamplerKind::Scrambled, SamplerKind::Random}) {
        const auto parsed = parseSampler(samplerName(kind));
        ASSERT_TRUE(parsed.ok()) << samplerName(kind);
        EXPECT_EQ(parsed.value(), kind);
    }
    EXPECT_STREQ(samplerName(SamplerKind::Scrambled), "scrambled");
}

TEST(SamplerNames, UnknownNameIsRejected) {
    const auto parsed = parseSampler("sobol");
    ASSERT_FALSE(parsed.ok());
    EXPECT_EQ(parsed.message(),
              "unknown sampler 'sobol' (expected halton, hammersley, scrambled or random)");
}

}  // namespace
}  // namespace irad

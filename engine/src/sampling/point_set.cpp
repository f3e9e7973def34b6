// The four samplers of conventions.md §2 behind one interface: Halton, Hammersley, scrambled Halton and
// PCG32. Every sample() is a pure function of (i, dim) and the sampler's seed, so the walk may
// evaluate points from any number of threads in any order.
#include <algorithm>
#include <mutex>
#include <numeric>
#include <vector>

#include "sampling/point_set.h"

namespace irad {

// SplitMix64's output function (Steele, Lea, Flood 2014): a bijection on 64 bits in which
// every input bit flips about half the output bits, so neighbouring indices give unrelated
// seeds.
uint64_t splitMix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

uint64_t hashCombine(uint64_t h, uint64_t v) { return splitMix64(h ^ splitMix64(v)); }

namespace {

// Indexed by SamplerKind, in its declaration order.
constexpr std::array<const char*, 4> kSamplerNames = {"halton", "hammersley", "scrambled",
                                                      "random"};

// The fallback past the prime table: one double of a PCG32 stream seeded by (seed, i, dim).
double hashedUniform(uint64_t seed, uint64_t i, uint32_t dim) {
    Pcg32 rng(hashCombine(hashCombine(seed, i), dim));
    return rng.nextDouble();
}

// An unbiased integer in [0, n) (pcg32_boundedrand_r): taking r % n of every draw would favour
// the 2^32 mod n smallest residues, so draws below that many are rejected.
uint32_t uniformBelow(Pcg32& rng, uint32_t n) {
    const uint32_t threshold = (0u - n) % n;
    for (;;) {
        const uint32_t r = rng.nextUint();
        if (r >= threshold) return r % n;
    }
}

// The least k with b^k >= 2^53: k digits in base b resolve [0, 1) to double precision (53 in
// base 2, 5 in base 8161).
constexpr int kMaxDigits = 53;
int digitsForDoublePrecision(uint32_t base) {
    int digits = 0;
    for (double reach = 1; reach < 0x1p53; reach *= base) ++digits;
    return digits;
}

// Random-digit scrambling (pbrt-v4's DigitPermutation): digit k of the radical inverse goes
// through its own seeded random permutation of {0, ..., b-1}. Since each digit is permuted
// independently of the others, a set of points that fills every elementary interval of length
// b^-k once still does after the scramble: the stratification of Halton prefixes (and of its
// 2-D boxes) survives. All digitCount positions are permuted, also the zero digits above the
// highest digit of i, so each scrambled point is uniform on [0, 1) to double precision;
// leaving those zeros alone would keep the points on the grid of their leading digits.
class DigitPermutation {
public:
    DigitPermutation(uint32_t base, uint64_t seed)
        : base_(base),
          invBase_(1.0 / double(base)),
          digitCount_(digitsForDoublePrecision(base)),
          permutations_(size_t(digitCount_) * base),
          zeroTails_(size_t(digitCount_) + 1, 0.0) {
        for (int k = 0; k < digitCount_; ++k) shuffleRow(k, hashCombine(seed, uint64_t(k)));
        for (int k = digitCount_ - 1; k >= 0; --k)
            zeroTails_[k] = (permute(k, 0) + zeroTails_[k + 1]) * invBase_;
    }

    // Horner's rule from the deepest digit up: every rounding error is scaled by 1/b at each
    // step that follows, so the result is within a few ulps (exact in base 2, where scaling by
    // 1/2 is exact and no sum needs more than 53 bits).
    double scrambledRadicalInverse(uint64_t a) const {
        std::array<uint16_t, kMaxDigits> digits{};
        int count = 0;
        for (; a != 0 && count < digitCount_; ++count, a /= base_)
            digits[count] = uint16_t(a % base_);
        double value = zeroTails_[count];
        while (count > 0) {
            --count;
            value = (permute(count, digits[count]) + value) * invBase_;
        }
        // Rounding can carry 0.(b-1)(b-1)... up to exactly 1.
        return std::min(value, kOneMinusEpsilon);
    }

private:
    // Fisher-Yates: row k becomes a uniformly random permutation of {0, ..., b-1}.
    void shuffleRow(int k, uint64_t seed) {
        uint16_t* row = &permutations_[size_t(k) * base_];
        std::iota(row, row + base_, uint16_t(0));
        Pcg32 rng(seed);
        for (uint32_t n = base_; n > 1; --n) std::swap(row[n - 1], row[uniformBelow(rng, n)]);
    }

    double permute(int k, uint16_t digit) const {
        return permutations_[size_t(k) * base_ + digit];
    }

    uint32_t base_;
    double invBase_;
    int digitCount_;
    std::vector<uint16_t> permutations_;  // digitCount_ rows of base_ entries (b <= 8161)
    // zeroTails_[k]: the scrambled value of digits k, k+1, ... when they are all zero, i.e.
    // 0.pi_k(0) pi_{k+1}(0) ... in base b; the Horner sum of the deeper digits, precomputed.
    std::vector<double> zeroTails_;
};

// Halton in base Prime(dim) up to the end of the prime table. Past it the points come from a
// hashed PCG32 stream: the first b radical inverses in base b are just the ramp i/b, so in
// bases of thousands any practical N sees only that ramp, and two such dimensions put the
// points on a few lines, which is far worse than random.
class HaltonPoints : public PointSet {
public:
    double sample(uint64_t i, uint32_t dim) const override {
        return dim < kPrimeTableSize ? RadicalInverse(dim, i) : hashedUniform(0, i, dim);
    }
    void sampleRange(uint64_t begin, uint64_t count, uint32_t dim, double* out) const override {
        if (dim < kPrimeTableSize) return RadicalInverseRange(dim, begin, count, out);
        PointSet::sampleRange(begin, count, dim, out);
    }
};

// The Hammersley set (i/N, Phi_2(i)) is better stratified than any N-point Halton prefix but
// only as a whole, so only level 0, which uses all N paths, takes its light positions from it;
// the continued paths read Halton points (conventions.md §2).
class HammersleyPoints final : public HaltonPoints {
public:
    explicit HammersleyPoints(uint64_t count) : count_(count) {}
    std::array<double, 2> directLightSample(uint64_t i) const override {
        return {double(i) / double(count_), RadicalInverse(0, i)};
    }
    bool directLightIsPathStart() const override { return false; }

private:
    uint64_t count_;
};

class ScrambledHaltonPoints final : public PointSet {
public:
    explicit ScrambledHaltonPoints(uint64_t seed) : seed_(seed) {}
    double sample(uint64_t i, uint32_t dim) const override {
        if (dim >= kPrimeTableSize) return hashedUniform(seed_, i, dim);
        return permutation(dim).scrambledRadicalInverse(i);
    }

private:
    // Built on first use: the tables of all 1024 dimensions would take 37 MiB, while the
    // first 64 (a walk of 31 bounces) take 133 KiB. call_once lets threads that ask for a new
    // dimension at once build it exactly once and see the finished table.
    const DigitPermutation& permutation(uint32_t dim) const {
        std::call_once(built_[dim], [&] {
            permutations_[dim] =
                std::make_unique<const DigitPermutation>(Prime(dim), hashCombine(seed_, dim));
        });
        return *permutations_[dim];
    }

    uint64_t seed_;
    mutable std::array<std::once_flag, kPrimeTableSize> built_;
    mutable std::array<std::unique_ptr<const DigitPermutation>, kPrimeTableSize> permutations_;
};

// The Monte Carlo baseline: path i reads its own PCG32 stream, coordinate dim being the
// stream's dim-th double, which advance() reaches in O(log dim) steps without shared state.
// The initial state is hashed from (seed, i) as well as the stream index taken from i: PCG
// streams that start from one state and differ only in their increment can be strongly
// correlated (Vigna 2020).
class RandomPoints final : public PointSet {
public:
    explicit RandomPoints(uint64_t seed) : seed_(seed) {}
    double sample(uint64_t i, uint32_t dim) const override {
        Pcg32 rng(hashCombine(seed_, i), i);
        rng.advance(2 * int64_t(dim));  // nextDouble() takes two draws
        return rng.nextDouble();
    }

private:
    uint64_t seed_;
};

}  // namespace

const char* samplerName(SamplerKind kind) { return kSamplerNames[size_t(kind)]; }

Result<SamplerKind> parseSampler(const std::string& name) {
    for (size_t k = 0; k < kSamplerNames.size(); ++k)
        if (name == kSamplerNames[k]) return SamplerKind(k);
    return Status::failure(ErrorCode::InvalidSettings, "unknown sampler '" + name +
                           "' (expected halton, hammersley, scrambled or random)");
}

std::unique_ptr<PointSet> makePointSet(SamplerKind kind, uint64_t count, uint64_t seed) {
    switch (kind) {
    case SamplerKind::Halton: return std::make_unique<HaltonPoints>();
    case SamplerKind::Hammersley: return std::make_unique<HammersleyPoints>(count);
    case SamplerKind::Scrambled: return std::make_unique<ScrambledHaltonPoints>(seed);
    case SamplerKind::Random: break;
    }
    return std::make_unique<RandomPoints>(seed);
}

}  // namespace irad

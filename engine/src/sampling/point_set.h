// Low-discrepancy (and random) points for the quasi-random walk, conventions.md §2.
// Path i reads coordinate `dim` of point x_i: dims (0,1) place the light sample, dims
// (2k+2, 2k+3) choose the direction at bounce k.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "irad/renderer.h"

namespace irad {

// The largest double below 1: every sample is mapped into [0, 1).
inline constexpr double kOneMinusEpsilon = 0x1.fffffffffffffp-1;

// The i-th prime (0 -> 2, 1 -> 3, ...), for i < kPrimeTableSize.
inline constexpr uint32_t kPrimeTableSize = 1024;
uint32_t Prime(uint32_t i);

// Phi_b(a): the digits of a in base Prime(baseIndex) mirrored about the radix point.
double RadicalInverse(uint32_t baseIndex, uint64_t a);
// RadicalInverse(baseIndex, a) for a = begin, ..., begin + count - 1 into out, bit for bit,
// at a fraction of the cost (the digits are counted up rather than converted each time).
void RadicalInverseRange(uint32_t baseIndex, uint64_t begin, uint64_t count, double* out);

class PointSet {
public:
    virtual ~PointSet() = default;
    // Coordinate dim of point i, in [0, 1). Dimensions past kPrimeTableSize fall back to a
    // hashed PCG32 stream (documented in the implementation).
    virtual double sample(uint64_t i, uint32_t dim) const = 0;
    // sample(i, dim) for i = begin, ..., begin + count - 1 into out, the same values; the walk
    // takes its points a run of paths at a time, which Halton serves incrementally.
    virtual void sampleRange(uint64_t begin, uint64_t count, uint32_t dim, double* out) const {
        for (uint64_t n = 0; n < count; ++n) out[n] = sample(begin + n, dim);
    }
    // The light position of level-0 (direct light) sample i: dims (0,1) for every sampler
    // except Hammersley, which uses its point set (i/N, Phi_2(i)) here (conventions.md §2).
    virtual std::array<double, 2> directLightSample(uint64_t i) const {
        return {sample(i, 0), sample(i, 1)};
    }
    // Whether directLightSample(i) is dims (0,1) of point i, which also start path i: the walk
    // then places the level-0 VPL and the path's first point with one light sample.
    virtual bool directLightIsPathStart() const { return true; }
};

// count: N, the number of paths (Hammersley's i/N needs it). seed: scrambled and random only.
std::unique_ptr<PointSet> makePointSet(SamplerKind kind, uint64_t count, uint64_t seed);

// PCG32 (O'Neill), the Monte Carlo baseline and the fallback for high dimensions.
class Pcg32 {
public:
    Pcg32(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL);
    uint32_t nextUint();
    double nextDouble();  // [0, 1)
    void advance(int64_t delta);

private:
    uint64_t state_ = 0, inc_ = 0;
};

// SplitMix64's output function: a bijection on 64 bits, neighbouring inputs give unrelated
// outputs (seeds for Pcg32 from indices).
uint64_t splitMix64(uint64_t x);
// A bijection in v for every h: a seed from a pair, e.g. (seed, pixel); distinct v never collide.
uint64_t hashCombine(uint64_t h, uint64_t v);

}  // namespace irad

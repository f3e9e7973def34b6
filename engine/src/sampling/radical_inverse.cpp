// The prime bases and the radical inverse Phi_b behind the Halton and Hammersley points.
#include <algorithm>
#include <array>
#include <cassert>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "sampling/point_set.h"

namespace irad {
namespace {

// Sieve of Eratosthenes up to 8192, which holds the 1024th prime (8161).
std::array<uint32_t, kPrimeTableSize> sievePrimes() {
    constexpr uint32_t kSieveLimit = 8192;
    std::vector<bool> composite(kSieveLimit, false);
    std::array<uint32_t, kPrimeTableSize> primes{};
    uint32_t found = 0;
    for (uint32_t n = 2; n < kSieveLimit && found < kPrimeTableSize; ++n) {
        if (composite[n]) continue;
        primes[found++] = n;
        for (uint32_t multiple = n * n; multiple < kSieveLimit; multiple += n)
            composite[multiple] = true;
    }
    assert(found == kPrimeTableSize);
    return primes;
}

uint64_t reverseBits(uint64_t v) {
    v = (v >> 32) | (v << 32);
    v = ((v & 0xffff0000ffff0000ULL) >> 16) | ((v & 0x0000ffff0000ffffULL) << 16);
    v = ((v & 0xff00ff00ff00ff00ULL) >> 8) | ((v & 0x00ff00ff00ff00ffULL) << 8);
    v = ((v & 0xf0f0f0f0f0f0f0f0ULL) >> 4) | ((v & 0x0f0f0f0f0f0f0f0fULL) << 4);
    v = ((v & 0xccccccccccccccccULL) >> 2) | ((v & 0x3333333333333333ULL) << 2);
    v = ((v & 0xaaaaaaaaaaaaaaaaULL) >> 1) | ((v & 0x5555555555555555ULL) << 1);
    return v;
}

// Base 2: mirroring the binary digits about the radix point is reversing the 64 bits.
double radicalInverseBase2(uint64_t a) {
    // The conversion rounds to 53 bits and may round up to 2^64, hence the clamp.
    return std::min(double(reverseBits(a)) * 0x1p-64, kOneMinusEpsilon);
}

// Phi_b(a). The reversed digits are accumulated exactly as an integer and scaled by 1/b^k once
// at the end (pbrt-v4). The next step computes reversed * b + digit <= reversed * b + b - 1,
// which fits in 64 bits while reversed < limit = (2^64 - 1) / b - b; past that the accumulator
// would overflow, so the loop stops. It stops only once reversed >= limit with reversed < b^k,
// so the digits it leaves out weigh less than b^-k < 1 / limit ~ b / 2^64: about 2^-62 in base
// 3, 2^-51 in the largest base (8161), at the level of double rounding.
// Base is uint64_t or a std::integral_constant: with the base known at compile time the
// divisions become multiplications (2.7x faster a call, tests/bench), same digits, same result.
template <class Base>
double reversedDigits(uint64_t a, Base base) {
    const double invBase = 1.0 / double(base);
    const uint64_t limit = std::numeric_limits<uint64_t>::max() / base - base;
    uint64_t reversed = 0;
    double invBaseK = 1.0;
    while (a != 0 && reversed < limit) {
        const uint64_t next = a / base;
        const uint64_t digit = a - next * base;
        reversed = reversed * base + digit;
        invBaseK *= invBase;
        a = next;
    }
    // invBaseK is a product of k rounded factors, so the result is within about k/2 ulps.
    // reversed < b^k, but rounding the product can still give exactly 1.
    return std::min(double(reversed) * invBaseK, kOneMinusEpsilon);
}

// The first kFixedBases primes at compile time (trial division), for dimensions 0..63: a walk's
// first 31 bounces, which are nearly all of its samples.
constexpr uint32_t kFixedBases = 64;
constexpr std::array<uint64_t, kFixedBases> firstPrimes() {
    std::array<uint64_t, kFixedBases> p{};
    uint32_t found = 0;
    for (uint64_t n = 2; found < kFixedBases; ++n) {
        bool prime = true;
        for (uint32_t k = 0; k < found && p[k] * p[k] <= n; ++k) prime = prime && n % p[k] != 0;
        if (prime) p[found++] = n;
    }
    return p;
}
constexpr std::array<uint64_t, kFixedBases> kFirstPrimes = firstPrimes();

template <uint64_t Base>
double radicalInverseFixed(uint64_t a) {
    return reversedDigits(a, std::integral_constant<uint64_t, Base>{});
}

template <size_t... I>
constexpr std::array<double (*)(uint64_t), kFixedBases> fixedBaseInverses(std::index_sequence<I...>) {
    return {&radicalInverseFixed<kFirstPrimes[I]>...};
}
constexpr auto kFixedBaseInverses = fixedBaseInverses(std::make_index_sequence<kFixedBases>{});

}  // namespace

uint32_t Prime(uint32_t i) {
    static const std::array<uint32_t, kPrimeTableSize> primes = sievePrimes();
    assert(i < kPrimeTableSize);
    return primes[i];
}

double RadicalInverse(uint32_t baseIndex, uint64_t a) {
    if (baseIndex == 0) return radicalInverseBase2(a);
    if (baseIndex < kFixedBases) return kFixedBaseInverses[baseIndex](a);
    return reversedDigits(a, uint64_t(Prime(baseIndex)));
}

// Counting a up by one changes its last digit, and carries into the next only once in b
// steps, so the reversed digits are kept and updated in place: about b/(b-1) digits a step,
// where converting each index takes all log_b(a) of them. The values are RadicalInverse's bit
// for bit: the same integer of reversed digits scaled by the same product of rounded 1/b
// factors. That holds while every digit enters the reversal, i.e. while b^(k-1) <= limit for
// k digits (reversedDigits' early stop); larger indices (past ~3^39) take RadicalInverse.
void RadicalInverseRange(uint32_t baseIndex, uint64_t begin, uint64_t count, double* out) {
    if (baseIndex == 0) {
        for (uint64_t n = 0; n < count; ++n) out[n] = radicalInverseBase2(begin + n);
        return;
    }
    const uint64_t base = baseIndex < kFixedBases ? kFirstPrimes[baseIndex] : Prime(baseIndex);
    const uint64_t limit = std::numeric_limits<uint64_t>::max() / base - base;
    std::array<uint64_t, 65> power{};     // power[e] = base^e, e <= safeDigits
    std::array<double, 65> invPower{};    // the products RadicalInverse forms, in its order
    power[0] = 1;
    invPower[0] = 1.0;
    const double invBase = 1.0 / double(base);
    int safeDigits = 1;  // most digits an index may have here: base^(safeDigits - 1) <= limit
    while (power[safeDigits - 1] <= limit / base) {
        power[safeDigits] = power[safeDigits - 1] * base;
        ++safeDigits;
    }
    power[safeDigits] = power[safeDigits - 1] * base;  // <= base * limit < 2^64
    for (int e = 1; e <= safeDigits; ++e) invPower[e] = invPower[e - 1] * invBase;

    std::array<uint64_t, 65> digit{};  // digit[m]: the base^m digit of a
    int digits = 0;
    uint64_t reversed = 0;
    for (uint64_t a = begin; a != 0 && digits <= safeDigits; a /= base) digit[digits++] = a % base;
    for (int m = 0; m < digits; ++m) reversed = reversed * base + digit[m];
    for (uint64_t n = 0; n < count;) {
        if (digits > safeDigits) {
            for (; n < count; ++n) out[n] = RadicalInverse(baseIndex, begin + n);
            return;
        }
        if (digits == 0) {  // a = 0; a + 1 = 1 has one digit
            out[n++] = 0.0;
            digit[digits++] = 1;
            reversed = 1;
            continue;
        }
        // While the last digit counts up to base - 1, each step adds base^(digits - 1) to the
        // reversal: a run of values without a carry test each.
        const uint64_t step = power[digits - 1];
        const double scale = invPower[digits];
        const uint64_t run = std::min<uint64_t>(base - digit[0], count - n);
        for (uint64_t r = 0; r < run; ++r) out[n + r] = std::min(double(reversed + r * step) * scale, kOneMinusEpsilon);
        n += run;
        if (digit[0] + run < base) break;  // n == count
        reversed += (run - 1) * step;  // a now ends in base - 1: carry into the next digit
        digit[0] = base - 1;
        int m = 0;
        while (m < digits && digit[m] == base - 1) digit[m++] = 0;
        if (m == digits) {  // a + 1 = base^digits: one digit more, the reversal is 1
            digit[digits++] = 1;
            reversed = 1;
        } else {  // digits 0..m-1 went from base-1 to 0 and digit m up by one
            reversed -= power[digits] - power[digits - m];
            reversed += power[digits - 1 - m];
            ++digit[m];
        }
    }
}

}  // namespace irad

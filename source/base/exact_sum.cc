#include <pdfe/base/exact_sum.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace pdfe
{
  namespace
  {
    __extension__ typedef unsigned __int128 uint128;

    constexpr int          exponent_of_digit_0 = -1088; // 2^-1074 lies in digit 0, bit 14
    constexpr std::int64_t radix               = std::int64_t(1) << 32;
    constexpr std::int64_t mask                = radix - 1;
    constexpr int          nan_word = ExactSum::n_digits, plus_inf_word = nan_word + 1, minus_inf_word = nan_word + 2;
  } // namespace

  void
  ExactSum::add(const double x)
  {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int           biased   = static_cast<int>((bits >> 52) & 0x7ff);
    const std::uint64_t fraction = bits & ((std::uint64_t(1) << 52) - 1);
    const bool          negative = bits >> 63;
    if (biased == 0x7ff)
      {
        ++word[fraction != 0 ? nan_word : negative ? minus_inf_word : plus_inf_word];
        return;
      }
    // x = m 2^e with e = max(biased, 1) - 1075; bit position above 2^-1088: e + 1088
    const std::uint64_t m        = biased == 0 ? fraction : fraction | (std::uint64_t(1) << 52);
    const int           position = std::max(biased, 1) + 13;
    const int           k = position >> 5, s = position & 31;
    const std::uint64_t rest  = s == 0 ? m >> 32 : m >> (32 - s); // (m << s) >> 32, without overflow
    const std::int64_t  low   = static_cast<std::int64_t>((m << s) & mask),
                       middle = static_cast<std::int64_t>(rest & mask), high = static_cast<std::int64_t>(rest >> 32);
    if (negative)
      {
        word[k] -= low;
        word[k + 1] -= middle;
        word[k + 2] -= high;
      }
    else
      {
        word[k] += low;
        word[k + 1] += middle;
        word[k + 2] += high;
      }
    if (++pending == (1u << 30))
      normalise();
  }

  void
  ExactSum::add(const ExactSum &other)
  {
    ExactSum o = other;
    o.normalise();
    normalise();
    for (int k = 0; k < n_words; ++k)
      word[k] += o.word[k];
    pending = 2; // two normalised digits: each < 2^33
  }

  void
  ExactSum::normalise()
  {
    for (int k = 0; k + 1 < n_digits; ++k)
      {
        const std::int64_t carry = word[k] >> 32; // floor(word / 2^32): arithmetic shift
        word[k] -= carry * radix;
        word[k + 1] += carry;
      }
    pending = 0;
  }

  double
  ExactSum::value() const
  {
    if (word[nan_word] > 0 || (word[plus_inf_word] > 0 && word[minus_inf_word] > 0))
      return std::numeric_limits<double>::quiet_NaN();
    if (word[plus_inf_word] > 0)
      return std::numeric_limits<double>::infinity();
    if (word[minus_inf_word] > 0)
      return -std::numeric_limits<double>::infinity();

    ExactSum s = *this;
    s.normalise();
    const bool negative = s.word[n_digits - 1] < 0;
    if (negative)
      {
        for (int k = 0; k < n_digits; ++k)
          s.word[k] = -s.word[k];
        s.normalise();
      }
    int top = n_digits - 1;
    while (top >= 0 && s.word[top] == 0)
      --top;
    if (top < 0)
      return 0.;
    if (top == n_digits - 1) // >= 2^1024
      return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();

    // the three digits from `base` up in a 96-bit window, the rest as a sticky bit
    const int base   = std::max(top - 2, 0);
    uint128   window = 0;
    for (int k = top; k >= base; --k)
      window = (window << 32) | static_cast<uint128>(s.word[k]);
    bool sticky = false;
    for (int k = 0; k < base; ++k)
      sticky = sticky || s.word[k] != 0;
    int leading = 127;
    while (((window >> leading) & 1) == 0)
      --leading;
    const int exponent = 32 * base + exponent_of_digit_0;
    const int shift    = leading - 52;
    double    magnitude;
    if (shift <= 0) // fewer than 54 significant bits, all of them below the window's top: exact
      magnitude = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(window)), exponent);
    else
      {
        std::uint64_t mantissa  = static_cast<std::uint64_t>(window >> shift);
        const uint128 remainder = window & ((uint128(1) << shift) - 1);
        const uint128 half      = uint128(1) << (shift - 1);
        const bool    up        = remainder > half || (remainder == half && (sticky || (mantissa & 1)));
        mantissa += up ? 1 : 0;
        // mantissa <= 2^53 is exact in a double; ldexp rounds only to overflow
        // (a subnormal sum has no bits below 2^-1074 to round)
        magnitude = std::ldexp(static_cast<double>(mantissa), exponent + shift);
      }
    return negative ? -magnitude : magnitude;
  }

  void
  ExactSum::all_reduce(ExactSum *sums, const unsigned int n, const MPI_Comm communicator)
  {
    std::vector<std::int64_t> words(static_cast<std::size_t>(n) * n_words);
    for (unsigned int q = 0; q < n; ++q)
      {
        sums[q].normalise(); // digits < 2^32: the sum over < 2^31 ranks fits an int64
        std::memcpy(&words[static_cast<std::size_t>(q) * n_words], sums[q].word.data(), n_words * sizeof(std::int64_t));
      }
    const int status =
      MPI_Allreduce(MPI_IN_PLACE, words.data(), static_cast<int>(words.size()), MPI_INT64_T, MPI_SUM, communicator);
    if (status != MPI_SUCCESS)
      throw std::runtime_error("MPI_Allreduce of an exact sum failed (error " + std::to_string(status) + ")");
    for (unsigned int q = 0; q < n; ++q)
      {
        std::memcpy(sums[q].word.data(), &words[static_cast<std::size_t>(q) * n_words], n_words * sizeof(std::int64_t));
        sums[q].normalise();
      }
  }
} // namespace pdfe

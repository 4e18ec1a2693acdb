#pragma once
// Deterministic randomness without shared state. Every random number is a pure function of
// (seed, stream, index), so images rendered by any number of threads are bit-identical, and the
// same seed always gives the same bytes.
#include <cmath>
#include <cstdint>

namespace vti::sequences {

/// splitmix64 finaliser: a well-mixed 64-bit hash.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

inline uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ (mix64(b) + 0x632BE59BD9B4E019ULL)); }
inline uint64_t hash3(uint64_t a, uint64_t b, uint64_t c) { return hash_combine(hash_combine(a, b), c); }

/// Uniform in [0, 1) from a hash.
inline double hash_to_unit(uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

/// Approximately standard normal from one hash: the sum of four 16-bit uniforms (Irwin-Hall),
/// rescaled to unit variance. Tails end at +-3.46 sigma, which is fine for sensor noise and
/// costs one mix instead of a log and a cosine.
inline double fast_normal(uint64_t h) {
  const double s = static_cast<double>(h & 0xFFFF) + static_cast<double>((h >> 16) & 0xFFFF) +
                   static_cast<double>((h >> 32) & 0xFFFF) + static_cast<double>(h >> 48);
  return (s / 65536.0 - 2.0) * 1.7320508075688772;
}

/// A counter-based generator: draw i of stream s under seed k is hash(k, s, i).
class CounterRng {
 public:
  CounterRng(uint64_t seed, uint64_t stream) : key_(hash_combine(seed, stream)) {}
  double uniform(uint64_t i) const { return hash_to_unit(hash_combine(key_, i)); }
  double uniform(uint64_t i, double lo, double hi) const { return lo + (hi - lo) * uniform(i); }
  double fast_normal(uint64_t i) const { return vti::sequences::fast_normal(mix64(key_ + i * 0x9E3779B97F4A7C15ULL)); }
  /// Standard normal by Box-Muller on two independent uniforms.
  double normal(uint64_t i) const {
    const double u1 = 1.0 - hash_to_unit(hash_combine(key_, 2 * i));  // (0, 1]
    const double u2 = hash_to_unit(hash_combine(key_, 2 * i + 1));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t key_;
};

/// A small sequential generator for building scenes (order-dependent, single-threaded use).
class SeqRng {
 public:
  explicit SeqRng(uint64_t seed) : rng_(seed, 0x5EED), i_(0) {}
  double uniform() { return rng_.uniform(i_++); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() { return rng_.normal(i_++); }
  int integer(int lo, int hi_inclusive) {
    return lo + static_cast<int>(uniform() * (hi_inclusive - lo + 1) - 1e-12);
  }
  bool chance(double p) { return uniform() < p; }

 private:
  CounterRng rng_;
  uint64_t i_;
};

/// floor() as an integer without the libm call (the baseline x86-64 target has no roundsd).
inline int64_t fast_floor(double x) {
  const int64_t i = static_cast<int64_t>(x);
  return i - (static_cast<double>(i) > x);
}

/// Lattice value in [-1, 1] at integer coordinates under a pre-mixed key: one multiply-xorshift
/// round (this is the renderer's hottest code; the key carries the strong mixing).
inline float lattice(uint64_t key, int64_t x, int64_t y) {
  uint64_t h = key ^ (static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ULL) ^ (static_cast<uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL);
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ULL;
  h ^= h >> 29;
  return static_cast<float>(static_cast<int64_t>(h >> 40)) * (2.0f / 16777216.0f) - 1.0f;
}

/// Smooth 2D value noise in [-1, 1] (quintic fade, C2 inside cells) under a pre-mixed key.
inline float value_noise_keyed(uint64_t key, double x, double y) {
  const int64_t ix = fast_floor(x), iy = fast_floor(y);
  const float tx = static_cast<float>(x - static_cast<double>(ix)), ty = static_cast<float>(y - static_cast<double>(iy));
  const float sx = tx * tx * tx * (tx * (tx * 6 - 15) + 10);
  const float sy = ty * ty * ty * (ty * (ty * 6 - 15) + 10);
  const float a = lattice(key, ix, iy), b = lattice(key, ix + 1, iy);
  const float c = lattice(key, ix, iy + 1), d = lattice(key, ix + 1, iy + 1);
  const float ab = a + (b - a) * sx, cd = c + (d - c) * sx;
  return ab + (cd - ab) * sy;
}

/// Smooth 2D value noise in [-1, 1] for a seed.
inline float value_noise(uint64_t seed, double x, double y) { return value_noise_keyed(mix64(seed), x, y); }

/// Band-limited fractal noise: octaves whose wavelength is below two pixel footprints are
/// dropped (prefiltering), which is what keeps distant texture from aliasing.
inline float fbm(uint64_t seed, double x, double y, double base_wavelength, int octaves, double footprint,
                 double gain = 0.5) {
  double sum = 0, amp = 1, norm = 0, wl = base_wavelength, inv = 1.0 / base_wavelength;
  octaves = octaves < 6 ? octaves : 6;  // finer octaves cost more than they show at 640x512
  const double fp2 = 2.0 * footprint;
  for (int o = 0; o < octaves; ++o) {
    norm += amp;
    if (wl > fp2) {
      const double f = (wl - fp2) / fp2;
      const double fade = f < 1.0 ? f : 1.0;
      sum += amp * fade * value_noise(seed + static_cast<uint64_t>(o) * 7919, x * inv, y * inv);
    }
    amp *= gain;
    wl *= 0.5;
    inv *= 2.0;
  }
  return static_cast<float>(norm > 0 ? sum / norm : 0.0);
}

/// Smoothly filtered square pulse train: 1 inside [0, duty*period) of each period, else 0;
/// the edge is widened to the pixel footprint (box-filtered step) to avoid aliasing.
inline double filtered_pulse(double x, double period, double duty, double footprint) {
  const double w = footprint > 1e-6 ? footprint : 1e-6;
  auto integral = [&](double t) {  // integral of the pulse from 0 to t
    const double n = static_cast<double>(fast_floor(t / period));
    const double r = t - n * period;
    const double on = duty * period;
    return n * on + (r < on ? r : on);
  };
  return (integral(x + 0.5 * w) - integral(x - 0.5 * w)) / w;
}

}  // namespace vti::sequences

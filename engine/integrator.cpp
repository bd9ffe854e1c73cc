#include "integrator.hpp"

namespace vanedem {

// (target_clones: one version of each loop per instruction set named, chosen once when the program
// loads; the x86-64 baseline has 2 doubles per vector instruction, AVX2 4. The clones need the
// GNU indirect functions of x86-64 Linux; elsewhere the plain loop.)
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
#define VANEDEM_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VANEDEM_VECTOR_CLONES
#endif

VANEDEM_VECTOR_CLONES
double kick_drift_predict_part(double* __restrict v, double* __restrict x, double* __restrict pv,
                               const double* __restrict f, double a, double dt, long begin, long end) {
  double fastest = 0.0;
#pragma omp simd reduction(max : fastest)
  for (long k = begin; k < end; ++k) {
    const double dv = a * f[k];
    v[k] += dv;
    x[k] += dt * v[k];
    pv[k] = v[k] + dv;
    fastest = std::max(fastest, std::abs(v[k]));
  }
  return fastest;
}

VANEDEM_VECTOR_CLONES
void kick_spin_part(double* __restrict w, const double* __restrict t, double c, long begin, long end) {
  for (long k = begin; k < end; ++k) w[k] += c * t[k];
}

VANEDEM_VECTOR_CLONES
double kick_part(double* __restrict v, const double* __restrict f, double a, long begin, long end) {
  double sum = 0.0;  // of squares: only whether it is finite matters, so its order may change, and
                     // the loop vectorises (without the pragma, one long chain of additions)
#pragma omp simd reduction(+ : sum)
  for (long k = begin; k < end; ++k) {
    v[k] += a * f[k];
    sum += v[k] * v[k];
  }
  return sum;
}

}  // namespace vanedem

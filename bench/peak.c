/* The arithmetic peak of one core, measured: double-precision fused multiply-adds on the widest
 * vectors the build targets (bench/peak.sh builds it with -march=native), ACC independent
 * accumulators so that the adders' latency is hidden and only their throughput counts. A fused
 * multiply-add is two floating-point operations, as peak figures count it. The best of ROUNDS
 * rounds is printed (the machine is shared: the best round is the one least disturbed).
 * Usage: peak [MILLIONS]   (fused multiply-adds per accumulator lane a round; default 200) */
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { ACC = 12, ROUNDS = 7 }; // ACC: the accumulators spelled out in run()

#if defined(__AVX512F__)
typedef __m512d vec;
#define VLEN 8
#define VSET(x) _mm512_set1_pd(x)
#define VFMA(a, b, c) _mm512_fmadd_pd(a, b, c)
#define VADD(a, b) _mm512_add_pd(a, b)
#define VSUM(a) _mm512_reduce_add_pd(a)
#define ISA "avx512f"
#elif defined(__AVX2__) && defined(__FMA__)
typedef __m256d vec;
#define VLEN 4
#define VSET(x) _mm256_set1_pd(x)
#define VFMA(a, b, c) _mm256_fmadd_pd(a, b, c)
#define VADD(a, b) _mm256_add_pd(a, b)
static double VSUM(__m256d a)
{
    double t[4];
    _mm256_storeu_pd(t, a);
    return t[0] + t[1] + t[2] + t[3];
}
#define ISA "avx2+fma"
#else
#error "peak.c needs FMA vectors: build with -march=native on a processor with AVX2 and FMA"
#endif

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Runs n iterations of ACC independent fused multiply-adds; returns their sum so nothing is
 * optimized away. The multiplier is just below 1 and the addend small, so no value overflows. */
static double run(long n, double seed)
{
    vec acc[ACC], mul = VSET(0.999999999), add = VSET(1e-9);
    for (int k = 0; k < ACC; k++)
        acc[k] = VSET(seed + k);
    for (long i = 0; i < n; i++) {
        // spelled out: a loop over k left to the compiler may keep acc in memory
        acc[0] = VFMA(acc[0], mul, add);
        acc[1] = VFMA(acc[1], mul, add);
        acc[2] = VFMA(acc[2], mul, add);
        acc[3] = VFMA(acc[3], mul, add);
        acc[4] = VFMA(acc[4], mul, add);
        acc[5] = VFMA(acc[5], mul, add);
        acc[6] = VFMA(acc[6], mul, add);
        acc[7] = VFMA(acc[7], mul, add);
        acc[8] = VFMA(acc[8], mul, add);
        acc[9] = VFMA(acc[9], mul, add);
        acc[10] = VFMA(acc[10], mul, add);
        acc[11] = VFMA(acc[11], mul, add);
    }
    vec s = acc[0];
    for (int k = 1; k < ACC; k++)
        s = VADD(s, acc[k]);
    return VSUM(s);
}

int main(int argc, char **argv)
{
    long millions = argc > 1 ? strtol(argv[1], NULL, 10) : 200;
    if (millions < 1 || millions > 100000) {
        fprintf(stderr, "usage: peak [MILLIONS] (1 to 100000)\n");
        return 2;
    }
    long n = millions * 1000000L / ACC;
    double best = 0, sink = 0;
    for (int r = 0; r < ROUNDS; r++) {
        double t0 = now();
        sink += run(n, (double)r);
        double dt = now() - t0;
        double flops = 2.0 * VLEN * ACC * (double)n / dt;
        if (flops > best)
            best = flops;
    }
    printf("{\"isa\": \"%s\", \"vector_doubles\": %d, \"peak_gflops\": %.2f, \"sink\": %.3e}\n", ISA, VLEN, best / 1e9,
           sink);
    return 0;
}

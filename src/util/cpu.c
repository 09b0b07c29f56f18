#include "util/cpu.h"

const char *rtl_isa_name(rtl_isa isa)
{
    static const char *const names[RTL_ISA_COUNT] = {"sse", "avx2", "avx512"};
    return isa >= 0 && isa < RTL_ISA_COUNT ? names[isa] : "none";
}

int rtl_cpu_has(rtl_isa isa)
{
#if defined(__x86_64__)
    /* __builtin_cpu_init is idempotent and thread-safe in libgcc. */
    __builtin_cpu_init();
    switch (isa) {
    case RTL_ISA_AVX512:
        return rtl_cpu_has(RTL_ISA_AVX2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512dq");
    case RTL_ISA_AVX2:
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("popcnt");
    case RTL_ISA_SSE: return 1;
    default: return 0;
    }
#else
    (void)isa;
    return 0;
#endif
}

int rtl_cpu_best(void)
{
    for (int isa = RTL_ISA_COUNT - 1; isa >= 0; isa--)
        if (rtl_cpu_has((rtl_isa)isa))
            return isa;
    return -1;
}

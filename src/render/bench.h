/* rtlab bench: ray throughput without shading (see rtl_bench in rtlab.h). */
#ifndef RTL_BENCH_H
#define RTL_BENCH_H

#include "render/render.h"

/* The context's accelerator must be committed; a cancel on it stops the run. */
rtl_error rtl_bench_run(const struct rtl_scene *scene, rtl_context *ctx, int camera, const rtl_render_params *p, double min_seconds,
                        rtl_bench_result *out);

#endif

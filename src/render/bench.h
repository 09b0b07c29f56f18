/* rtlab bench: ray throughput without shading (see rtl_bench in rtlab.h). */
#ifndef RTL_BENCH_H
#define RTL_BENCH_H

#include "render/render.h"

/* The scene's accelerator must be committed. */
rtl_error rtl_bench_run(struct rtl_scene *scene, int camera, const rtl_render_params *p, double min_seconds,
                        rtl_bench_result *out);

#endif
